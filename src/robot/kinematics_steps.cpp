#include "jointblocks/robot/kinematics_steps.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#ifndef JB_DOUBLING_FROM
#define JB_DOUBLING_FROM 16
#endif

namespace jb {

double bell_damping(double s, const DampingParams& params) {
  if (!(params.threshold > 0.0) || s >= params.threshold) return 0.0;
  const double l2 = params.lambda_max * params.lambda_max;
  return l2 * (0.5 * std::cos(std::numbers::pi * s / params.threshold) + 0.5);
}

void kinematics_backward_step(const JointAxis& joint, const Pose& A, const DampingParams& damping,
                              const KinematicsBackwardMessage& in, KinematicsBackwardMessage& out,
                              JointKinematics& state) {
  // (i-1)T_n = A_i * iT_n.
  out.tip.R.noalias() = A.R * in.tip.R;
  out.tip.p.noalias() = A.R * in.tip.p;
  out.tip.p += A.p;
  const Mat3& Rn = out.tip.R;  // F_n -> F_(i-1)

  // Jacobian column of this joint at the flange point, in F_(i-1), and in F_n where V lives.
  const Vec3& axis = joint.direction;
  if (joint.is_revolute()) {
    state.h.head<3>() = axis.cross(out.tip.p - joint.point);
    state.h.tail<3>() = axis;
  } else {
    state.h.head<3>() = axis;
    state.h.tail<3>().setZero();
  }
  const Twist hn = rotate_twist_back(Rn, state.h);

  // g = V h; W = V^T V, so h^T W h = |g|^2 and h^T W = (V^T g)^T: no 6x6 product needed.
  const Mat6& V = in.V;
  const Twist g = V * hn;
  const double gg = g.squaredNorm();
  state.s = std::sqrt(gg);
  state.damping = bell_damping(state.s, damping);
  const double denom = state.damping + gg;
  RowVec6 zeta_n;  // zeta acting on twists in F_n
  if (denom > 0.0) {
    zeta_n.noalias() = (g.transpose() * V) / denom;
  } else if (denom == 0.0) {
    // p = 0 and a column the downstream joints already cover: this joint cannot contribute.
    zeta_n.setZero();
  } else {
    // NaN in V (a task weight that is none) or in the joint's state: no rate may follow.
    zeta_n.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  // V_i = V (I - h zeta) = V - g zeta, still in F_n.
  out.V.noalias() = V - g * zeta_n;
  // The forward phase hands this joint eps in F_(i-1): zeta there is zeta_n diag(Rn^T, Rn^T).
  state.zeta = rotate_twist(Rn, zeta_n.transpose()).transpose();
  state.A = A;
  state.has_pass_map = false;
}

void prepare_forward_map(JointKinematics& state) {
  // pass = diag(R^T, R^T) - (diag(R^T, R^T) h) zeta.
  const Twist h_local = rotate_twist_back(state.A.R, state.h);
  state.pass.setZero();
  state.pass.topLeftCorner<3, 3>() = state.A.R.transpose();
  state.pass.bottomRightCorner<3, 3>() = state.A.R.transpose();
  state.pass.noalias() -= h_local * state.zeta;
  state.has_pass_map = true;
}

namespace {

// The series term by term: M-1 products of V_1 with a vector, each waiting for the last.
Twist folded_reference_by_terms(const Mat6& V1, const Twist& xref, int iterations) {
  Twist term = xref;
  Twist sum = xref;
  for (int k = 1; k < iterations; ++k) {
    const Twist next = V1 * term;
    term = next;
    sum += term;
  }
  return sum;
}

// The series by doubling, bit by bit of M from the top: S_2m x = S_m x + V^m S_m x and
// S_(2m+1) x = x + V S_2m x, with V^m kept by squaring. About 2 log2(M) 6x6 products, which
// pipeline well, instead of M dependent matrix-vector products.
Twist folded_reference_by_doubling(const Mat6& V1, const Twist& xref, int iterations) {
  int top = 0;
  while ((iterations >> (top + 1)) != 0) ++top;
  Twist s = xref;  // S_1 xref
  Mat6 P = V1;     // V^1
  for (int bit = top - 1; bit >= 0; --bit) {
    const bool last = bit == 0;
    const Twist Ps = P * s;
    s += Ps;  // S_2m
    const bool set = ((iterations >> bit) & 1) != 0;
    if (!last || set) {
      const Mat6 P2 = P * P;
      P = P2;
    }
    if (set) {
      const Twist Vs = V1 * s;
      s = xref + Vs;  // S_2m+1
      if (!last) {
        const Mat6 VP = V1 * P;
        P = VP;
      }
    }
  }
  return s;
}

}  // namespace

Twist folded_reference(const Mat6& V1, const Twist& xref, int iterations) {
  // Measured crossover of the two (bench_robot, BM_FoldedStart*): the doubling wins from about M =
  // 16 on.
  constexpr int kDoublingFrom = JB_DOUBLING_FROM;
  return iterations < kDoublingFrom ? folded_reference_by_terms(V1, xref, iterations)
                                    : folded_reference_by_doubling(V1, xref, iterations);
}

Twist folded_reference_in_base(const Mat6& V1_flange, const Mat3& R0n, const Twist& xref,
                               int iterations) {
  return rotate_twist(R0n, folded_reference(V1_flange, rotate_twist_back(R0n, xref), iterations));
}

Mat6 task_start_map(const Vec6& task) {
  Mat6 V = Mat6::Zero();
  for (int k = 0; k < 6; ++k) {
    const double w = task(k);
    V(k, k) =
        std::isfinite(w) && w >= 0.0 ? std::sqrt(w) : std::numeric_limits<double>::quiet_NaN();
  }
  return V;
}

bool is_selection(const Vec6& task) {
  for (int k = 0; k < 6; ++k)
    if (task(k) != 0.0 && task(k) != 1.0) return false;
  return true;
}

Mat6 residual_map(const Mat6& V1, const Vec6& task) {
  if (is_selection(task)) return V1;
  // Rows of a zero weight stay zero: the rates never read those components (zeta S = zeta).
  Mat6 P = V1;
  for (int k = 0; k < 6; ++k) P.row(k) *= task(k) > 0.0 ? 1.0 / std::sqrt(task(k)) : 0.0;
  return P;
}

Twist pose_error(const Pose& actual, const Pose& desired) {
  Twist e;
  e.head<3>() = desired.p - actual.p;
  e.tail<3>() = rotation_log(desired.R * actual.R.transpose());
  return e;
}

}  // namespace jb
