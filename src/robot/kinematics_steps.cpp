#include "jointblocks/robot/kinematics_steps.hpp"

#include <cmath>
#include <numbers>

namespace jb {

double bell_damping(double s, const DampingParams& params) {
  if (!(params.threshold > 0.0) || s >= params.threshold) return 0.0;
  const double l2 = params.lambda_max * params.lambda_max;
  return l2 * (0.5 * std::cos(std::numbers::pi * s / params.threshold) + 0.5);
}

void kinematics_backward_step(const JointModel& joint, const Pose& A,
                              const DampingParams& damping, const KinematicsBackwardMessage& in,
                              KinematicsBackwardMessage& out, JointKinematics& state) {
  // (i-1)T_n = A_i * iT_n, and V_(i+1) re-expressed in F_(i-1).
  out.tip.R.noalias() = A.R * in.tip.R;
  out.tip.p.noalias() = A.R * in.tip.p;
  out.tip.p += A.p;
  const Mat6 V = rotate_map(A.R, in.V);

  // Jacobian column of this joint at the flange point, in F_(i-1).
  const Vec3 axis = joint.axis();
  if (joint.is_revolute()) {
    state.h.head<3>() = axis.cross(out.tip.p - joint.axis_point());
    state.h.tail<3>() = axis;
  } else {
    state.h.head<3>() = axis;
    state.h.tail<3>().setZero();
  }

  // g = V h; W = V^T V, so h^T W h = |g|^2 and h^T W = (V^T g)^T: no 6x6 product needed.
  const Twist g = V * state.h;
  const double gg = g.squaredNorm();
  state.s = std::sqrt(gg);
  state.damping = bell_damping(state.s, damping);
  const double denom = state.damping + gg;
  if (denom > 0.0) {
    state.zeta.noalias() = (g.transpose() * V) / denom;
  } else {
    // p = 0 and a column the downstream joints already cover: this joint cannot contribute.
    state.zeta.setZero();
  }
  // V_i = V (I - h zeta) = V - g zeta.
  out.V = V;
  out.V.noalias() -= g * state.zeta;
  state.R = A.R;
}

Twist kinematics_forward_step(const JointKinematics& state, const Twist& eps, double& qdot) {
  const double u = state.zeta.dot(eps);
  qdot += u;
  const Twist residual = eps - state.h * u;
  return rotate_twist_back(state.R, residual);
}

Twist folded_reference(const Mat6& V1, const Twist& xref, int iterations) {
  // Horner-free sum of the series: the 6x6 matrix powers are never formed, only M-1 products of
  // V_1 with a vector.
  Twist term = xref;
  Twist sum = xref;
  for (int k = 1; k < iterations; ++k) {
    const Twist next = V1 * term;
    term = next;
    sum += term;
  }
  return sum;
}

Twist pose_error(const Pose& actual, const Pose& desired) {
  Twist e;
  e.head<3>() = desired.p - actual.p;
  e.tail<3>() = rotation_log(desired.R * actual.R.transpose());
  return e;
}

}  // namespace jb
