// GET_ANGLE and SET_TORQUE: a joint's drive interface (service interface blocks), bound at INIT
// to a drive of their system's DriveRegistry by DRIVE (the arm's name) and JOINT (1-based axis
// number). They are the last line of defence between the controller and the machine:
//   GET_ANGLE  a reading that is not finite is replaced by the last good position at rest, and
//              FAULT is set for that cycle (counted in the drive's events);
//   SET_TORQUE a torque beyond TAU_MAX is clamped (SATURATED); one that is not finite is replaced
//              by the last torque applied (FAULT). No NaN ever reaches the drive.
#include <algorithm>
#include <cmath>

#include "joint_block_registry.hpp"
#include "jointblocks/blocks/drive.hpp"

namespace jb::blocks {
namespace {

/// The binding both blocks share: finds the drive and checks the joint number.
struct DriveBinding {
  std::shared_ptr<JointDrive> arm;
  int joint = -1;
  /// At INIT: a new binding (or none, with the reason); a failed INIT leaves no binding behind.
  std::string init(const rt::Block& owner, bool qi, const std::string& drive,
                   unsigned joint_number) {
    arm.reset();
    return qi ? bind(owner, drive, joint_number) : "QI is FALSE";
  }
  std::string bind(const rt::Block& owner, const std::string& drive, unsigned joint_number) {
    arm = drive_registry(owner).find(drive);
    if (!arm) return "no drive named '" + drive + "' (is SIM_CONTROL initialised first?)";
    if (joint_number < 1 || static_cast<int>(joint_number) > arm->dof()) {
      const std::string n = std::to_string(arm->dof());
      arm.reset();
      return "JOINT " + std::to_string(joint_number) + " is not an axis of '" + drive + "' (1.." +
             n + ")";
    }
    joint = static_cast<int>(joint_number) - 1;
    return {};
  }
};

/// The cycle a drive block reads or writes for: its resource's, or kUnnumberedCycle where the
/// messages that drive the resource carry no cycle numbers (FORTE's IP layer).
std::uint64_t drive_cycle(const rt::Block& b) {
  const std::uint64_t k = b.resource()->cycle();
  return k != 0 ? k : kUnnumberedCycle;
}

class GetAngle final : public rt::Basic<GetAngle> {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<std::string> DRIVE{*this, "DRIVE", "'arm'"};
  rt::In<std::uint16_t> JOINT{*this, "JOINT", "1"};
  rt::EventIn INIT{*this, "INIT", {&QI, &DRIVE, &JOINT}};
  rt::EventIn REQ{*this, "REQ"};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::Out<double> Q{*this, "Q"};
  rt::Out<double> QD{*this, "QD"};
  rt::Out<bool> FAULT{*this, "FAULT"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  rt::EventOut CNF{*this, "CNF", {&Q, &QD, &FAULT}};

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      const std::string err = drive_.init(*this, *QI, *DRIVE, *JOINT);
      report_init(*this, QO, STATUS, err);
      if (drive_.arm) {
        double q = 0.0, qd = 0.0;
        drive_.arm->read(drive_.joint, resource()->cycle(), q, qd);
        last_q_ = std::isfinite(q) ? q : 0.0;
      }
      INITO();
      return;
    }
    if (!drive_.arm) {  // not initialised: report, do not invent a reading
      FAULT = true;
      Q = last_q_;
      QD = 0.0;
      CNF();
      return;
    }
    double q = 0.0, qd = 0.0;
    drive_.arm->read(drive_.joint, drive_cycle(*this), q, qd);
    if (std::isfinite(q) && std::isfinite(qd)) {
      Q = q;
      QD = qd;
      last_q_ = q;
      FAULT = false;
    } else {
      Q = last_q_;
      QD = 0.0;
      FAULT = true;
      ++drive_.arm->events().nonfinite_readings[static_cast<std::size_t>(drive_.joint)];
      ++held_;
    }
    CNF();
  }

  /// What the cycle counted, reported once it is over (the cycle itself never logs).
  void on_stop() override {
    if (held_ > 0)
      log::warn(name() + ": " + std::to_string(held_) +
                " readings that were not numbers were held at the last good position");
    held_ = 0;
  }

 private:
  DriveBinding drive_;
  double last_q_ = 0.0;
  long held_ = 0;
};

class SetTorque final : public rt::Basic<SetTorque> {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<std::string> DRIVE{*this, "DRIVE", "'arm'"};
  rt::In<std::uint16_t> JOINT{*this, "JOINT", "1"};
  rt::In<double> TAU_MAX{*this, "TAU_MAX", "1.0E300"};
  rt::EventIn INIT{*this, "INIT", {&QI, &DRIVE, &JOINT, &TAU_MAX}};
  rt::In<double> TAU{*this, "TAU"};
  rt::EventIn REQ{*this, "REQ", {&TAU}};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::Out<double> TAU_APPLIED{*this, "TAU_APPLIED"};
  rt::Out<bool> SATURATED{*this, "SATURATED"};
  rt::Out<bool> FAULT{*this, "FAULT"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  rt::EventOut CNF{*this, "CNF", {&TAU_APPLIED, &SATURATED, &FAULT}};

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      std::string err = drive_.init(*this, *QI, *DRIVE, *JOINT);
      if (err.empty() && !(*TAU_MAX > 0.0)) {
        err = "TAU_MAX must be positive";
        drive_.arm.reset();
      }
      report_init(*this, QO, STATUS, err);
      last_ = 0.0;
      INITO();
      return;
    }
    double tau = *TAU;
    bool fault = false;
    bool saturated = false;
    if (!std::isfinite(tau)) {
      tau = last_;
      fault = true;
    } else if (std::abs(tau) > *TAU_MAX) {
      tau = std::clamp(tau, -*TAU_MAX, *TAU_MAX);
      saturated = true;
    }
    if (drive_.arm) {
      const auto j = static_cast<std::size_t>(drive_.joint);
      if (fault) ++drive_.arm->events().nonfinite_torques[j];
      if (saturated) ++drive_.arm->events().torque_saturations[j];
      drive_.arm->write(drive_.joint, drive_cycle(*this), tau);
    } else {
      fault = true;
    }
    faults_ += fault;
    saturations_ += saturated;
    last_ = tau;
    TAU_APPLIED = tau;
    SATURATED = saturated;
    FAULT = fault;
    CNF();
  }

  /// What the cycle counted, reported once it is over (the cycle itself never logs).
  void on_stop() override {
    if (faults_ > 0)
      log::warn(name() + ": " + std::to_string(faults_) +
                " torques that were not numbers (or had no drive) were held at the last good one");
    if (saturations_ > 0)
      log::warn(name() + ": " + std::to_string(saturations_) +
                " torques were clamped to the effort limit");
    faults_ = saturations_ = 0;
  }

 private:
  DriveBinding drive_;
  double last_ = 0.0;
  long faults_ = 0, saturations_ = 0;
};

}  // namespace

void register_drive_blocks(rt::TypeRegistry& r) {
  r.add<GetAngle>("GET_ANGLE", "reads a joint's position and rate from its drive (guarded)");
  r.add<SetTorque>("SET_TORQUE", "writes a joint's torque to its drive (clamped, never NaN)");
}

}  // namespace jb::blocks
