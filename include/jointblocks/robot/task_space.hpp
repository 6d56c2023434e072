// Which components of the flange's twist an arm can track everywhere (docs/algorithm.md "Task
// spaces"). A task is a 0/1 selection over (vx, vy, vz, wx, wy, wz) in the flange frame F_n,
// the DP's V_(n+1) (algorithms.hpp).
#pragma once

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"

namespace jb {

/// The task `--task auto` chooses: the pose for six or more joints of rank 6, and for arms whose
/// revolute axes are all parallel and which can turn about that axis besides placing the flange (a
/// SCARA: what it cannot turn about stays as it is). Otherwise the position, and the rotation
/// about the last revolute joint's axis where that axis is one of F_n's (it is fixed in F_n),
/// as far as the arm has joints for them: an arm of rank 3 (a SCARA without its tool roll) gets
/// the position alone.
Vec6 task_the_arm_can_hold(const Chain& chain);

/// The axis of F_n (0, 1, 2 for x, y, z) that stays parallel to F_0's z in every
/// configuration, for a rotation about the base's vertical ("yaw"): there is one where every
/// revolute joint turns about a line parallel to F_0's z and one axis of F_n is (a SCARA). For
/// any other arm a rotation about F_0's z is about no fixed axis of the flange; the error
/// names the joint that turns about another.
Result<int> flange_axis_along_base_z(const Chain& chain);

/// The rank of the arm's Jacobian away from its singularities (at a configuration spread over
/// the joints' ranges).
int generic_rank(const Chain& chain);

}  // namespace jb
