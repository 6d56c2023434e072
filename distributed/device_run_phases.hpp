// The phases of the device run (jointblocks/distributed/device_run.hpp) as one class:
// device_run.cpp opens, waits for the peers and arms the watchdog; device_watch.cpp watches the run
// to its end; device_report.cpp reports it. Only those three files include this.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/common/log.hpp"
#include "jointblocks/common/realtime.hpp"
#include "jointblocks/dds/dds_comm_bus.hpp"
#include "jointblocks/dds/dds_transport.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/distributed/device_run.hpp"
#include "jointblocks/distributed/device_status.hpp"
#include "jointblocks/distributed/fault_hold.hpp"
#include "jointblocks/distributed/joint_state_feed.hpp"
#include "jointblocks/distributed/peer_watch.hpp"
#include "jointblocks/distributed/start_barrier.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"

namespace jb::distributed {

/// Prints every dispatched event: the user asked for it (--trace), so it is on the hot path.
class TracePrinter : public rt::DispatchObserver {
 public:
  void dispatched(const rt::Resource& r, const rt::EventTarget& t) override {
    const auto& iface = t.block->interface();
    const char* ev = t.event < iface.event_inputs.size() ? iface.event_inputs[t.event].name.c_str()
                                                         : "(internal)";
    std::printf("[%s] %s.%s\n", r.name().c_str(), t.block->name().c_str(), ev);
  }
};

/// The DDS participant and transport of a process that runs one device of a system.
struct Distribution {
  std::unique_ptr<jb::dds::Participant> participant;
  std::unique_ptr<jb::dds::DdsTransport> transport;
  std::unique_ptr<jb::dds::DdsCommBus> bus;  ///< PUBLISH/SUBSCRIBE, CLIENT/SERVER across processes
  std::unique_ptr<jb::dds::Presence> presence;   ///< the start barrier and the heartbeat
  std::unique_ptr<JointStateFeed> joint_states;  ///< ROS 2's /joint_states
  std::unique_ptr<StatusBeacon> status;          ///< the device's state and cycle times
  /// The system's services, which use `bus` (the system is loaded with them).
  std::shared_ptr<jb::rt::SystemServices> services = std::make_shared<jb::rt::SystemServices>();
  /// In this order: no more messages in (the participant's threads stop), then the bus goes.
  void close() {
    if (bus) services->use_comm_bus(nullptr);
    status.reset();
    joint_states.reset();
    presence.reset();
    transport.reset();
    participant.reset();
    bus.reset();
  }
  Distribution() = default;
  Distribution(Distribution&&) = default;
  Distribution& operator=(Distribution&&) = default;
  ~Distribution() { close(); }
};

/// The run's phases, in order: open (DDS, the system, its drive links and joint-state feed),
/// the start barrier, the watchdog, the watch until the run ends, the report. However it ends,
/// the resources stop first, then DDS goes (its threads call into the links, the drives and the
/// presence), and only then what those callbacks use (members are destroyed in reverse order).
class DeviceRun {
 public:
  DeviceRun(const DeviceRunOptions& args, DeviceOutcome& outcome) : a(args), out(outcome) {}
  ~DeviceRun() {
    if (sys) sys->stop();
    if (dds) dds->close();
  }
  DeviceRun(const DeviceRun&) = delete;
  DeviceRun& operator=(const DeviceRun&) = delete;

  int run() {
    const int code = run_phases();
    // The status's last word, which the beacon publishes as it goes (with dds, in ~DeviceRun).
    phase.store(code == kExitStartFailed || code == kExitBadInput ? DeviceState::Failed
                                                                  : DeviceState::Stopped);
    return code;
  }

 private:
  enum class Verdict { Go, End };
  int run_phases() {
    if (const int c = open(); c != kExitOk) return c;
    if (a.control) a.control->loaded.store(true);
    if (const int c = await_peers(); c != kExitOk) return c;
    if (const int c = arm_watchdog(); c != kExitOk) return c;
    return report_end(watch_until_end());
  }
  int open();
  /// The device's status now, for its beacon (on the beacon's thread).
  DeviceStatus status_now();
  /// This device stops because `failed` did: the presence and the status say so.
  void stop_for(const std::string& failed);
  int await_peers();
  int arm_watchdog();
  int watch_until_end();
  /// A distributed device's view of the run now: a fault, a failed or departed peer, the end.
  Verdict verdict(std::chrono::steady_clock::time_point now);
  int report_end(int exit_code);
  void report_drives();
  void report_links();

  const DeviceRunOptions& a;
  DeviceOutcome& out;
  std::optional<std::chrono::nanoseconds> limit;  ///< --for
  std::optional<Distribution> dds;
  std::unique_ptr<jb::blocks::DriveLinks> drives;  ///< outlives the blocks bound to its drives
  std::unique_ptr<rt::System> sys;
  std::optional<FaultHold> fault_hold;  ///< the simulator's fault to its hold's end
  WatchLimits watch;
  jb::dds::Presence* presence = nullptr;
  bool hold_asked = false;  ///< RunControl::hold passed on to the drive servers
  TracePrinter trace;
  std::atomic<DeviceState> phase{DeviceState::Starting};
  std::mutex blamed_mutex;
  std::string blamed;  ///< under blamed_mutex: the device this one stopped for
  std::chrono::steady_clock::time_point start;
  int exit_code = kExitOk;
};

}  // namespace jb::distributed
