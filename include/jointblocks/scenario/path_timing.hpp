// Reachable timing: before a run, a kinematic rehearsal of the path (the controller's own DP
// inverse kinematics and tracking law, integrated without dynamics and without rate limits)
// says what joint rates and positions the path needs, so that a duration the arm cannot follow
// is reported before the run, with the duration that would work, and `--duration auto` can pick
// the shortest one that keeps every joint within its rate limit.
#pragma once

#include <span>
#include <string>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"
#include "jointblocks/scenario/controller_system.hpp"

namespace jb::scenario {

/// What `--duration auto` leaves of each joint's rate limit: the rehearsal's peak rate is at
/// most this fraction of it. The torque-controlled run peaks within 1 % of its rehearsal on the
/// SCARA and the iiwa 14 (docs/results.md); the other 9 % are for what the rehearsal does not
/// see: a load the model lacks, a disturbance, the rate feedback's transients.
inline constexpr double kRateMargin = 0.9;

struct PathTiming {
  double duration = 0.0;     ///< the path's duration rehearsed, s
  double worst_ratio = 0.0;  ///< the largest |qdot_i| / velocity limit_i along the path
  int worst_joint = -1;      ///< the joint of it (-1: no joint moves)
  double worst_time = 0.0;   ///< when, s from the start
  double worst_rate = 0.0;   ///< the rate it needs there
  int outside_joint = -1;    ///< a joint the path takes beyond its position limits (-1: none)
  double outside_value = 0.0;
  double outside_time = 0.0;
};

/// Rehearses the path of `c` (its points, durations, law and gains) from q0 at rest.
PathTiming rehearse_timing(const Chain& chain, std::span<const double> q0,
                           const ControllerSystemOptions& c);

/// The factor by which to scale every segment's duration so that the rehearsal's peak rate is
/// kRateMargin of its joint's limit, the total rounded up to the next 10 ms. An error names the
/// joint when no duration works (the path leaves a joint's position limits).
Result<double> shortest_duration_scale(const Chain& chain, std::span<const double> q0,
                                       const ControllerSystemOptions& c);

/// The total duration of the path of `c`.
double path_duration(const ControllerSystemOptions& c);

}  // namespace jb::scenario
