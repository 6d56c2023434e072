// The drives the joint modules' service blocks talk to (GetAngle reads one, SetTorque writes
// one), and the simulated arm that provides them here: a BulletArm in torque mode that SimControl
// steps once every joint's torque of a cycle has arrived (lockstep).
//
// Drives are found by name, as a fieldbus node is by address: a block's DRIVE parameter names
// the arm, its JOINT parameter the axis (1-based). A host program (`jb demo`) may register an arm
// before the network starts; otherwise SimControl creates it from its MODEL parameter.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"
#include "jointblocks/sim/bullet_arm.hpp"

namespace jb::rt {
class Block;
class SystemServices;
}  // namespace jb::rt

namespace jb::blocks {

/// What the safety checks of the drive blocks counted (reported in the demo's summary).
struct DriveEvents {
  std::vector<int> torque_saturations;  ///< per joint: torques clamped to the effort limit
  std::vector<int> nonfinite_torques;   ///< per joint: torques held because they were not finite
  std::vector<int> nonfinite_readings;  ///< per joint: readings held because they were not finite
  void resize(int n) {
    for (auto* v : {&torque_saturations, &nonfinite_torques, &nonfinite_readings})
      v->assign(static_cast<std::size_t>(n), 0);
  }
};

/// One robot's joint drives, for the control cycle `cycle` (the cycle number of the resource
/// that reads or writes; 0 outside cycles). A drive in this process (the simulated arm) has one
/// state; a drive reached across processes (RemoteDrive) waits for the state of that cycle.
/// Reads may return non-finite values (a failed sensor, a state that did not come); the blocks
/// guard against them. Writes take torques already checked finite and within the effort limit.
class JointDrive {
 public:
  virtual ~JointDrive() = default;
  virtual int dof() const = 0;
  virtual void read(int joint, std::uint64_t cycle, double& q, double& qd) const = 0;
  virtual void write(int joint, std::uint64_t cycle, double tau) = 0;
  /// What the drive blocks counted against this drive.
  DriveEvents& events() { return events_; }
  const DriveEvents& events() const { return events_; }

 protected:
  DriveEvents events_;
};

class DriveServer;

class SimulatedArm final : public JointDrive {
 public:
  /// An arm at rest at q0 (empty: all zero).
  static Result<std::shared_ptr<SimulatedArm>> create(const Chain& chain,
                                                      std::span<const double> q0,
                                                      const BulletArmOptions& options = {});

  int dof() const override { return n_; }
  void read(int joint, std::uint64_t cycle, double& q, double& qd) const override;
  void write(int joint, std::uint64_t cycle, double tau) override;
  /// Without a cycle (the simulator's own callers, tests).
  void read(int joint, double& q, double& qd) const { read(joint, 0, q, qd); }
  void write(int joint, double tau) { write(joint, 0, tau); }

  const Chain& chain() const { return chain_; }
  double time_step() const { return arm_->time_step(); }
  double time() const { return static_cast<double>(steps_) * arm_->time_step(); }
  long steps() const { return steps_; }
  /// SIM_CONTROL ran the CYCLES it was given (set at its DONE, cleared at its INIT): a host
  /// that runs a system until its simulation is over reads this from another thread.
  bool ended() const { return ended_.load(std::memory_order_acquire); }
  void set_ended(bool e) { ended_.store(e, std::memory_order_release); }
  /// True when every joint has a torque for this step.
  bool all_torques_written() const { return written_ == n_; }
  /// Steps the simulation with the torques written (then clears them) and refreshes the state.
  void step();

  std::span<const double> q() const { return q_; }
  std::span<const double> qd() const { return qd_; }
  /// The torques of the current step (written by SetTorque), once step() has begun.
  std::span<const double> applied_torques() const { return applied_; }
  Pose flange_pose() const { return arm_->flange_pose(); }

  /// Called by step() before the physics advances, with the state the controller read and the
  /// torques it wrote (the demo's recorder); must not throw or allocate.
  void set_observer(std::function<void(const SimulatedArm&)> observer) {
    observer_ = std::move(observer);
  }
  /// Fault injection for tests: readings of `joint` are NaN for `count` steps from step `from`.
  void inject_reading_fault(int joint, long from, long count);

  /// Controller compute time per cycle, as SimControl measured it (seconds).
  std::vector<double>& cycle_times() { return cycle_times_; }
  const std::vector<double>& cycle_times() const { return cycle_times_; }

 private:
  SimulatedArm() = default;
  Chain chain_;
  std::unique_ptr<BulletArm> arm_;
  int n_ = 0;
  long steps_ = 0;
  int written_ = 0;
  std::vector<double> q_, qd_, tau_, applied_;
  std::vector<char> has_tau_;
  std::function<void(const SimulatedArm&)> observer_;
  int fault_joint_ = -1;
  long fault_from_ = 0;
  long fault_count_ = 0;
  std::vector<double> cycle_times_;
  std::atomic<bool> ended_{false};
};

/// A system's drives by name, and the servers that carry a simulated arm's state to joints in
/// other processes: one per system (in its SystemServices), so two systems of one process may
/// each have a drive 'arm'. Registration happens before a network runs or at INIT (set-up, not
/// the control cycle); lookups at INIT.
class DriveRegistry {
 public:
  void add(const std::string& name, std::shared_ptr<JointDrive> drive);
  std::shared_ptr<JointDrive> find(const std::string& name) const;
  /// The drive of that name if it is a simulated arm (SIM_CONTROL's).
  std::shared_ptr<SimulatedArm> find_arm(const std::string& name) const;
  void remove(const std::string& name);
  std::vector<std::string> names() const;  ///< the drives registered, in the order they came
  void add_server(const std::string& name, DriveServer* server);
  DriveServer* server(const std::string& name) const;
  void remove_server(const std::string& name);

 private:
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, std::shared_ptr<JointDrive>>> drives_;
  std::vector<std::pair<std::string, DriveServer*>> servers_;
};

/// The drives of the system whose services these are (register one before the system loads).
DriveRegistry& drive_registry(rt::SystemServices& services);
/// The drives of the system `block` runs in (at INIT and later: it is on a resource).
DriveRegistry& drive_registry(const rt::Block& block);

}  // namespace jb::blocks
