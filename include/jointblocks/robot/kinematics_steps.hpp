// The per-joint steps of the distributed inverse kinematics (Casalino-Turetta dynamic
// programming, Section II of the paper; docs/algorithm.md).
//
// Each step is a pure function of one joint's own parameters, its own q_i and the message its
// neighbour sent. Nothing here allocates, locks or logs: these run inside the control cycle.
#pragma once

#include "jointblocks/robot/chain.hpp"

namespace jb {

/// The bell-shaped damping p(s): lambda_max^2 (0.5 cos(pi s / s0) + 0.5) for s < s0, else 0.
/// s = ||V_(i+1) h_i|| measures how much of joint i's column the downstream joints leave
/// uncovered; it falls to 0 at a singularity.
struct DampingParams {
  double lambda_max = 0.0;  ///< damping at s = 0 is lambda_max^2
  double threshold = 0.0;   ///< s0: no damping at or above it
};
double bell_damping(double s, const DampingParams& params);

/// What joint i+1 sends to joint i in the backward phase: the flange pose iT_n (in F_i) and
/// V_(i+1). V travels expressed in the flange frame F_n, not in F_i: every quantity the step
/// derives from it (||V h||, zeta h, the update) is invariant under that change of frame, and
/// keeping V in one frame spares each joint the 6x6 rotation Rb V Rb^T (216 multiplications);
/// the joint rotates its 6-vector h into F_n instead (18). LastLink sends (identity, identity).
struct KinematicsBackwardMessage {
  Pose tip;
  Mat6 V = Mat6::Identity();
};

/// What joint i keeps from its backward step for its forward steps (all in F_(i-1)).
struct JointKinematics {
  Pose A;                   ///< A_i(q_i): F_i -> F_(i-1) (the Dynamics step of the joint reuses it)
  Twist h = Twist::Zero();  ///< Jacobian column at the flange point
  RowVec6 zeta = RowVec6::Zero();
  double s = 0.0;        ///< ||V_(i+1) h||, the damping's argument
  double damping = 0.0;  ///< p_i
  /// The forward step as one linear map, eps -> diag(R^T, R^T) (I - h zeta) eps, formed by
  /// prepare_forward_map() when the joint will run many forward steps (ring mode): each is then
  /// one 6x6 product instead of two rotations and an update.
  Mat6 pass = Mat6::Identity();
  bool has_pass_map = false;
};

/// Backward step of joint i: from A_i(q_i) and joint i+1's message, the message to joint i-1
/// ((i-1)T_n in F_(i-1), V_i in F_n) and the joint's own state for the forward phase.
void kinematics_backward_step(const JointAxis& axis, const Pose& A, const DampingParams& damping,
                              const KinematicsBackwardMessage& in, KinematicsBackwardMessage& out,
                              JointKinematics& state);
inline void kinematics_backward_step(const JointModel& joint, const Pose& A,
                                     const DampingParams& damping,
                                     const KinematicsBackwardMessage& in,
                                     KinematicsBackwardMessage& out, JointKinematics& state) {
  kinematics_backward_step(joint.joint_axis(), A, damping, in, out, state);
}

/// Forward step of joint i: eps arrives in F_(i-1); the joint adds u = zeta eps to its rate and
/// returns the residual eps - h u rotated into F_i, for joint i+1.
/// (Inline: the ring mode runs it n M times a cycle.)
inline Twist kinematics_forward_step(const JointKinematics& state, const Twist& eps, double& qdot) {
  const double u = state.zeta.dot(eps);
  qdot += u;
  if (state.has_pass_map) return state.pass * eps;
  const Twist residual = eps - state.h * u;
  return rotate_twist_back(state.A.R, residual);
}

/// Forms JointKinematics::pass after the backward step (worth it for more than a few passes).
void prepare_forward_map(JointKinematics& state);

/// The folded start at joint 1 (beyond the paper): the result of M ring iterations equals one
/// forward pass started from S_M xref, S_M = I + V_1 + ... + V_1^(M-1). Returns S_M xref
/// (V_1 and xref in the same frame).
Twist folded_reference(const Mat6& V1, const Twist& xref, int iterations);

/// The same for twists in F_0 when V_1 is in F_n (as the backward phase leaves it): rotates
/// xref into F_n, sums the series there and rotates the result back. R0n = 0R_n.
Twist folded_reference_in_base(const Mat6& V1_flange, const Mat3& R0n, const Twist& xref,
                               int iterations);

/// A task's weights w over the flange twist's components (vx vy vz wx wy wz in F_n): the
/// backward phase starts from V_(n+1) = diag(sqrt(w)) and then solves the least squares
/// weighted by diag(w). A 0/1 selection is its own square root. A weight that is negative or
/// not finite gives NaN in V_(n+1) (no rate follows from it).
Mat6 task_start_map(const Vec6& task);

/// Whether every weight is 0 or 1 (a selection).
bool is_selection(const Vec6& task);

/// What the folded series needs of V_1 = diag(sqrt(w)) P (P the map from a twist to the
/// residual of one pass): P on the components the rates read, diag(w)^+1/2 V_1. For a selection
/// that is V_1 itself (its unselected rows are zero already), returned as it is.
Mat6 residual_map(const Mat6& V1, const Vec6& task);

/// Pose error in F_0: [p_des - p; rotation vector of R_des R^T]. Driving the flange with the
/// twist psi * error closes both position and orientation.
Twist pose_error(const Pose& actual, const Pose& desired);

}  // namespace jb
