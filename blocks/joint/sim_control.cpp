// SIM_CONTROL: the simulator's control block (Section V.A of the paper). INIT makes the simulated
// arm DRIVE available to the GetAngle/SetTorque blocks: the one a host program registered under
// that name, or a new one from MODEL (a URDF or DH table; a relative path is relative to the
// system file's folder) at Q0 ("q1 q2 ..."; empty: zeros) with rates QD0 (empty: at rest; an arm
// re-formed while it moved starts where the old one was held, docs/modules.md). START (GO = TRUE)
// begins the first cycle; TORQUE, fanned in from every joint's SetTorque, steps the simulation once
// every joint of the arm has written its torque for the cycle (lockstep), then CYCLE starts the
// next one, or DONE after CYCLES cycles (0: no end). The controller's compute time of each cycle
// (CYCLE to the last torque) is recorded in the arm. PACED = TRUE runs the arm in real time, as a
// real arm's drives are paced: cycle k begins k DT after the first on the wall clock (a cycle whose
// torques come later than that begins the next at once: an overrun, seen in the recorded times as a
// cycle longer than DT); FALSE runs it as fast as the controller goes (free-running lockstep).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "joint_block_registry.hpp"
#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "number_list.hpp"

namespace jb::blocks {
namespace {

class SimControl final : public rt::Basic<SimControl> {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<std::string> DRIVE{*this, "DRIVE", "'arm'"};
  rt::In<std::string> MODEL{*this, "MODEL"};
  rt::In<std::string> BASE{*this, "BASE"};  ///< a URDF's base link (empty: its root)
  rt::In<std::string> TIP{*this, "TIP"};    ///< a URDF tree's tip link (empty: its only leaf)
  rt::In<std::string> Q0{*this, "Q0"};
  rt::In<std::string> QD0{*this, "QD0"};
  rt::In<rt::Time> DT{*this, "DT", "T#1ms"};
  rt::In<std::uint32_t> CYCLES{*this, "CYCLES", "0"};
  rt::In<Vec3> GRAVITY{*this, "GRAVITY", "[0.0, 0.0, -9.81]"};
  rt::In<bool> PACED{*this, "PACED", "FALSE"};
  rt::EventIn INIT{
      *this, "INIT", {&QI, &DRIVE, &MODEL, &BASE, &TIP, &Q0, &QD0, &DT, &CYCLES, &GRAVITY, &PACED}};
  rt::In<bool> GO{*this, "GO", "TRUE"};
  rt::EventIn START{*this, "START", {&GO}};
  rt::EventIn TORQUE{*this, "TORQUE"};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::Out<double> T{*this, "T"};
  rt::Out<std::uint32_t> K{*this, "K"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  rt::EventOut CYCLE{*this, "CYCLE", {&T, &K}};
  rt::EventOut DONE{*this, "DONE", {&T, &K, &STATUS}};

  /// A joint in another process writes its torque through the drive, whose server calls
  /// torque_written(): its TORQUE_SET event would only arrive after the step, for nothing.
  bool event_carried_elsewhere(int event) const override { return event == TORQUE.index(); }

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      const std::string err = *QI ? bind() : "QI is FALSE";
      report_init(*this, QO, STATUS, err);
      INITO();
      return;
    }
    if (&e == &START) {
      if (!arm_ || !*GO) {
        STATUS = name() + ": not started: " +
                 (arm_ ? std::string("GO is FALSE (a block failed to initialise)")
                       : std::string("no simulated arm"));
        DONE();
        if (arm_) arm_->set_ended(true);  // nothing will run: a host need not wait for it
        return;
      }
      running_ = true;
      if (*PACED) {
        if (!timers()) {
          STATUS = name() + ": PACED needs the device's clock";
          running_ = false;
          DONE();
          arm_->set_ended(true);
          return;
        }
        paced_from_ = timers()->now().ns;
      }
      next_cycle();
      return;
    }
    // TORQUE: one joint's torque is written.
    torque_written();
  }

  /// A torque was written (a TORQUE event, or a DriveServer taking one from another process):
  /// the step, once every joint's is in.
  void torque_written() {
    if (!running_ || holding_ || !arm_->all_torques_written()) return;
    const auto t1 = std::chrono::steady_clock::now();
    auto& times = arm_->cycle_times();
    if (times.size() < times.capacity())
      times.push_back(std::chrono::duration<double>(t1 - t0_).count());
    arm_->step();
    ++k_;
    if (*CYCLES != 0 && k_ >= *CYCLES) {
      running_ = false;
      if (server_) server_->end_cycles(/*all_run=*/true);
      T = arm_->time();
      K = k_;
      STATUS = "OK";
      DONE();
      arm_->set_ended(true);  // after DONE is queued: what it starts runs before a host stops
      return;
    }
    if (*PACED) {
      const std::int64_t due = paced_from_ + static_cast<std::int64_t>(k_) * DT->ns;
      if (timers()->now().ns < due) {
        // On time: the next cycle at its time (the device's timer posts it back here).
        timers()->schedule_at(rt::Time{due}, resource(),
                              rt::EventTarget{this, internal_event_base()},
                              rt::TimerService::Delivery::RunIfIdle);
        return;
      }
    }
    next_cycle();
  }

  /// The paced next cycle is due.
  void on_internal(int) override {
    if (running_ && !holding_) next_cycle();
  }

 private:
  rt::TimerService* timers() const {
    return resource() && resource()->device() ? &resource()->device()->timers() : nullptr;
  }

  void next_cycle() {
    // Cycle numbers start at 1: every message of the cycle carries it, and a drive in another
    // process answers with that cycle's state, published here first.
    const std::uint64_t cycle = k_ + 1;
    if (*PACED) {  // how late it begins after its time (the timer's wake-up, this thread's turn)
      auto& late = arm_->start_lateness();
      const std::int64_t due = paced_from_ + static_cast<std::int64_t>(k_) * DT->ns;
      if (late.size() < late.capacity())
        late.push_back(static_cast<double>(timers()->now().ns - due) / 1e9);
    }
    resource()->set_cycle(cycle);
    if (server_) server_->begin_cycle(cycle);
    T = arm_->time();
    K = k_;
    t0_ = std::chrono::steady_clock::now();
    CYCLE();
  }

  std::string bind() {
    running_ = false;
    k_ = 0;
    release();  // an arm this block made at an earlier INIT is not reused
    arm_ = drive_registry(*this).find_arm(*DRIVE);
    if (!arm_) {
      if (MODEL->empty()) return "no arm named '" + *DRIVE + "' is registered and MODEL is empty";
      // Relative to the system file's folder (the file runs from any folder).
      const std::string model = resource()->services().resolve(*MODEL).string();
      auto chain = load_robot(model, *BASE, *TIP);
      if (!chain)
        return "MODEL: " + chain.error().message +
               (model == *MODEL ? "" : " ('" + *MODEL + "', relative to the system file's folder)");
      auto groups = parse_number_groups(*Q0, "Q0", 0);
      if (!groups) return groups.error().message;
      std::vector<double> q0;
      for (const auto& g : *groups) q0.insert(q0.end(), g.begin(), g.end());
      auto rate_groups = parse_number_groups(*QD0, "QD0", 0);
      if (!rate_groups) return rate_groups.error().message;
      std::vector<double> qd0;
      for (const auto& g : *rate_groups) qd0.insert(qd0.end(), g.begin(), g.end());
      if (DT->ns <= 0) return "DT must be positive";
      if (!GRAVITY->allFinite()) return "GRAVITY is not finite";
      BulletArmOptions options;
      options.time_step = static_cast<double>(DT->ns) / 1e9;
      options.gravity = *GRAVITY;
      auto arm = SimulatedArm::create(*chain, q0, options, qd0);
      if (!arm) return "Q0/QD0: " + arm.error().message;
      arm_ = *arm;
      drive_registry(*this).add(*DRIVE, arm_);
      created_ = *DRIVE;
    }
    arm_->cycle_times().clear();
    arm_->set_ended(false);
    arm_->cycle_times().reserve(*CYCLES != 0 ? *CYCLES : 1u << 20);
    arm_->start_lateness().clear();
    if (*PACED) arm_->start_lateness().reserve(*CYCLES != 0 ? *CYCLES : 1u << 20);
    // Joints in other processes reach this arm through its server (jb run --device made one).
    server_ = drive_registry(*this).server(*DRIVE);
    if (server_) {
      if (auto err = server_->attach(arm_, *resource(), [this] { torque_written(); }); !err.empty())
        return err;
      server_->on_hold([this] { hold_step(); });
    }
    const auto n = static_cast<std::size_t>(arm_->dof());
    for (auto* v : {&hold_q_, &hold_qd_, &hold_qdd_, &hold_tau_}) v->assign(n, 0.0);
    holding_ = false;
    return {};
  }

  /// The safe hold, once the server's watchdog has seen a joint device fail (run on this
  /// block's thread every period from then on, in place of the control cycle): every drive
  /// brakes towards zero speed with gravity compensated, qdd = -kBrake * qd, by the arm's own
  /// model (a drive's firmware does the same), the torque clamped to the effort limit. No
  /// allocation: the vectors were sized at INIT.
  void hold_step() {
    if (!arm_) return;
    if (!holding_) {
      holding_ = true;
      running_ = false;  // no controller's torque steps the arm any more
      if (server_) server_->end_cycles(/*all_run=*/false);
    }
    constexpr double kBrake = 20.0;  // 1/s: speed halves in about 35 ms
    const Chain& chain = arm_->chain();
    const int n = arm_->dof();
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      arm_->read(i, hold_q_[k], hold_qd_[k]);
      hold_qdd_[k] = -kBrake * hold_qd_[k];
    }
    inverse_dynamics(chain, hold_q_, hold_qd_, hold_qdd_, *GRAVITY, hold_tau_);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double limit = chain.joints[k].limits.effort;
      double tau = std::isfinite(hold_tau_[k]) ? hold_tau_[k] : 0.0;  // zero where it cannot
      tau = std::clamp(tau, -limit, limit);
      arm_->write(i, tau);
    }
    arm_->step();
  }

  /// Unregisters the arm this block made (the registry must not outlive the network with it).
  void release() {
    if (server_) server_->detach();
    server_ = nullptr;
    if (!created_.empty()) drive_registry(*this).remove(created_);
    created_.clear();
    arm_.reset();
  }

 public:
  ~SimControl() override { release(); }

 private:
  std::shared_ptr<SimulatedArm> arm_;
  DriveServer* server_ = nullptr;
  std::string created_;  ///< the name of the arm this block registered, if it made one
  bool running_ = false;
  bool holding_ = false;  ///< the safe hold is on (a joint device failed)
  std::vector<double> hold_q_, hold_qd_, hold_qdd_, hold_tau_;
  std::uint32_t k_ = 0;
  std::chrono::steady_clock::time_point t0_;
  std::int64_t paced_from_ = 0;  ///< PACED: when cycle 1 began, on the device's clock
};

}  // namespace

void register_sim_control(rt::TypeRegistry& r) {
  r.add<SimControl>("SIM_CONTROL",
                    "steps the simulated arm once all joints' torques of a cycle are written "
                    "(lockstep)");
}

}  // namespace jb::blocks
