// The scenario layer (not blocks: it composes them). One run of the line-tracking task: a robot, a
// path, a controller generated as an IEC 61499 system file and run through the loader, driving the
// simulated arm in torque mode, with every cycle recorded. What `jb demo` runs and what the
// integration tests check.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/scenario/controller_system.hpp"
#include "jointblocks/scenario/path_timing.hpp"

namespace jb::scenario {

using blocks::DriveEvents;
using blocks::SimulatedArm;

/// What the run does with the path's timing before it starts (path_timing.hpp).
enum class TimingCheck {
  Off,    ///< run the path as given (rate-limited where it needs more)
  Check,  ///< a duration the joints' rate limits cannot follow is an error naming the one that can
  Auto,   ///< the shortest duration within kRateMargin of every rate limit
};

struct TrackingTask {
  std::string controller_model;  ///< the robot file the controller's parameters come from
  std::string sim_model;         ///< the robot file the simulator builds (usually a URDF)
  /// The folder the system file is written to: SIM_CONTROL.MODEL names sim_model relative to it,
  /// as SIM_CONTROL resolves it (empty: sim_model as given).
  std::filesystem::path system_dir;
  std::string base_link;     ///< a URDF tree's base link (empty: its root)
  std::string tip_link;      ///< a URDF tree's tip link (empty: its only leaf)
  std::vector<double> seed;  ///< where the start configuration's search begins
  /// The start itself, not searched for (an arm re-formed where the old one was held): its
  /// flange must be on the path's first point (1e-6 m). Empty: the start is searched for.
  std::vector<double> start;
  std::vector<double> start_rates;  ///< the start's joint rates (empty: at rest; needs `start`)
  double settle = 0.5;              ///< seconds simulated after the path's end
  TimingCheck timing = TimingCheck::Off;
  /// Choose the task from the chain (controller.task otherwise): task_the_arm_can_hold.
  bool choose_task = false;
  /// Add to controller.task the rotation about F_0's z, as the axis of the flange frame that
  /// stays vertical (flange_axis_along_base_z: a SCARA-like arm; an error for any other).
  bool world_yaw = false;
  ControllerSystemOptions controller;  ///< points, durations, gains, M, mode...
  /// Called with the simulated arm before the run (tests inject sensor faults here).
  std::function<void(SimulatedArm&)> prepare;

  /// The paper's distribution: every joint module (FIRST_LINK with joint 1, LAST_LINK with
  /// joint n), the planner and the reference (Task) and the simulator (Sim) on devices of their
  /// own; this process runs Sim, and every other device runs as a process of its own (`jb run
  /// --device`), linked by Fast DDS, in lockstep with the simulator.
  struct Distribution {
    bool enabled = false;
    std::string jb;         ///< the jb executable the other devices run in
    std::string partition;  ///< DDS partition (empty: one of its own)
    int domain = 0;
    std::string ros_namespace;   ///< the joint-state feed's (empty: /joint_states)
    double wait_s = 30.0;        ///< how long the devices may take to find each other
    std::filesystem::path logs;  ///< where each device's output goes (<device>.log)
    double watchdog_s = 0.015;   ///< a lockstep cycle that takes longer is a fault
    double hold_s = 0.3;         ///< how long the arm is held after one, then the run ends
    bool rt = false;             ///< SCHED_FIFO and a CPU each for this process and the others
  } distribution;
};

/// The controller a task runs, before any run: both chains, the start found for the path (at
/// rest on its first point), the generated system's options and its text. What `jb gen` writes
/// and `run_tracking` runs.
struct PreparedController {
  Chain controller_chain;
  Chain sim_chain;
  PoseSolution q0;
  ControllerSystemOptions options;
  long cycles = 0;    ///< the path and the settling time, in control periods
  PathTiming timing;  ///< the kinematic rehearsal at the duration chosen (empty: not checked)
  std::string system_text;
};

/// Loads the chains, checks the task, finds the start and generates the system file's text.
Result<PreparedController> prepare_controller(const TrackingTask& task);

/// What a distributed run saw besides the trajectory.
struct DistributedStats {
  int processes = 0;                ///< devices run as processes of their own (and this one)
  double messages_per_cycle = 0.0;  ///< every device's messages (links and drives) per cycle
  double cycles_per_s = 0.0;        ///< lockstep cycles per second of wall time (free-running)
  long missed_cycles = 0;           ///< cycles of the run that did not complete
  /// Refused by any device (NaN, old, skipped, malformed); absent where a device could not say
  /// (it was killed), as messages_per_cycle is then NaN.
  std::optional<std::uint64_t> rejected_messages;
  /// Events of a cycle already stepped (the joints' TORQUE_SET after their torques): ignored.
  std::uint64_t late_events = 0;
  std::vector<std::string> devices;
  /// A device that failed during the run (the watchdog's report; empty: none). The record then
  /// holds the cycles up to it and the hold after it.
  std::string failure;
  /// With a failure: the arm's time (s) of the cycle that did not complete, where the record
  /// reached it.
  std::optional<double> failed_at_s;
  std::vector<std::string> ended;  ///< how each other device's process ended ("J3: exit 5")
};

/// Everything recorded, one entry per cycle (per-joint columns are cycle-major: [k * n + i]).
struct TrackingRecord {
  int n = 0;
  std::vector<std::string> joint_names;
  std::vector<double> t;
  std::vector<double> q, qd, qd_des, tau, p;
  std::vector<Vec3> x, x_des;
  std::vector<double> deviation;  ///< distance of the flange from the path's line, m
  std::vector<char> damped;       ///< some joint was damped this cycle
  std::vector<char> saturated;    ///< ErrorVal limited the correction this cycle
  std::vector<int> rate_limited;  ///< per joint: cycles its RATE_LAW clamped the desired rate
  std::vector<double> cycle_times;
  std::vector<double> start_lateness;  ///< paced: each cycle's start after its time, s
  DriveEvents events;
  std::vector<double> q0;
  double duration = 0.0;     ///< the path's, s (what --duration auto chose)
  PathTiming timing;         ///< the rehearsal before the run (empty: not checked)
  double start_error = 0.0;  ///< |flange - first point| at rest at q0, m
  Vec3 final_position = Vec3::Zero();
  double final_error = 0.0;     ///< |flange - last point| after the run, m
  std::vector<double> final_q;  ///< the arm's joint positions after its last step
  std::vector<JointLimits> limits;
  std::string system_text;
  /// Set for a distributed run (whose qd_des and damping columns are NaN: those values live in
  /// the joint processes).
  std::optional<DistributedStats> distributed;
};

/// Generates the controller (written to `system_file`), loads it, runs it for the path's
/// duration plus `settle`, and returns the record. Errors (a bad model, a block that failed to
/// initialise, a run that stopped early) come back with the block's own message.
/// `progress` is called every 100 cycles with (cycle, cycles).
Result<TrackingRecord> run_tracking(const TrackingTask& task,
                                    const std::filesystem::path& system_file,
                                    const std::function<void(long, long)>& progress = {});

/// The same with the controller prepared already (prepare_controller(task)).
Result<TrackingRecord> run_tracking(const TrackingTask& task, const PreparedController& prepared,
                                    const std::filesystem::path& system_file,
                                    const std::function<void(long, long)>& progress = {});

}  // namespace jb::scenario

namespace jb::scenario {

/// The paper's SCARA task (Sec. V; docs/results.md): from (738, 307, 160) mm to
/// (-338, -728, 160) mm in 1 s with a quintic time law, M = 20, the controller's parameters from
/// the DH table and the simulator from the URDF. `examples` is the examples/ directory.
TrackingTask paper_scara_task(const std::filesystem::path& examples);

}  // namespace jb::scenario
