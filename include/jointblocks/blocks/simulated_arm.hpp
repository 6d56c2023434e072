// The simulated arm that provides the drives here: a BulletArm in torque mode that SIM_CONTROL
// steps once every joint's torque of a cycle has arrived (lockstep). A host program (`jb demo`)
// may register one before the network starts; otherwise SIM_CONTROL creates it from its MODEL.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/blocks/drive.hpp"
#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"
#include "jointblocks/sim/bullet_arm.hpp"

namespace jb::blocks {

class SimulatedArm final : public JointDrive {
 public:
  /// An arm at q0 with rates qd0 (either empty: all zero; at rest unless qd0 says otherwise).
  static Result<std::shared_ptr<SimulatedArm>> create(const Chain& chain,
                                                      std::span<const double> q0,
                                                      const BulletArmOptions& options = {},
                                                      std::span<const double> qd0 = {});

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
  /// Joints on other resources of the process (one device per joint module, run in one
  /// process) write from their own threads: each its own torque, then this count (release);
  /// SIM_CONTROL's thread reads it (acquire) before it steps.
  bool all_torques_written() const { return written_.load(std::memory_order_acquire) == n_; }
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
  /// PACED: how late each cycle began after its time on the wall clock (seconds; empty when
  /// not paced), as SimControl measured it.
  std::vector<double>& start_lateness() { return start_lateness_; }
  const std::vector<double>& start_lateness() const { return start_lateness_; }

 private:
  SimulatedArm() = default;
  Chain chain_;
  std::unique_ptr<BulletArm> arm_;
  int n_ = 0;
  long steps_ = 0;
  std::atomic<int> written_{0};
  std::vector<double> q_, qd_, tau_, applied_;
  std::vector<char> has_tau_;
  std::function<void(const SimulatedArm&)> observer_;
  int fault_joint_ = -1;
  long fault_from_ = 0;
  long fault_count_ = 0;
  std::vector<double> cycle_times_;
  std::vector<double> start_lateness_;
  std::atomic<bool> ended_{false};
};

}  // namespace jb::blocks
