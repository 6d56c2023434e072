// What run_tracking records of each cycle, and where it reads it: the controller's outputs in
// this process (the probes), or, in a distributed run, the joints' reports that come with their
// torques and the path computed here. Internal to the scenario library.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/robot/cartesian_path.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/scenario/tracking_run.hpp"

namespace jb::scenario {

/// Read access to the controller's outputs a record needs (no copies), found once.
struct Probes {
  const Mat4* xd = nullptr;  ///< the planner's waypoint
  const Vec3* line_o = nullptr;
  const Vec3* line_d = nullptr;
  const bool* saturated = nullptr;         ///< ErrorVal's
  std::vector<const double*> qd_des;       ///< per joint: RATE_LAW's QD_CMD
  std::vector<const double*> damping;      ///< per joint: the backward step's P
  std::vector<const bool*> limited;        ///< per joint: RATE_LAW's LIMITED
  std::vector<std::string> status_blocks;  ///< whose STATUS says why a controller did not run
};
Result<Probes> find_probes(const rt::System& sys, const std::string& application, int n);

/// Every STATUS output of `paths` that is neither empty nor OK: why a controller did not start.
std::string failed_statuses(const rt::System& sys, const std::vector<std::string>& paths);

/// The planner's path, computed here from the same numbers as the planner's (a distributed run's
/// waypoints: the planner runs in another process).
Result<CartesianPath> reference_path(const ControllerSystemOptions& c, const Chain& controller,
                                     std::span<const double> q0);

/// The arm's observer: one row of `rec` per step. `reporter` (distributed) gives the joints'
/// rates, damping and limits as they reported them, `path` the waypoint; else `probes` does.
std::function<void(const blocks::SimulatedArm&)> cycle_recorder(
    TrackingRecord& rec, const Probes& probes, const blocks::DriveServer* reporter,
    const CartesianPath* path, const ControllerSystemOptions& c, long cycles,
    const std::function<void(long, long)>& progress);

/// What the arm kept of the whole run: its events, cycle and start times, the final state.
void finish_record(TrackingRecord& rec, const blocks::SimulatedArm& arm,
                   const ControllerSystemOptions& c);

}  // namespace jb::scenario
