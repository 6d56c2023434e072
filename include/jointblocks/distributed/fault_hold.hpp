// The simulator's side of a lockstep fault, from the watchdog's report to the end of the hold:
// one policy for the simulator of `jb run --device` (and so `jb deploy`) and for `jb demo
// --distributed`. The watchdog (DriveServer::watch) has begun the hold already; this decides
// when the fault is reported (once the heartbeat has named the device, or after kNameWithin
// without: a stuck one) and when the run ends (the hold's duration after the report).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/blocks/remote_drive.hpp"

namespace jb::distributed {

class FaultHold {
 public:
  /// How long a fault waits for the heartbeat to name a device before it is reported unnamed.
  static constexpr std::chrono::milliseconds kNameWithin{100};
  using Clock = std::chrono::steady_clock;

  /// `watchdog`: the cycle limit (for the report's words); `hold`: how long the arm is held
  /// after the report before the run ends.
  FaultHold(std::chrono::milliseconds watchdog, std::chrono::nanoseconds hold)
      : watchdog_(watchdog), hold_(hold) {}

  enum class Step {
    None,      ///< no fault: the run goes on as it would
    Naming,    ///< a fault, not reported yet (the heartbeat may still name the device)
    Reported,  ///< reported now, once: failure() and fault() say what; the hold goes on
    Holding,   ///< reported earlier; the hold goes on
    Over,      ///< the hold has lasted its time: the run ends
  };
  /// Looks at the servers' faults at `now` (called from the run's watch loop).
  Step look(const std::vector<const blocks::DriveServer*>& servers, Clock::time_point now);

  bool reported() const { return hold_until_.has_value(); }
  /// The report's line ("cycle 812 stalled (no torque of joint 3) and device Joint3 stopped
  /// beating; detected 5.2 ms after the cycle began"), once reported.
  const std::string& failure() const { return failure_; }
  /// The fault reported, once reported.
  const std::optional<blocks::DriveFault>& fault() const { return fault_; }

 private:
  std::chrono::milliseconds watchdog_;
  std::chrono::nanoseconds hold_;
  std::optional<Clock::time_point> seen_, hold_until_;
  std::string failure_;
  std::optional<blocks::DriveFault> fault_;
};

}  // namespace jb::distributed
