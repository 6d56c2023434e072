#include "jointblocks/robot/algorithms.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

#include <cassert>
#include <utility>
#include <vector>

#include "jointblocks/robot/joint_transform.hpp"

namespace jb {

namespace {
std::size_t idx(int i) {
  return static_cast<std::size_t>(i);
}
}  // namespace

Pose forward_kinematics(const Chain& chain, std::span<const double> q) {
  assert(q.size() == idx(chain.size()));
  Pose T;
  for (int i = 0; i < chain.size(); ++i) T = T * joint_transform(chain.joints[idx(i)], q[idx(i)]);
  return T;
}

void frame_poses(const Chain& chain, std::span<const double> q, std::span<Pose> out) {
  Pose T;
  for (int i = 0; i < chain.size(); ++i) {
    T = T * joint_transform(chain.joints[idx(i)], q[idx(i)]);
    out[idx(i)] = T;
  }
}

void dp_backward(const Chain& chain, std::span<const double> q, const DampingParams& damping,
                 DpWorkspace& ws, const Vec6& task) {
  const int n = chain.size();
  // Two messages in turn: the one joint i+1 sent and the one joint i sends.
  KinematicsBackwardMessage a;  // from LastLink: identity pose, V_(n+1) = diag(sqrt(task))
  a.V = task_start_map(task);
  ws.task = task;
  KinematicsBackwardMessage b;
  KinematicsBackwardMessage* in = &a;
  KinematicsBackwardMessage* out = &b;
  for (int i = n - 1; i >= 0; --i) {
    const JointModel& j = chain.joints[idx(i)];
    kinematics_backward_step(j, joint_transform(j, q[idx(i)]), damping, *in, *out,
                             ws.joints[idx(i)]);
    std::swap(in, out);
  }
  ws.base_to_tip = in->tip;
  ws.V1 = in->V;
}

Twist dp_forward(const Chain& chain, DpWorkspace& ws, const Twist& xref, int iterations,
                 IterationMode mode, std::span<double> qdot) {
  const int n = chain.size();
  // Rates accumulate in a local array: writes through the span would alias the twists.
  std::array<double, kMaxJoints> rate{};
  const int passes = mode == IterationMode::Ring ? iterations : 1;
  if (passes > 2) {
    for (int i = 0; i < n; ++i) prepare_forward_map(ws.joints[idx(i)]);
  }
  Twist start = xref;
  if (mode == IterationMode::Folded) {
    // Weights leave diag(sqrt(w)) in V_1; the series is of the residual map.
    start = is_selection(ws.task)
                ? folded_reference_in_base(ws.V1, ws.base_to_tip.R, xref, iterations)
                : folded_reference_in_base(residual_map(ws.V1, ws.task), ws.base_to_tip.R, xref,
                                           iterations);
  }
  Twist eps0 = start;
  Twist residual = eps0;
  for (int k = 0; k < passes; ++k) {
    Twist eps = eps0;
    for (int i = 0; i < n; ++i) eps = kinematics_forward_step(ws.joints[idx(i)], eps, rate[idx(i)]);
    // Joint n returns eps_n (in F_n); joint 1 rotates it into F_0.
    residual = rotate_twist(ws.base_to_tip.R, eps);
    eps0 = residual;
  }
  for (int i = 0; i < n; ++i) qdot[idx(i)] = rate[idx(i)];
  if (mode == IterationMode::Folded) {
    // The pass started from S_M xref leaves V_1 S_M xref = S_M xref - xref + V_1^M xref, so the
    // residual against xref itself is V_1^M xref, the same as after M ring passes.
    residual = residual - (start - xref);
  }
  return residual;
}

Twist dp_solve(const Chain& chain, std::span<const double> q, const Twist& xref,
               const DpOptions& options, std::span<double> qdot, DpWorkspace& ws) {
  dp_backward(chain, q, options.damping, ws, options.task);
  return dp_forward(chain, ws, xref, options.iterations, options.mode, qdot);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Chain& chain, std::span<const double> q) {
  DpWorkspace ws;
  dp_backward(chain, q, DampingParams{}, ws);
  const int n = chain.size();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  // h_i is in F_(i-1); 0R_(i-1) = 0R_i R_i^T walking from the base.
  Mat3 R0 = Mat3::Identity();
  for (int i = 0; i < n; ++i) {
    J.col(i) = rotate_twist(R0, ws.joints[idx(i)].h);
    R0 = R0 * ws.joints[idx(i)].A.R;
  }
  return J;
}

void inverse_dynamics(const Chain& chain, std::span<const double> q, std::span<const double> qd,
                      std::span<const double> qdd, const Vec3& gravity, std::span<double> tau,
                      DynamicsWorkspace& ws, const Wrench& tip_wrench) {
  const int n = chain.size();
  auto& state = ws.joints;
  LinkMotion motion = base_motion(gravity);
  for (int i = 0; i < n; ++i) {
    const JointModel& j = chain.joints[idx(i)];
    motion = rne_forward_step(j, joint_transform(j, q[idx(i)]), qd[idx(i)], qdd[idx(i)], motion,
                              state[idx(i)]);
  }
  Wrench w = tip_wrench;
  for (int i = n - 1; i >= 0; --i) {
    w = rne_backward_step(chain.joints[idx(i)], state[idx(i)], w, tau[idx(i)]);
  }
}

void inverse_dynamics(const Chain& chain, std::span<const double> q, std::span<const double> qd,
                      std::span<const double> qdd, const Vec3& gravity, std::span<double> tau,
                      const Wrench& tip_wrench) {
  thread_local DynamicsWorkspace ws;
  inverse_dynamics(chain, q, qd, qdd, gravity, tau, ws, tip_wrench);
}

Eigen::MatrixXd mass_matrix(const Chain& chain, std::span<const double> q) {
  const int n = chain.size();
  Eigen::MatrixXd M(n, n);
  std::vector<double> zero(idx(n), 0.0);
  std::vector<double> e(idx(n), 0.0);
  std::vector<double> bias(idx(n));
  std::vector<double> col(idx(n));
  inverse_dynamics(chain, q, zero, zero, Vec3::Zero(), bias);
  for (int c = 0; c < n; ++c) {
    e.assign(idx(n), 0.0);
    e[idx(c)] = 1.0;
    inverse_dynamics(chain, q, zero, e, Vec3::Zero(), col);
    for (int r = 0; r < n; ++r) M(r, c) = col[idx(r)] - bias[idx(r)];
  }
  return M;
}

double potential_energy(const Chain& chain, std::span<const double> q, const Vec3& gravity) {
  double U = 0.0;
  Pose T;
  for (int i = 0; i < chain.size(); ++i) {
    const JointModel& j = chain.joints[idx(i)];
    T = T * joint_transform(j, q[idx(i)]);
    U -= j.link.mass * gravity.dot(T * j.link.com);
  }
  return U;
}

PoseSolution solve_pose(const Chain& chain, const Pose& target, std::span<const double> seed,
                        int steps, bool position_only) {
  const auto n = static_cast<std::size_t>(chain.size());
  PoseSolution out;
  out.q.assign(seed.begin(), seed.end());
  out.q.resize(n, 0.0);
  std::vector<double> qdot(n, 0.0);
  DpWorkspace ws;
  DpOptions options;
  options.iterations = 20;
  options.damping = {0.1, 0.05};  // damped steps cross singular seeds
  for (int k = 0; k < steps; ++k) {
    const Twist e = pose_error(forward_kinematics(chain, out.q), target);
    if (position_only) {
      // The position rows alone, by damped least squares (set-up code: dense Eigen is fine).
      const Eigen::Matrix<double, 3, Eigen::Dynamic> Jp = jacobian(chain, out.q).topRows<3>();
      const Mat3 JJt = Jp * Jp.transpose() + 1e-4 * Mat3::Identity();
      const Eigen::VectorXd step = Jp.transpose() * JJt.ldlt().solve(Vec3(e.head<3>()));
      for (std::size_t i = 0; i < n; ++i) qdot[i] = step(static_cast<Eigen::Index>(i));
    } else {
      dp_solve(chain, out.q, e, options, qdot, ws);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const JointLimits& l = chain.joints[i].limits;
      out.q[i] = std::clamp(out.q[i] + qdot[i], l.lower, l.upper);
    }
  }
  const Twist e = pose_error(forward_kinematics(chain, out.q), target);
  out.position_error = e.head<3>().norm();
  out.orientation_error = position_only ? 0.0 : e.tail<3>().norm();
  return out;
}

}  // namespace jb
