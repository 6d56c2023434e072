// `jb run`: a system, or one device of a distributed system, from its start to its outcome.
#include "device_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "cli_support.hpp"
#include "exit_codes.hpp"
#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/log.hpp"
#include "jointblocks/common/realtime.hpp"
#include "jointblocks/dds/dds_comm_bus.hpp"
#include "jointblocks/dds/dds_transport.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/distributed/fault_hold.hpp"
#include "jointblocks/distributed/joint_state_feed.hpp"
#include "jointblocks/distributed/peer_watch.hpp"
#include "jointblocks/distributed/start_barrier.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace jb::rt;

std::atomic<bool> g_stop{false};

/// The arm's joint values, each to the last bit (" %.17g" each): runs compare them as text.
std::string exact_joint_values(const jb::blocks::SimulatedArm& arm) {
  std::string q;
  char buf[40];
  for (double v : arm.q()) {
    std::snprintf(buf, sizeof buf, " %.17g", v);
    q += buf;
  }
  return q;
}

/// SIM_CONTROL made or drove at least one arm of the system, and every one has run its CYCLES.
/// A generated controller's system ends there, as `jb demo`'s run does.
bool simulations_ended(const System& system) {
  const auto& registry = jb::blocks::drive_registry(system.services());
  int arms = 0;
  for (const std::string& name : registry.names()) {
    const auto arm = registry.find_arm(name);
    if (!arm) continue;
    if (!arm->ended()) return false;
    ++arms;
  }
  return arms > 0;
}
void on_signal(int) {
  g_stop.store(true);
}

/// Prints every dispatched event: the user asked for it (--trace), so it is on the hot path.
class TracePrinter : public DispatchObserver {
 public:
  void dispatched(const Resource& r, const EventTarget& t) override {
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
  std::unique_ptr<jb::dds::Presence> presence;  ///< the start barrier and the heartbeat
  std::unique_ptr<jb::distributed::JointStateFeed> joint_states;  ///< ROS 2's /joint_states
  /// The system's services, which use `bus` (the system is loaded with them).
  std::shared_ptr<jb::rt::SystemServices> services = std::make_shared<jb::rt::SystemServices>();
  /// In this order: no more messages in (the participant's threads stop), then the bus goes.
  void close() {
    if (bus) services->use_comm_bus(nullptr);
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

Result<Distribution> open_distribution(const RunArgs& a) {
  jb::dds::DdsOptions o;
  o.domain = a.domain;
  if (o.domain < 0) {
    const char* env = std::getenv("JB_DDS_DOMAIN");
    o.domain = env ? std::atoi(env) : 0;
  }
  o.partition = a.partition;
  if (o.partition.empty()) {
    const char* env = std::getenv("JB_DDS_PARTITION");
    o.partition = env ? env : "jb-" + fs::path(a.file).stem().string();
  }
  o.interfaces = a.interfaces;
  o.peers = a.peers;
  if (!o.peers.empty() && o.interfaces.empty())
    return Error{"--peer needs --interface (on loopback every process of this host is found)"};
  if (auto topic = jb::dds::joint_state_topic(a.ros_namespace); !topic)
    return Error{"--ros-namespace: " + topic.error().message};
  auto p = jb::dds::Participant::create(o);
  if (!p) return p.error();
  Distribution d;
  d.participant = std::move(*p);
  const std::string system = fs::path(a.file).stem().string();
  d.transport = std::make_unique<jb::dds::DdsTransport>(*d.participant, system);
  d.bus = std::make_unique<jb::dds::DdsCommBus>(*d.participant, system);
  d.services->use_comm_bus(d.bus.get());
  return d;
}

/// The run's phases, in order: open (DDS, the system, its drive links and joint-state feed),
/// the start barrier, the watchdog, the watch until the run ends, the report. However it ends,
/// the resources stop first, then DDS goes (its threads call into the links, the drives and the
/// presence), and only then what those callbacks use (members are destroyed in reverse order).
class DeviceRun {
 public:
  DeviceRun(const RunArgs& args, jb::distributed::DeviceOutcome& outcome) : a(args), out(outcome) {}
  ~DeviceRun() {
    if (sys) sys->stop();
    if (dds) dds->close();
  }
  DeviceRun(const DeviceRun&) = delete;
  DeviceRun& operator=(const DeviceRun&) = delete;

  int run() {
    if (const int c = open(); c != kExitOk) return c;
    if (const int c = await_peers(); c != kExitOk) return c;
    if (const int c = arm_watchdog(); c != kExitOk) return c;
    return report_end(watch_until_end());
  }

 private:
  enum class Verdict { Go, End };
  int open();
  int await_peers();
  int arm_watchdog();
  int watch_until_end();
  /// A distributed device's view of the run now: a fault, a failed or departed peer, the end.
  Verdict verdict(std::chrono::steady_clock::time_point now);
  int report_end(int exit_code);
  void report_drives();
  void report_links();

  const RunArgs& a;
  jb::distributed::DeviceOutcome& out;
  std::optional<std::chrono::nanoseconds> limit;  ///< --for
  std::optional<Distribution> dds;
  std::unique_ptr<jb::blocks::DriveLinks> drives;  ///< outlives the blocks bound to its drives
  std::unique_ptr<System> sys;
  std::optional<jb::distributed::FaultHold>
      fault_hold;  ///< the simulator's fault to its hold's end
  jb::distributed::WatchLimits watch;
  jb::dds::Presence* presence = nullptr;
  TracePrinter trace;
  std::chrono::steady_clock::time_point start;
  int exit_code = kExitOk;
};

int DeviceRun::open() {
  if (!a.duration.empty()) {
    limit = parse_duration(a.duration);
    if (!limit) {
      std::cerr << "jb run: --for '" << a.duration
                << "' is not a duration (e.g. 2s, 500ms, T#1m)\n";
      return kExitBadInput;
    }
  }
  if (a.rt) {
    // Before any thread exists: the DDS threads and the resources inherit it.
    if (const std::string missing = make_realtime(50, a.cpu); !missing.empty())
      log::warn("--rt: " + missing + "; running without");
  }
  // One device of a system whose other devices run in other processes: linked through DDS.
  if (!a.device.empty()) {
    auto d = open_distribution(a);
    if (!d) {
      std::cerr << "jb run: " << d.error().message << '\n';
      return kExitBadInput;
    }
    dds = std::move(*d);
  }
  auto loaded = load(a, false, dds ? dds->transport.get() : nullptr, dds ? dds->services : nullptr);
  if (!loaded) {
    std::cerr << "jb run: " << loaded.error().message << '\n';
    return kExitBadInput;
  }
  sys = std::move(*loaded);
  if (dds) {
    // Joint blocks here whose simulator is elsewhere, or the other way round.
    auto d = jb::blocks::DriveLinks::open(*sys, *dds->transport, std::chrono::milliseconds(200));
    if (!d) {
      std::cerr << "jb run: " << d.error().message << '\n';
      return kExitBadInput;
    }
    drives = std::move(*d);
    for (const auto& line : drives->describe()) log::info("device " + a.device + ": " + line);
    if (!drives->servers().empty() && a.joint_states_every > 0)
      dds->joint_states = std::make_unique<jb::distributed::JointStateFeed>(
          *dds->participant, *drives, a.joint_states_every, a.ros_namespace);
  }
  return kExitOk;
}

int DeviceRun::await_peers() {
  if (const RemoteLinks* links = sys->links(); links && !links->peers().empty()) {
    // Wait for every device this one talks to before the first event (distributed/start_barrier).
    const auto wait = parse_duration(a.wait);
    if (!wait) {
      std::cerr << "jb run: --wait '" << a.wait << "' is not a duration\n";
      return kExitBadInput;
    }
    auto made =
        jb::dds::Presence::create(*dds->participant, fs::path(a.file).stem().string(), a.device);
    if (!made) {
      std::cerr << "jb run: " << made.error().message << '\n';
      return kExitBadInput;
    }
    dds->presence = std::move(*made);
    auto ready = jb::distributed::start_barrier(
        *links, drives.get(), *dds->presence,
        std::chrono::duration_cast<std::chrono::milliseconds>(*wait), &g_stop);
    if (!ready) {
      std::cerr << "jb run: device " << a.device << ": " << ready.error().message << " after "
                << a.wait << " (are they running, on the same --domain and --partition?)\n";
      return kExitPeersMissing;
    }
    log::info("device " + a.device + ": every peer is there");
  }
  return kExitOk;
}

int DeviceRun::arm_watchdog() {
  const auto limit_of_cycle = parse_duration(a.watchdog);
  const auto hold = parse_duration(a.hold);
  if (!limit_of_cycle || *limit_of_cycle <= std::chrono::nanoseconds(0) || !hold) {
    std::cerr << "jb run: --watchdog '" << a.watchdog << "' or --hold '" << a.hold
              << "' is not a duration\n";
    return kExitBadInput;
  }
  watch.cycle = std::chrono::duration_cast<std::chrono::milliseconds>(*limit_of_cycle);
  fault_hold.emplace(watch.cycle, *hold);
  presence = dds ? dds->presence.get() : nullptr;
  if (presence && drives) {
    // The simulator's watchdog on the cycle numbers, the heartbeat naming whom to blame.
    for (const auto& server : drives->servers())
      server->watch(std::chrono::duration_cast<std::chrono::microseconds>(*limit_of_cycle),
                    std::chrono::milliseconds(1),
                    [p = presence] { return jb::distributed::silent_peer(*p, 3, true); });
  }
  return kExitOk;
}

int DeviceRun::watch_until_end() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  for (Resource* r : sys->resources()) {
    if (a.trace) r->set_observer(&trace);
  }
  for (Resource* r : sys->resources()) r->start();
  start = std::chrono::steady_clock::now();
  while (!g_stop.load() && !sys->test_report().end_requested.load() &&
         (!limit || std::chrono::steady_clock::now() - start < *limit)) {
    // What needs acting on at once does not wait for this loop: the simulator's watchdog holds
    // the arm on its own thread. This loop reports and ends the run: every 10 ms is soon enough
    // (it was 1 ms: a thousand wake-ups a second in each of six processes on two cores).
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (sys->services().start_failed()) {
      // A block's INIT failed (its own reason): the system has not started; nothing runs on.
      for (const auto& f : sys->services().start_failures()) {
        std::fprintf(stderr, "jb run: %sINIT failed: %s: %s; the system did not start\n",
                     a.device.empty() ? "" : ("device " + a.device + ": ").c_str(), f.block.c_str(),
                     f.reason.c_str());
        out.start_failures.push_back({f.block, f.reason});
      }
      exit_code = kExitStartFailed;
      if (presence) presence->stop_for_failure(a.device);
      break;
    }
    if (!presence) {
      if (simulations_ended(*sys)) {
        log::info("every simulated arm has run its CYCLES (SIM_CONTROL DONE): the run ends");
        break;
      }
      continue;
    }
    if (verdict(std::chrono::steady_clock::now()) == Verdict::End) break;
  }
  return exit_code;
}

DeviceRun::Verdict DeviceRun::verdict(std::chrono::steady_clock::time_point now) {
  // The simulator: a cycle that did not complete (distributed/fault_hold.hpp: when it is reported,
  // when the hold ends); the hold has begun already.
  std::vector<const jb::blocks::DriveServer*> servers;
  if (drives)
    for (const auto& server : drives->servers()) servers.push_back(server.get());
  switch (fault_hold->look(servers, now)) {
    case jb::distributed::FaultHold::Step::None:
      break;
    case jb::distributed::FaultHold::Step::Naming:
    case jb::distributed::FaultHold::Step::Holding:
      return Verdict::Go;
    case jb::distributed::FaultHold::Step::Over:
      return Verdict::End;
    case jb::distributed::FaultHold::Step::Reported: {
      const auto& f = fault_hold->fault();
      out.failure = fault_hold->failure();
      log::error("device " + a.device + ": " + out.failure +
                 "; holding the arm (gravity compensated, braking) for " + a.hold);
      std::fprintf(stderr,
                   "jb run: device %s: fault at monotonic %lld ns (cycle began %lld ns; the "
                   "watchdog woke %lld ns late)\n",
                   a.device.c_str(), static_cast<long long>(f->detected_ns),
                   static_cast<long long>(f->cycle_began_ns),
                   static_cast<long long>(f->watchdog_late_ns));
      exit_code = kExitPeerFailed;
      presence->stop_for_failure(f->who.empty() ? a.device : f->who);
      return Verdict::Go;
    }
  }
  // Any device: a peer that stopped beating, or whose liveliness lapsed (before the ends on
  // purpose below: a simulator that held after a fault and left must not end this one's run
  // as if it were done).
  if (sys->links() && now - start > watch.silence) {
    if (auto p = jb::distributed::failed_peer(*presence, watch.silence)) {
      log::error("device " + a.device + ": device " + p->device + " failed (" + p->why +
                 "); this device sends nothing more and stops");
      exit_code = kExitPeerFailed;
      presence->stop_for_failure(p->device);
      return Verdict::End;
    }
  }
  // Any device: one that stopped because of a failure says so (a device this one never heard
  // of may have failed: killed before discovery reached here, or no peer of this one).
  {
    std::string failed, by;
    for (const std::string& d : presence->known())
      if (presence->left(d))
        if (std::string f = presence->stopped_for(d); !f.empty()) {
          failed = std::move(f);
          by = d;
          break;
        }
    if (!failed.empty()) {
      // Named itself: a fault with no device to blame (a stuck cycle). Named this one: it
      // was taken for failed (held too long); the run failed all the same.
      const std::string what =
          failed == by ? "device " + by + " stopped on a fault (a device is stuck)"
          : failed == a.device
              ? "device " + by + " took this device for failed (it was held or stuck)"
              : "device " + failed + " failed (reported by " + by + ")";
      log::error("device " + a.device + ": " + what + "; this device sends nothing more and stops");
      exit_code = kExitPeerFailed;
      presence->stop_for_failure(failed);
      return Verdict::End;
    }
  }
  // A device that is silent or gone (not yet failed by the 100 ms above) keeps this one from
  // ending on purpose: a peer that stops because of it says STOPPING too.
  if (!jb::distributed::silent_peer(*presence, 3).empty()) return Verdict::Go;
  // The simulator's device: every arm it serves has run its CYCLES (as in one process).
  if (drives && !drives->servers().empty() &&
      std::all_of(drives->servers().begin(), drives->servers().end(),
                  [](const auto& server) { return server->all_run(); })) {
    log::info("device " + a.device +
              ": every simulated arm has run its CYCLES (SIM_CONTROL DONE): the run ends");
    return Verdict::End;
  }
  // The joints of a remote drive: its simulator's device has ended on purpose (said
  // STOPPING): the lockstep's clock has stopped, the run is over here too.
  // (Left with no failure named: a STOPPING that names one may have arrived since the check
  // above; the next look reports it.)
  const auto ended_on_purpose = [&](const std::string& d) {
    return presence->left(d) && presence->stopped_for(d).empty();
  };
  if (drives)
    for (const std::string& sim : drives->server_devices())
      if (ended_on_purpose(sim)) {
        log::info("device " + a.device + ": device " + sim +
                  " (the simulator) has ended: the run ends");
        return Verdict::End;
      }
  // Any device: every device it talks to has ended on purpose: nothing more can come.
  if (const RemoteLinks* links = sys->links(); links && !links->peers().empty()) {
    const auto peers = links->peers();
    if (std::all_of(peers.begin(), peers.end(),
                    [&](const std::string& p) { return ended_on_purpose(p); })) {
      log::info("device " + a.device + ": every device it talks to has ended: the run ends");
      return Verdict::End;
    }
  }
  return Verdict::Go;
}

int DeviceRun::report_end(int code) {
  exit_code = code;
  std::uint64_t events = 0;
  std::size_t dropped = 0;
  for (Resource* r : sys->resources()) {
    r->stop();
    events += r->dispatched();
    dropped += r->dropped_at_stop();
  }
  // The watchdogs ask the presence, which goes with the transport below.
  if (drives)
    for (const auto& server : drives->servers()) server->stop_watch();
  report_drives();
  report_links();
  // The transport goes before the system: no message may arrive for blocks that are gone.
  if (dds) dds->close();
  std::fprintf(stderr,
               "jb run: stopped after %.3f s: %llu events in %zu resources, %zu queued events "
               "dropped at stop\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
               static_cast<unsigned long long>(events), sys->resources().size(), dropped);
  const TestReport& tests = sys->test_report();
  if (tests.ends_expected.load() > 0) {
    std::fprintf(stderr, "jb run: %d of %d STEST_END blocks fired\n", tests.ends_fired.load(),
                 tests.ends_expected.load());
  }
  if (tests.total() > 0) {
    std::printf("%d passed, %d failed\n", tests.passed.load(), tests.failed.load());
    if (tests.failed.load() > 0) return kExitTestsFailed;
  }
  return exit_code;
}

void DeviceRun::report_drives() {
  if (drives) {
    // The state the run left the arm in, to the last bit (runs on other hosts compare it).
    for (const auto& server : drives->servers()) {
      const jb::blocks::SimulatedArm* arm = server->arm();
      if (!arm) continue;
      std::fprintf(stderr, "jb run: device %s: drive '%s' made %ld steps; q =%s\n",
                   a.device.c_str(), server->name().c_str(), arm->steps(),
                   exact_joint_values(*arm).c_str());
      out.drives.push_back(
          {server->name(), arm->steps(), std::vector<double>(arm->q().begin(), arm->q().end())});
    }
  }
  if (!drives) {
    // In one process: the simulated arms SIM_CONTROL made, as the distributed devices report
    // theirs (a generated controller run here compares with `jb demo` to the last bit).
    const auto& registry = jb::blocks::drive_registry(sys->services());
    for (const std::string& name : registry.names()) {
      const auto arm = registry.find_arm(name);
      if (!arm) continue;
      std::fprintf(stderr, "jb run: drive '%s' made %ld steps; q =%s\n", name.c_str(), arm->steps(),
                   exact_joint_values(*arm).c_str());
      out.drives.push_back(
          {name, arm->steps(), std::vector<double>(arm->q().begin(), arm->q().end())});
    }
  }
  if (fault_hold && fault_hold->reported() && drives) {
    // What the hold left: the arm's speed and whether every torque it applied was finite.
    for (const auto& server : drives->servers()) {
      const jb::blocks::SimulatedArm* arm = server->arm();
      if (!arm) continue;
      double speed = 0.0;
      bool finite = true;
      // A torque that was not finite would have left the simulated state not finite.
      for (double v : arm->qd()) {
        speed = std::max(speed, std::abs(v));
        finite = finite && std::isfinite(v);
      }
      for (double v : arm->q()) finite = finite && std::isfinite(v);
      for (double t : arm->applied_torques()) finite = finite && std::isfinite(t);
      std::fprintf(stderr,
                   "jb run: device %s: held drive '%s' until step %ld: max |qd| %.6f, state and "
                   "torques %s\n",
                   a.device.c_str(), server->name().c_str(), arm->steps(), speed,
                   finite ? "finite" : "NOT FINITE");
    }
  }
}

void DeviceRun::report_links() {
  if (const RemoteLinks* links = sys->links()) {
    const LinkCounters& c = links->counters();
    std::fprintf(stderr,
                 "jb run: device %s: %llu messages sent, %llu received, %llu refused (%llu NaN, "
                 "%llu stale, %llu skipped a cycle, %llu malformed), %llu lost, %llu of a past "
                 "cycle\n",
                 a.device.c_str(), static_cast<unsigned long long>(c.sent.load()),
                 static_cast<unsigned long long>(c.received.load()),
                 static_cast<unsigned long long>(c.rejected()),
                 static_cast<unsigned long long>(c.not_a_number.load()),
                 static_cast<unsigned long long>(c.stale.load()),
                 static_cast<unsigned long long>(c.skipped_cycle.load()),
                 static_cast<unsigned long long>(c.malformed.load()),
                 static_cast<unsigned long long>(c.lost.load()),
                 static_cast<unsigned long long>(c.old_cycle.load()));
    out.links = {c.sent.load(), c.received.load(), c.rejected(), c.lost.load(), c.old_cycle.load()};
    if (drives) {
      std::uint64_t drive_messages = 0;
      for (const auto& s : drives->servers()) drive_messages += s->counters().states.load();
      for (const auto& d : drives->remotes()) drive_messages += d->counters().torques.load();
      out.drive_messages = drive_messages;
      std::fprintf(stderr, "jb run: device %s: %llu drive messages\n", a.device.c_str(),
                   static_cast<unsigned long long>(drive_messages));
    }
  }
}

}  // namespace

int run_device(const RunArgs& a, jb::distributed::DeviceOutcome& out) {
  return DeviceRun(a, out).run();
}

}  // namespace jb::cli
