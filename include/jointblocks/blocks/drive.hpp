// The drives the joint modules' service blocks talk to (GET_ANGLE reads one, SET_TORQUE writes
// one), and where they are found: by name in their system's registry, as a fieldbus node is by
// address (a block's DRIVE parameter names the arm, its JOINT parameter the axis, 1-based). The
// interface only: no simulator here (simulated_arm.hpp is the one this project provides).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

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

/// A cycle number for a resource whose messages carry none (they came over FORTE's IP layer, not
/// this runtime's links): a drive in another process then gives a joint the first state after
/// the one it last sent a torque for, and takes its torque as of the state it last read. The
/// lockstep (one torque per joint per cycle, the next state only once all are in) makes that
/// the same cycle a numbered message would have named.
inline constexpr std::uint64_t kUnnumberedCycle = ~std::uint64_t{0};

/// One robot's joint drives, for the control cycle `cycle` (the cycle number of the resource
/// that reads or writes, kUnnumberedCycle where it has none; 0 outside cycles: whatever state
/// there is). A drive in this process (the simulated arm) has one state; a drive reached across
/// processes (RemoteDrive) waits for the state of that cycle.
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
class SimulatedArm;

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
