// The per-joint steps of the distributed inverse kinematics (Casalino-Turetta dynamic
// programming, Section II of the paper; DESIGN.md, "The control cycle").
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

/// What joint i+1 sends to joint i in the backward phase, in F_i:
/// the flange pose iT_n and V_(i+1). LastLink sends (identity, identity).
struct KinematicsBackwardMessage {
  Pose tip;
  Mat6 V = Mat6::Identity();
};

/// What joint i keeps from its backward step for its forward steps (all in F_(i-1)).
struct JointKinematics {
  Mat3 R = Mat3::Identity();     ///< rotation of A_i: F_i -> F_(i-1)
  Twist h = Twist::Zero();       ///< Jacobian column at the flange point
  RowVec6 zeta = RowVec6::Zero();
  double s = 0.0;                ///< ||V_(i+1) h||, the damping's argument
  double damping = 0.0;          ///< p_i
};

/// Backward step of joint i: from A_i(q_i) and joint i+1's message, the message to joint i-1
/// ((i-1)T_n and V_i in F_(i-1)) and the joint's own state for the forward phase.
void kinematics_backward_step(const JointModel& joint, const Pose& A,
                              const DampingParams& damping, const KinematicsBackwardMessage& in,
                              KinematicsBackwardMessage& out, JointKinematics& state);

/// Forward step of joint i: eps arrives in F_(i-1); the joint adds u = zeta eps to its rate and
/// returns the residual eps - h u rotated into F_i, for joint i+1.
Twist kinematics_forward_step(const JointKinematics& state, const Twist& eps, double& qdot);

/// The folded start at joint 1 (beyond the paper): the result of M ring iterations equals one
/// forward pass started from S_M xref, S_M = I + V_1 + ... + V_1^(M-1). Returns S_M xref.
Twist folded_reference(const Mat6& V1, const Twist& xref, int iterations);

/// Pose error in F_0: [p_des - p; rotation vector of R_des R^T]. Driving the flange with the
/// twist psi * error closes both position and orientation.
Twist pose_error(const Pose& actual, const Pose& desired);

}  // namespace jb
