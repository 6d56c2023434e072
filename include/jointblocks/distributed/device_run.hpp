// A system, or one device of a distributed system, run from its start to its outcome: its
// links to the other devices over DDS, the start barrier, the watchdog and the hold, the end and
// the report. `jb run` is a thin caller; `jb module run` and `jb assemble` run it on threads.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/distributed/device_outcome.hpp"
#include "jointblocks/runtime/system.hpp"

namespace jb::blocks {
class SimulatedArm;
}

namespace jb::distributed {

/// What a host that runs devices on threads of its own (`jb assemble`, `jb module run`) tells a
/// run, and learns of it, while it goes. Under one, a simulator that holds its arm (on a fault
/// or asked to) does not end on its own: the host ends it, once the arm is re-formed.
struct RunControl {
  /// in: the simulator's device shows the arm's state (q, qd, the torques of the last step) to
  /// this at the start of every cycle and at the end, on SIM_CONTROL's thread (it must not
  /// allocate or block), in place of the joint-state feed. Set before the run starts.
  std::function<void(std::span<const double>, std::span<const double>, std::span<const double>)>
      observe;
  std::string hold_reason;           ///< why the hold is asked for (set before `hold`)
  std::atomic<bool> hold{false};     ///< in: the simulator's device holds its arm now
  std::atomic<bool> end{false};      ///< in: the run ends now, as at --for (a start barrier too)
  std::atomic<bool> faulted{false};  ///< out: the simulator's device holds its arm on a fault
  std::atomic<bool> loaded{false};   ///< out: the system file is read (it is not read again)
  std::atomic<bool> started{false};  ///< out: past the start barrier, the resources started
  /// out: steady_clock's nanoseconds when the simulator's first cycle began (0: not yet)
  std::atomic<std::int64_t> first_cycle_ns{0};
};

/// How to run: `jb run`'s options, one field each (durations as IEC 61499 TIME text, checked
/// when the run opens, so a bad one is named before anything runs).
struct DeviceRunOptions {
  std::string file;
  std::string device;
  std::string app;
  std::string duration;
  bool trace = false;
  std::vector<std::string> type_dirs;
  bool prefer_type_files = false;
  int domain = -1;        ///< DDS domain (-1: $JB_DDS_DOMAIN or 0)
  std::string partition;  ///< DDS partition (empty: $JB_DDS_PARTITION or jb-<file stem>)
  std::vector<std::string> interfaces;       ///< DDS interfaces (empty: loopback only)
  std::string fbdk_interface;                ///< where fbdk[].ip multicast goes (empty: loopback)
  std::vector<std::string> peers;            ///< hosts to discover by unicast (with --interface)
  std::vector<std::string> foreign_devices;  ///< devices that are no jb process (a FORTE)
  std::string wait = "10s";                  ///< how long to wait for the other devices
  std::string watchdog = "15ms";             ///< a lockstep cycle that takes longer is a fault
  std::string hold = "1s";                   ///< how long the simulator holds the arm after one
  unsigned joint_states_every = 10;  ///< ROS 2's /joint_states every this many cycles (0: off)
  std::string ros_namespace;         ///< the feed's ROS 2 namespace (empty: the global one)
  bool rt = false;                   ///< SCHED_FIFO (and --cpu) for this process
  int cpu = -1;                      ///< with --rt: the CPU to pin to (-1: none)
  std::string outcome;               ///< where the run's outcome goes as JSON (empty: nowhere)
  RunControl* control = nullptr;     ///< a host's, if the run has one (not an option)
  /// The process's stop flag (its SIGINT and SIGTERM set it; the caller owns the handlers): the
  /// run ends as at --for, a start barrier too. Null: none.
  const std::atomic<bool>* stop = nullptr;
};

/// The system of `o.file` as jb runs it: the joint blocks' types on the path after the user's,
/// a chain's task checked before anything is built; `transport` and `services` as
/// rt::SystemOptions has them.
Result<std::unique_ptr<rt::System>> load_system(
    const DeviceRunOptions& o, bool manual_clock, rt::Transport* transport = nullptr,
    std::shared_ptr<rt::SystemServices> services = nullptr);

/// Runs `o` to its end; returns its exit code (common/exit_codes.hpp), and what a supervisor
/// reads of the run in `out`.
int run_device(const DeviceRunOptions& o, DeviceOutcome& out);

/// The arm's joint values, each to the last bit (" %.17g" each): runs compare them as text.
std::string exact_joint_values(const jb::blocks::SimulatedArm& arm);
/// SIM_CONTROL made or drove at least one arm of the system, and every one has run its CYCLES.
/// A generated controller's system ends there, as `jb demo`'s run does.
bool simulations_ended(const rt::System& system);
/// The same for every system that shares `services` (a served device's resources).
bool simulations_ended(rt::SystemServices& services);

/// "2s", "500ms", "T#1m": an IEC 61499 TIME, with or without its T#; nullopt if it is not one.
std::optional<std::chrono::nanoseconds> parse_duration(const std::string& text);

}  // namespace jb::distributed
