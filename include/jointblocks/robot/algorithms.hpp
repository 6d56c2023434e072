// Whole-chain functions that run the per-joint steps in order, as the joint modules would,
// for tests, tools and benchmarks. The cycle functions (dp_*, inverse_dynamics) take caller-owned
// workspaces and spans and do not allocate.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "jointblocks/robot/dynamics_steps.hpp"
#include "jointblocks/robot/kinematics_steps.hpp"

namespace jb {

inline constexpr int kMaxJoints = 64;

/// How the M forward iterations of the inverse kinematics are run.
enum class IterationMode : std::uint8_t {
  Ring,    ///< the paper: M forward passes, joint n returning eps_n to joint 1 each time
  Folded,  ///< one pass from S_M xref (same numbers to round-off, 1/M of the messages)
};

/// The task: which components of the flange's twist (vx, vy, vz, wx, wy, wz, in the flange frame
/// F_n) the inverse kinematics tracks, 1 or 0 each, or how much each weighs (w >= 0). It gives
/// the backward phase's starting map V_(n+1) = diag(sqrt(task)) (task_start_map): the DP then
/// solves the least-squares problem weighted by diag(task), and the components of weight 0 in
/// the reference, and in every residual, never reach a joint rate. All ones (the pose) is the
/// paper's; (1, 1, 1, 0, 0, 0) is the position alone (the same in every frame).
inline Vec6 pose_task() {
  return Vec6::Ones();
}
inline Vec6 position_task() {
  return (Vec6() << 1, 1, 1, 0, 0, 0).finished();
}

struct DpOptions {
  int iterations = 20;  ///< M
  DampingParams damping;
  IterationMode mode = IterationMode::Folded;
  Vec6 task = pose_task();
};

/// Scratch state of one DP solve: what each joint keeps, and what joint 1 ends the backward
/// phase with.
struct DpWorkspace {
  std::array<JointKinematics, kMaxJoints> joints;
  Pose base_to_tip;            ///< 0T_n
  Mat6 V1 = Mat6::Identity();  ///< V_1, in the flange frame F_n (see KinematicsBackwardMessage)
  Vec6 task = Vec6::Ones();    ///< the task dp_backward ran with (the folded start needs it)

  /// V_1 re-expressed in F_0: the map from a reference twist to the residual of one pass.
  Mat6 V1_in_base() const { return rotate_map(base_to_tip.R, V1); }
};

/// 0T_n(q).
Pose forward_kinematics(const Chain& chain, std::span<const double> q);

/// The pose of every frame F_1..F_n in F_0 (out must have chain.size() entries).
void frame_poses(const Chain& chain, std::span<const double> q, std::span<Pose> out);

/// Geometric Jacobian at the flange point in F_0 (6 x n), columns from the backward phase.
Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Chain& chain, std::span<const double> q);

/// Backward phase, joint n down to 1.
void dp_backward(const Chain& chain, std::span<const double> q, const DampingParams& damping,
                 DpWorkspace& ws, const Vec6& task = pose_task());

/// Forward phase(s) after dp_backward: qdot for the reference twist xref (in F_0). Ring mode
/// with more than two passes first forms each joint's forward map (prepare_forward_map).
/// Returns the final residual xref - J qdot in F_0.
Twist dp_forward(const Chain& chain, DpWorkspace& ws, const Twist& xref, int iterations,
                 IterationMode mode, std::span<double> qdot);

/// Backward and forward phases: joint rates for xref. Returns the residual in F_0.
Twist dp_solve(const Chain& chain, std::span<const double> q, const Twist& xref,
               const DpOptions& options, std::span<double> qdot, DpWorkspace& ws);

/// What each joint keeps between the two recursions of one inverse-dynamics solve.
struct DynamicsWorkspace {
  std::array<JointDynamics, kMaxJoints> joints;
};

/// Joint torques (forces for prismatic joints) by recursive Newton-Euler, gravity g in F_0.
void inverse_dynamics(const Chain& chain, std::span<const double> q, std::span<const double> qd,
                      std::span<const double> qdd, const Vec3& gravity, std::span<double> tau,
                      DynamicsWorkspace& ws, const Wrench& tip_wrench = {});

/// The same with a per-thread workspace (set up once per thread; no allocation after that).
void inverse_dynamics(const Chain& chain, std::span<const double> q, std::span<const double> qd,
                      std::span<const double> qdd, const Vec3& gravity, std::span<double> tau,
                      const Wrench& tip_wrench = {});

/// The joint-space mass matrix, one RNE per column (tests and tools; allocates).
Eigen::MatrixXd mass_matrix(const Chain& chain, std::span<const double> q);

/// A configuration placing the flange at `target`, by repeated DP steps from `seed` (each step
/// moves by the rates for the twist pose_error(current, target); joints kept within their
/// limits). Set-up, not the control cycle (allocates). `residual` is the final |position error|.
struct PoseSolution {
  std::vector<double> q;
  double position_error = 0.0;
  double orientation_error = 0.0;
};
/// `position_only`: the orientation is free (the steps ask for no rotation, as far as they can).
PoseSolution solve_pose(const Chain& chain, const Pose& target, std::span<const double> seed,
                        int steps = 500, bool position_only = false);

/// Potential energy of the chain in gravity g (tests: tau_gravity = dU/dq).
double potential_energy(const Chain& chain, std::span<const double> q, const Vec3& gravity);

}  // namespace jb
