// Drives across processes. The simulated arm lives in the simulator's device; a joint module on
// a device of its own reaches its drive there:
//
//   the simulator's DriveServer publishes, at the start of every cycle k, the state of every
//   joint of the arm with k (topic "drive/<name>/state"), before SIM_CONTROL emits CYCLE;
//   a joint process's RemoteDrive answers GET_ANGLE's read for cycle k with that state (waiting
//   for it, bounded), and sends SET_TORQUE's torque with k (topic "drive/<name>/torque");
//   the DriveServer takes a torque of the current cycle into the arm on SIM_CONTROL's thread and
//   lets SIM_CONTROL step when the last one is in (lockstep). A torque of another cycle, a NaN
//   or a joint that does not exist is refused and counted.
//
// So a distributed run computes what an in-process run computes, message by message.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/common/cycle_histogram.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/transport.hpp"

namespace jb::blocks {

/// What a drive link counted.
struct DriveLinkCounters {
  std::atomic<std::uint64_t> states{0};   ///< published (server) or taken (remote drive)
  std::atomic<std::uint64_t> torques{0};  ///< taken (server) or sent (remote drive)
  std::atomic<std::uint64_t> refused{0};  ///< wrong cycle, NaN, unknown joint, malformed
  std::atomic<std::uint64_t> late{0};     ///< a read that timed out waiting for its cycle
};

/// A joint process that stopped answering, as the simulator's watchdog saw it.
struct DriveFault {
  std::uint64_t cycle = 0;          ///< the cycle that did not complete
  std::vector<int> missing_joints;  ///< joints (0-based) whose torque of that cycle is not in
  std::string who;                  ///< the device named (empty until one is)
  std::int64_t detected_ns = 0;     ///< CLOCK_MONOTONIC when it was seen
  std::int64_t cycle_began_ns = 0;
  std::int64_t last_torque_ns = 0;  ///< the last torque taken before it
  bool stuck = false;               ///< late past kStuckAfter with every device beating
  /// Not a failure: a hold asked for (DriveServer::hold_now), and why (an arm re-formed).
  std::string requested;
  /// How much later than its tick the watchdog woke to see it: the time the host held this
  /// process (a VM's steal time), by which the detection came later than it could have.
  std::int64_t watchdog_late_ns = 0;
};

/// How late a cycle may be while every device still beats before the watchdog calls it a fault
/// (a process alive but stuck). A dead one is caught by its silence long before: a lockstep cycle
/// late by the watchdog's limit with every device beating is the host's scheduling (a 2-core VM
/// holds a process for 15 ms now and then), not a failure.
inline constexpr std::chrono::milliseconds kStuckAfter{100};

class DriveServer {
 public:
  /// `devices`: how many devices (processes) have joints on this drive.
  static Result<std::unique_ptr<DriveServer>> create(rt::Transport& transport,
                                                     const std::string& name, int dof, int devices);
  ~DriveServer();

  /// SIM_CONTROL at INIT, on its thread: the arm served, the resource to apply torques on, and
  /// what to call when one is applied. An error if the arm does not have `dof` joints.
  std::string attach(std::shared_ptr<SimulatedArm> arm, rt::Resource& resource,
                     std::function<void()> torque_written);
  /// SIM_CONTROL when it goes: also ends the watchdog (it posts to SIM_CONTROL's resource).
  void detach();
  /// SIM_CONTROL at the start of cycle `k`, on its thread: publishes the arm's state.
  void begin_cycle(std::uint64_t k);
  /// SIM_CONTROL when its last cycle is done (`all_run`: its CYCLES) or the hold begins: no
  /// cycle to watch any more.
  void end_cycles(bool all_run);
  /// Whether SIM_CONTROL has run all its CYCLES (lock-free: the main thread asks).
  bool all_run() const { return all_run_.load(std::memory_order_acquire); }

  /// What the arm's state is shown to besides the joints (ROS 2's /joint_states): `f` sees q,
  /// qd and the torques of the last step at the start of every `every`-th cycle and at the end,
  /// on SIM_CONTROL's thread (it must not allocate or block).
  using StateObserver = std::function<void(std::span<const double> q, std::span<const double> qd,
                                           std::span<const double> tau)>;
  void observe_states(StateObserver f, unsigned every) {
    state_observer_ = std::move(f);
    observe_every_ = every == 0 ? 1 : every;
  }
  /// Called at attach(), on SIM_CONTROL's thread at INIT, with the arm (to set up what needs
  /// its joint names).
  void on_attach(std::function<void(const SimulatedArm&)> f) { on_attach_ = std::move(f); }

  const DriveLinkCounters& counters() const { return counters_; }
  /// Each completed cycle's time, from its states sent to its last torque taken.
  const CycleHistogram& cycle_times() const { return cycle_times_; }
  int dof() const { return dof_; }
  const std::string& name() const { return name_; }
  /// What each joint reported with its torque of the cycle being stepped (RemoteDrive::report):
  /// its desired rate (QD_CMD), its damping (P) and whether its rate law limited it (NaN, NaN,
  /// false until it reports). Read on SIM_CONTROL's thread (the arm's observer): the torques'
  /// own thread writes them there before the torque that steps the arm.
  std::span<const double> reported_rates() const { return reported_rate_; }
  std::span<const double> reported_damping() const { return reported_damping_; }
  std::span<const char> reported_limited() const { return reported_limited_; }
  /// The arm served (null before SIM_CONTROL's INIT and after it has gone).
  const SimulatedArm* arm() const { return arm_.get(); }

  /// The watchdog on the cycle numbers: a cycle whose torques are not all in within a third of
  /// `limit` while `who` names a device (one that stopped beating: the heartbeat's view), or
  /// within max(`limit`, kStuckAfter) at all, is a fault. From then on the hold (on_hold) runs on
  /// SIM_CONTROL's thread every `period` in place of the cycle, and fault() tells; `who` is
  /// asked again every period until it names the device.
  void watch(std::chrono::microseconds limit, std::chrono::microseconds period,
             std::function<std::string()> who);
  /// Ends the watchdog (before what `who` uses goes). Idempotent; detach() calls it too.
  void stop_watch();
  /// Begins the hold now, as the watchdog would on a fault, without one: the arm is about to
  /// be re-formed (`why` is the fault's `requested`). Works once watch() runs; idempotent.
  void hold_now(const std::string& why);
  /// CLOCK_MONOTONIC (steady_clock) when SIM_CONTROL began its first cycle (0: not yet).
  std::int64_t first_cycle_ns() const { return first_cycle_ns_.load(std::memory_order_acquire); }
  /// Whether the watchdog has seen a fault (lock-free).
  bool faulted() const { return faulted_.load(std::memory_order_acquire); }
  /// SIM_CONTROL at INIT: what holding is.
  void on_hold(std::function<void()> hold) { hold_ = std::move(hold); }
  std::optional<DriveFault> fault() const;
  /// Whether the joints' side of both topics is there: every device's.
  bool connected() const;

 private:
  DriveServer() = default;
  void receive(std::uint64_t cycle, std::span<const std::byte> bytes);
  void apply(std::size_t joint);

  struct Pending {
    std::atomic<std::uint64_t> cycle{0};
    std::atomic<double> tau{0.0};
    std::atomic<double> rate{0.0}, damping{0.0};
    std::atomic<bool> limited{false};
  };
  std::vector<double> reported_rate_, reported_damping_;
  std::vector<char> reported_limited_;
  std::string name_;
  int dof_ = 0;
  int devices_ = 1;
  rt::Transport::Outbound* state_ = nullptr;
  rt::Transport::Inbound* torque_ = nullptr;
  std::vector<std::byte> buffer_;
  std::unique_ptr<Pending[]> pending_;
  std::shared_ptr<SimulatedArm> arm_;
  rt::Resource* resource_ = nullptr;
  bool run_inline_ = false;  ///< a torque may step the arm on the transport's thread
  std::function<void()> torque_written_;
  std::atomic<std::uint64_t> cycle_{0};  ///< the cycle being computed (0: none)
  std::atomic<std::int64_t> cycle_began_{0};
  std::atomic<std::int64_t> last_torque_{0};
  std::atomic<int> torques_in_{0};
  DriveLinkCounters counters_;
  CycleHistogram cycle_times_;
  std::function<void()> hold_;
  StateObserver state_observer_;
  unsigned observe_every_ = 1;
  std::function<void(const SimulatedArm&)> on_attach_;
  std::thread watchdog_;
  std::atomic<bool> stop_{false};
  /// Wakes the watchdog's sleep (up to a third of its limit) at stop_watch() and hold_now().
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::atomic<bool> faulted_{false};
  std::atomic<bool> all_run_{false};
  std::atomic<bool> hold_requested_{false};
  std::atomic<std::int64_t> first_cycle_ns_{0};
  std::string hold_reason_;  ///< guarded by fault_mutex_
  mutable std::mutex fault_mutex_;
  std::optional<DriveFault> fault_;
};

class RemoteDrive final : public JointDrive {
 public:
  /// `read_timeout`: how long a read waits for its cycle's state before it gives NaN (the first
  /// cycle may take longer: the start).
  static Result<std::shared_ptr<RemoteDrive>> create(rt::Transport& transport,
                                                     const std::string& name, int dof,
                                                     std::chrono::microseconds read_timeout);

  int dof() const override { return dof_; }
  void read(int joint, std::uint64_t cycle, double& q, double& qd) const override;
  void write(int joint, std::uint64_t cycle, double tau) override;
  const DriveLinkCounters& counters() const { return counters_; }
  bool connected() const;
  /// What the torque of `joint` is sent with, read when it is written (on that joint's thread):
  /// the joint module's desired rate, damping and rate-limit flag, so that the simulator's side
  /// records every column a run in one process records. Null: NaN (not recorded).
  struct Report {
    const double* rate = nullptr;
    const double* damping = nullptr;
    const bool* limited = nullptr;
  };
  void report(int joint, Report r);

 private:
  RemoteDrive() = default;
  void receive(std::uint64_t cycle, std::span<const std::byte> bytes);

  /// The latest state, guarded by a sequence count (odd while it is written).
  struct State {
    std::atomic<std::uint64_t> version{0};
    std::atomic<std::uint64_t> cycle{0};
    std::vector<std::atomic<double>> q, qd;
  };
  std::string name_;
  int dof_ = 0;
  std::chrono::microseconds timeout_{0};
  rt::Transport::Inbound* state_in_ = nullptr;
  rt::Transport::Outbound* torque_out_ = nullptr;
  std::unique_ptr<State> state_;
  std::vector<Report> reports_;
  /// Per joint, for reads and writes of kUnnumberedCycle: the cycle of the state last read and
  /// of the torque last sent (each joint's blocks run on one thread, its resource's).
  struct Unnumbered {
    std::uint64_t read = 0, written = 0;
  };
  mutable std::vector<Unnumbered> unnumbered_;
  mutable DriveLinkCounters counters_;
};

/// The drives of one device's process in a distributed system: for each drive name, a server
/// where the simulator (SIM_CONTROL) of that drive runs here and joint blocks (GET_ANGLE,
/// SET_TORQUE) elsewhere use it; a remote drive where those joint blocks run here and the
/// simulator elsewhere. Found from the blocks' DRIVE and JOINT parameters; registered in the
/// DriveRegistry for as long as this lives.
class DriveLinks {
 public:
  static Result<std::unique_ptr<DriveLinks>> open(const rt::System& system,
                                                  rt::Transport& transport,
                                                  std::chrono::microseconds read_timeout);
  ~DriveLinks();
  bool connected() const;
  /// "serves drive 'arm' (4 joints) to other devices", "reads drive 'arm' of another device".
  std::vector<std::string> describe() const;
  const std::vector<std::unique_ptr<DriveServer>>& servers() const { return servers_; }
  const std::vector<std::shared_ptr<RemoteDrive>>& remotes() const { return remotes_; }
  /// The devices that serve the remote drives (where their SIM_CONTROL runs).
  const std::vector<std::string>& server_devices() const { return server_devices_; }

 private:
  DriveLinks() = default;
  std::shared_ptr<rt::SystemServices> services_;  ///< its system's: where the drives are named
  std::vector<std::unique_ptr<DriveServer>> servers_;
  std::vector<std::shared_ptr<RemoteDrive>> remotes_;
  std::vector<std::string> names_;         ///< remote drives registered
  std::vector<std::string> server_names_;  ///< servers registered
  std::vector<std::string> descriptions_;
  std::vector<std::string> server_devices_;
};

}  // namespace jb::blocks
