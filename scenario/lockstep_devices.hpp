// The distributed run's other devices, as the simulator's process (run_tracking) sees them:
// started as `jb run --device` processes, watched in lockstep, stopped and counted. Internal to
// the scenario library.
#pragma once

#include <string>
#include <vector>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/child_process.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/scenario/tracking_run.hpp"

namespace jb::scenario {

/// Every device of the system but the simulator's: a `jb run --device` of its own, on the same
/// file and partition, its output into <logs>/<device>.log and its outcome into
/// <logs>/<device>.outcome.json.
Result<bool> spawn_devices(const TrackingTask& task, const rt::System& system,
                           const std::filesystem::path& system_file, const std::string& partition,
                           std::vector<ChildProcess>& children,
                           std::vector<std::string>& child_devices);

/// After a distributed run: the other devices stopped (one that saw the failure ends by itself
/// first), and what every device sent and refused, from this one's counters and the others'
/// outcome files. `controlled`: the cycles the controller completed.
DistributedStats stop_and_count(const TrackingTask& task, const rt::System& system,
                                const blocks::DriveLinks& drive_links,
                                std::vector<ChildProcess>& children,
                                const std::vector<std::string>& child_devices,
                                const std::string& failure, long controlled, long cycles);

/// A distributed run from its start: until the arm has made every step, a device has ended (the
/// watchdog having had its say), or nothing moved for the devices' wait. A device that failed
/// starts the hold; the run ends after it, with `failure` and `failed_cycle` set. Returns the
/// free-running rate, steps per second of wall time from the first step seen to the last.
double watch_lockstep(const TrackingTask& task, const SimulatedArm& arm,
                      const blocks::DriveServer& server, std::vector<ChildProcess>& children,
                      long cycles, std::string& failure, long& failed_cycle);

}  // namespace jb::scenario
