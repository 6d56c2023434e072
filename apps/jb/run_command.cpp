#include "run_command.hpp"
#include "exit_codes.hpp"

#include "cli_support.hpp"
#include "coverage_command.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/xml_escape.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "jointblocks/common/log.hpp"
#include "jointblocks/common/realtime.hpp"
#include "jointblocks/dds/dds_comm_bus.hpp"
#include "jointblocks/dds/dds_transport.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/function_library.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"
#include "jointblocks/runtime/type_writer.hpp"
#include "jointblocks/scenario/device_outcome.hpp"
#include "jointblocks/scenario/joint_state_feed.hpp"
#include "jointblocks/scenario/peer_watch.hpp"
#include "jointblocks/scenario/start_barrier.hpp"
#include "jointblocks/st/st_block.hpp"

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

struct RunArgs {
  std::string file;
  std::string device;
  std::string app;
  std::string duration;
  bool trace = false;
  std::vector<std::string> type_dirs;
  bool prefer_type_files = false;
  std::string export_dir;
  std::string coverage_dir;
  int domain = -1;        ///< DDS domain (-1: $JB_DDS_DOMAIN or 0)
  std::string partition;  ///< DDS partition (empty: $JB_DDS_PARTITION or jb-<file stem>)
  std::vector<std::string> interfaces;  ///< DDS interfaces (empty: loopback only)
  std::vector<std::string> peers;       ///< hosts to discover by unicast (with --interface)
  std::string wait = "10s";             ///< how long to wait for the other devices
  std::string watchdog = "15ms";        ///< a lockstep cycle that takes longer is a fault
  std::string hold = "1s";              ///< how long the simulator holds the arm after one
  unsigned joint_states_every = 10;     ///< ROS 2's /joint_states every this many cycles (0: off)
  std::string ros_namespace;            ///< the feed's ROS 2 namespace (empty: the global one)
  bool rt = false;                      ///< SCHED_FIFO (and --cpu) for this process
  int cpu = -1;                         ///< with --rt: the CPU to pin to (-1: none)
  std::string outcome;                  ///< where the run's outcome goes as JSON (empty: nowhere)
};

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
  std::unique_ptr<jb::scenario::JointStateFeed> joint_states;  ///< ROS 2's /joint_states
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

Result<std::unique_ptr<System>> load(const RunArgs& a, bool manual_clock,
                                     Transport* transport = nullptr,
                                     std::shared_ptr<SystemServices> services = nullptr) {
  SystemOptions opt;
  opt.transport = transport;
  opt.services = std::move(services);
  opt.application = a.app;
  opt.device = a.device;
  for (const auto& d : a.type_dirs) opt.type_path.emplace_back(d);
  opt.prefer_type_files = a.prefer_type_files;
  // The joint modules' adapters and composites are always on the path, after the user's own.
  opt.type_path.push_back(jb::blocks::joint_types_dir());
  opt.registry = &jb::blocks::joint_block_registry();
  opt.manual_clock = manual_clock;
  if (std::filesystem::path(a.file).extension() == ".sys") {
    TypeLibrary types;
    auto spec = load_system_file(a.file, types);
    if (!spec) return spec.error();
    if (auto r = jb::blocks::check_chain_tasks(*spec); !r) return r.error();
  }
  return System::load(a.file, opt);
}

/// The run; what a supervisor reads of it goes into `out` on the way (run() writes it).
int run_here(const RunArgs& a, jb::scenario::DeviceOutcome& out) {
  std::optional<std::chrono::nanoseconds> limit;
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
  std::optional<Distribution> dds;
  if (!a.device.empty()) {
    auto d = open_distribution(a);
    if (!d) {
      std::cerr << "jb run: " << d.error().message << '\n';
      return kExitBadInput;
    }
    dds = std::move(*d);
  }
  // Declared before the system: the drives outlive the blocks bound to them.
  std::unique_ptr<jb::blocks::DriveLinks> drives;
  auto sys = load(a, false, dds ? dds->transport.get() : nullptr, dds ? dds->services : nullptr);
  if (!sys) {
    std::cerr << "jb run: " << sys.error().message << '\n';
    return kExitBadInput;
  }
  // However this returns: the resources stop, then DDS goes (its threads call into the links,
  // the drives and the presence), and only then what those callbacks use.
  struct DdsFirst {
    std::optional<Distribution>& dds;
    System& system;
    ~DdsFirst() {
      system.stop();
      if (dds) dds->close();
    }
  } dds_first{dds, **sys};
  if (dds) {
    // Joint blocks here whose simulator is elsewhere, or the other way round.
    auto d = jb::blocks::DriveLinks::open(**sys, *dds->transport, std::chrono::milliseconds(200));
    if (!d) {
      std::cerr << "jb run: " << d.error().message << '\n';
      return kExitBadInput;
    }
    drives = std::move(*d);
    for (const auto& line : drives->describe()) log::info("device " + a.device + ": " + line);
    if (!drives->servers().empty() && a.joint_states_every > 0)
      dds->joint_states = std::make_unique<jb::scenario::JointStateFeed>(
          *dds->participant, *drives, a.joint_states_every, a.ros_namespace);
  }
  if (const RemoteLinks* links = (*sys)->links(); links && !links->peers().empty()) {
    // Wait for every device this one talks to before the first event (scenario/start_barrier).
    const auto wait = parse_duration(a.wait);
    if (!wait) {
      std::cerr << "jb run: --wait '" << a.wait << "' is not a duration\n";
      return kExitBadInput;
    }
    auto presence =
        jb::dds::Presence::create(*dds->participant, fs::path(a.file).stem().string(), a.device);
    if (!presence) {
      std::cerr << "jb run: " << presence.error().message << '\n';
      return kExitBadInput;
    }
    dds->presence = std::move(*presence);
    auto ready = jb::scenario::start_barrier(
        *links, drives.get(), *dds->presence,
        std::chrono::duration_cast<std::chrono::milliseconds>(*wait), &g_stop);
    if (!ready) {
      std::cerr << "jb run: device " << a.device << ": " << ready.error().message << " after "
                << a.wait << " (are they running, on the same --domain and --partition?)\n";
      return kExitPeersMissing;
    }
    log::info("device " + a.device + ": every peer is there");
  }
  const auto cycle_limit = parse_duration(a.watchdog);
  const auto hold_for = parse_duration(a.hold);
  if (!cycle_limit || *cycle_limit <= std::chrono::nanoseconds(0) || !hold_for) {
    std::cerr << "jb run: --watchdog '" << a.watchdog << "' or --hold '" << a.hold
              << "' is not a duration\n";
    return kExitBadInput;
  }
  jb::scenario::WatchLimits watch;
  watch.cycle = std::chrono::duration_cast<std::chrono::milliseconds>(*cycle_limit);
  jb::dds::Presence* presence = dds ? dds->presence.get() : nullptr;
  if (presence && drives) {
    // The simulator's watchdog on the cycle numbers, the heartbeat naming whom to blame.
    for (const auto& server : drives->servers())
      server->watch(std::chrono::duration_cast<std::chrono::microseconds>(*cycle_limit),
                    std::chrono::milliseconds(1),
                    [presence] { return jb::scenario::silent_peer(*presence, 3); });
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  TracePrinter trace;
  for (Resource* r : (*sys)->resources()) {
    if (a.trace) r->set_observer(&trace);
  }
  for (Resource* r : (*sys)->resources()) r->start();
  const auto start = std::chrono::steady_clock::now();
  int exit_code = 0;
  std::optional<std::chrono::steady_clock::time_point> fault_seen, hold_until;
  bool exit_loop = false;
  while (!g_stop.load() && !(*sys)->test_report().end_requested.load() &&
         (!limit || std::chrono::steady_clock::now() - start < *limit)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(presence ? 1 : 5));
    if ((*sys)->services().start_failed()) {
      // A block's INIT failed (its own reason): the system has not started; nothing runs on.
      for (const auto& f : (*sys)->services().start_failures()) {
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
      if (simulations_ended(**sys)) {
        log::info("every simulated arm has run its CYCLES (SIM_CONTROL DONE): the run ends");
        break;
      }
      continue;
    }
    const auto now = std::chrono::steady_clock::now();
    if (hold_until) {
      if (now >= *hold_until) break;
      continue;
    }
    // The simulator: a cycle that did not complete. Reported once the heartbeat has named the
    // device (or after 100 ms without: a stuck one); the hold has begun already.
    const jb::blocks::DriveServer* faulted = nullptr;
    if (drives)
      for (const auto& server : drives->servers())
        if (server->faulted()) faulted = server.get();
    if (faulted) {
      if (!fault_seen) fault_seen = now;
      const auto f = faulted->fault();
      if (f->who.empty() && now - *fault_seen < std::chrono::milliseconds(100)) continue;
      out.failure = jb::scenario::describe(*f, watch.cycle);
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
      hold_until = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(*hold_for);
      continue;
    }
    // Any device: a peer that stopped beating, or whose liveliness lapsed (before the ends on
    // purpose below: a simulator that held after a fault and left must not end this one's run
    // as if it were done).
    if ((*sys)->links() && now - start > watch.silence) {
      if (auto p = jb::scenario::failed_peer(*presence, watch.silence)) {
        log::error("device " + a.device + ": device " + p->device + " failed (" + p->why +
                   "); this device sends nothing more and stops");
        exit_code = kExitPeerFailed;
        presence->stop_for_failure(p->device);
        break;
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
        log::error("device " + a.device + ": " + what +
                   "; this device sends nothing more and stops");
        exit_code = kExitPeerFailed;
        presence->stop_for_failure(failed);
        break;
      }
    }
    // A device that is silent or gone (not yet failed by the 100 ms above) keeps this one from
    // ending on purpose: a peer that stops because of it says STOPPING too.
    if (!jb::scenario::silent_peer(*presence, 3).empty()) continue;
    // The simulator's device: every arm it serves has run its CYCLES (as in one process).
    if (drives && !drives->servers().empty() &&
        std::all_of(drives->servers().begin(), drives->servers().end(),
                    [](const auto& server) { return server->all_run(); })) {
      log::info("device " + a.device +
                ": every simulated arm has run its CYCLES (SIM_CONTROL DONE): the run ends");
      break;
    }
    // The joints of a remote drive: its simulator's device has ended on purpose (said
    // STOPPING): the lockstep's clock has stopped, the run is over here too.
    if (drives)
      for (const std::string& sim : drives->server_devices())
        if (presence->left(sim)) {
          log::info("device " + a.device + ": device " + sim +
                    " (the simulator) has ended: the run ends");
          exit_loop = true;
        }
    // Any device: every device it talks to has ended on purpose: nothing more can come.
    if (const RemoteLinks* links = (*sys)->links();
        !exit_loop && links && !links->peers().empty()) {
      const auto peers = links->peers();
      if (std::all_of(peers.begin(), peers.end(),
                      [&](const std::string& p) { return presence->left(p); })) {
        log::info("device " + a.device + ": every device it talks to has ended: the run ends");
        exit_loop = true;
      }
    }
    if (exit_loop) break;
  }
  std::uint64_t events = 0;
  std::size_t dropped = 0;
  for (Resource* r : (*sys)->resources()) {
    r->stop();
    events += r->dispatched();
    dropped += r->dropped_at_stop();
  }
  // The watchdogs ask the presence, which goes with the transport below.
  if (drives)
    for (const auto& server : drives->servers()) server->stop_watch();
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
    const auto& registry = jb::blocks::drive_registry((*sys)->services());
    for (const std::string& name : registry.names()) {
      const auto arm = registry.find_arm(name);
      if (!arm) continue;
      std::fprintf(stderr, "jb run: drive '%s' made %ld steps; q =%s\n", name.c_str(), arm->steps(),
                   exact_joint_values(*arm).c_str());
      out.drives.push_back(
          {name, arm->steps(), std::vector<double>(arm->q().begin(), arm->q().end())});
    }
  }
  if (hold_until && drives) {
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
  if (const RemoteLinks* links = (*sys)->links()) {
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
  // The transport goes before the system: no message may arrive for blocks that are gone.
  if (dds) dds->close();
  std::fprintf(stderr,
               "jb run: stopped after %.3f s: %llu events in %zu resources, %zu queued events "
               "dropped at stop\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
               static_cast<unsigned long long>(events), (*sys)->resources().size(), dropped);
  const TestReport& tests = (*sys)->test_report();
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

int run(const RunArgs& a) {
  jb::scenario::DeviceOutcome out;
  out.device = a.device;
  out.exit_code = run_here(a, out);
  if (!a.outcome.empty()) {
    if (auto w = jb::scenario::write_outcome(out, a.outcome); !w) {
      std::cerr << "jb run: " << w.error().message << '\n';
      if (out.exit_code == kExitOk) return kExitBadInput;
    }
  }
  return out.exit_code;
}

/// A transport that carries nothing: what `jb check` builds each device's links on, to list them.
class ListingTransport final : public Transport {
 public:
  struct Out final : Outbound {
    bool send(std::span<const std::byte>, std::uint64_t) override { return true; }
    int matched() const override { return 1; }
  };
  struct In final : Inbound {
    int matched() const override { return 1; }
  };
  Result<Outbound*> outbound(const std::string&, const std::string&, std::size_t) override {
    return &out_;
  }
  Result<Inbound*> inbound(const std::string&, const std::string&, std::size_t, Receive) override {
    return &in_;
  }
  Result<Outbound*> topic_writer(const std::string&, std::size_t) override { return &out_; }
  Result<Inbound*> topic_reader(const std::string&, std::size_t, Receive) override { return &in_; }

 private:
  Out out_;
  In in_;
};

/// What crosses between the devices of a file: each device's outgoing links, one line each.
Result<std::vector<std::string>> carried_connections(const RunArgs& a) {
  TypeLibrary types;
  auto spec = load_system_file(a.file, types);
  if (!spec) return spec.error();
  std::vector<std::string> out;
  if (spec->devices.size() < 2) return out;
  for (const DeviceSpec& d : spec->devices) {
    ListingTransport t;
    RunArgs one = a;
    one.device = d.name;
    auto sys = load(one, true, &t);
    if (!sys) return sys.error();
    if (!(*sys)->links()) continue;
    for (const auto& line : (*sys)->links()->describe()) out.push_back(d.name + ": " + line);
  }
  return out;
}

/// A file of several applications whose whole does not load: each application on its own, as
/// `--app` would run it (an error in one keeps no other from running). 0 with a line for each:
/// the file is read; what does not load here is said, as a warning. -1: not such a file.
int check_each_application(const RunArgs& a, const std::string& whole_error) {
  if (!a.app.empty() || !a.device.empty() || fs::path(a.file).extension() != ".sys") return -1;
  TypeLibrary types;
  auto spec = load_system_file(a.file, types);
  if (!spec || spec->applications.size() < 2) return -1;
  std::cout << a.file << ": the whole does not load (" << whole_error
            << "); each application on its own:\n";
  std::size_t ok = 0;
  for (const ApplicationSpec& app : spec->applications) {
    RunArgs one = a;
    one.app = app.name;
    auto sys = load(one, true);
    if (sys) {
      ++ok;
      std::cout << "  application " << app.name << ": ok (" << (*sys)->block_count()
                << " blocks in " << (*sys)->resources().size() << " resources)\n";
    } else {
      std::cout << "  warning: application " << app.name
                << " does not load here: " << sys.error().message << '\n';
    }
  }
  std::cout << "  " << ok << " of " << spec->applications.size() << " applications load\n";
  return 0;
}

int check(const RunArgs& a) {
  auto sys = load(a, true);
  if (!sys) {
    if (const int each = check_each_application(a, sys.error().message); each >= 0) return each;
    std::cerr << "jb check: " << sys.error().message << '\n';
    return kExitBadInput;
  }
  SystemOptions opt;
  opt.application = a.app;
  for (const auto& d : a.type_dirs) opt.type_path.emplace_back(d);
  opt.prefer_type_files = a.prefer_type_files;
  opt.type_path.push_back(jb::blocks::joint_types_dir());
  opt.registry = &jb::blocks::joint_block_registry();
  auto unmapped =
      a.device.empty() ? System::check_unmapped(a.file, opt) : Result<MappingCheck>(MappingCheck{});
  if (!unmapped) {
    std::cerr << "jb check: " << unmapped.error().message << '\n';
    return kExitBadInput;
  }
  if (unmapped->applications > 0 && unmapped->unmapped.size() == unmapped->applications) {
    std::cout << a.file << ": ok, but no application is mapped to a device, so nothing of them "
              << "would run (add Mapping elements: the 4diac IDE's system configuration does)\n";
  } else {
    std::cout << a.file << ": ok (" << (*sys)->block_count() << " blocks in "
              << (*sys)->resources().size() << " resources)\n";
  }
  for (const UnmappedApplication& u : unmapped->unmapped) {
    std::cout << "  application " << u.name << ": " << u.blocks << " blocks and " << u.connections
              << " connections check out; mapped to no device\n";
  }
  // A communication block whose ID names a protocol this runtime does not speak loads, and its
  // INIT will fail: said here, so that nothing seems to communicate that does not.
  for (const auto& [path, b] : (*sys)->blocks()) {
    const int id = b->interface().find_data_input("ID");
    if (id < 0 || b->data_input_type(id).kind() != jb::rt::TypeKind::Wstring) continue;
    const auto& text = *static_cast<const std::string*>(b->data_input_storage(id));
    if (const std::string p = jb::rt::unsupported_protocol(text); !p.empty())
      std::cout << "  warning: " << path << " (" << b->type_name() << "): ID " << text
                << " names protocol '" << p
                << "', which this runtime does not speak: its INIT will fail (QO = FALSE)\n";
  }
  if (a.device.empty() && fs::path(a.file).extension() != ".fboot") {
    auto carried = carried_connections(a);
    if (!carried) {
      std::cerr << "jb check: " << carried.error().message << '\n';
      return kExitBadInput;
    }
    if (!carried->empty()) {
      std::cout << "  carried between devices when each runs in its own process ("
                << carried->size() << " links):\n";
      for (const auto& line : *carried) std::cout << "    " << line << '\n';
    }
  }
  return 0;
}

int export_types(const RunArgs& a) {
  std::error_code ec;
  fs::create_directories(a.export_dir, ec);
  if (ec) {
    std::cerr << "jb types: cannot create " << a.export_dir << ": " << ec.message() << '\n';
    return kExitBadInput;
  }
  int n = 0;
  const TypeRegistry& registry = jb::blocks::joint_block_registry();
  for (const BlockTypeInfo* t : registry.types()) {
    // A family (PUBLISH_n, ARRAY2VALUES_n_TYPE): the IDE has its own generic types.
    if (t->generic || t->configured) continue;
    auto b = registry.create(t->name);
    if (!b) continue;
    // The IEC 61131-3 functions are the IDE's own library's types: it has their files.
    if (library_function(t->name)) continue;
    // The block's service sequences (its unit tests, docs/testing.md), from its file in the
    // repository, so that the IDE shows them.
    std::string service =
        "  <Service Comment=\"implemented in C++ by the jointblocks runtime\"/>\n";
    if (std::ifstream in(jb::blocks::joint_types_dir() / (t->name + ".fbt")); in) {
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      const auto from = text.find("<Service ");
      const auto to = text.find("</Service>");
      if (from != std::string::npos && to != std::string::npos && to > from)
        service = "  " + text.substr(from, to + 10 - from) + "\n";
    }
    const std::string text = fbt_text(t->name, t->comment, (*b)->interface(), service);
    if (auto w = write_file(fs::path(a.export_dir) / (t->name + ".fbt"), text); !w) {
      std::cerr << "jb types: " << w.error().message << '\n';
      return 1;
    }
    ++n;
  }
  // The joint modules' adapter and composite types, as they are in the repository.
  for (const auto& entry : fs::directory_iterator(jb::blocks::joint_types_dir())) {
    // The C++ blocks' own files were just written from their interfaces; copy the rest.
    if (registry.contains(entry.path().stem().string())) continue;
    fs::copy_file(entry.path(), fs::path(a.export_dir) / entry.path().filename(),
                  fs::copy_options::overwrite_existing, ec);
    if (ec) {
      std::cerr << "jb types: cannot write " << entry.path().filename() << ": " << ec.message()
                << '\n';
      return kExitBadInput;
    }
    ++n;
  }
  for (const char* name : {"VEC3", "MAT3", "VEC6", "POSE", "MAT6"}) {
    const std::string text =
        array_dtp_text(*find_builtin_type(name), "jointblocks robot type, column-major as Eigen");
    if (auto w = write_file(fs::path(a.export_dir) / (std::string(name) + ".dtp"), text); !w) {
      std::cerr << "jb types: " << w.error().message << '\n';
      return 1;
    }
    ++n;
  }
  std::cout << "wrote " << n << " type files to " << a.export_dir << '\n';
  return 0;
}

const char* kind_name(TypeFile::Kind k) {
  switch (k) {
    case TypeFile::Kind::Composite:
      return "composite (file)";
    case TypeFile::Kind::Basic:
      return "basic FB (file, interface only)";
    case TypeFile::Kind::Simple:
      return "simple FB (file, interface only)";
    case TypeFile::Kind::Service:
      return "service FB (file, interface only)";
    case TypeFile::Kind::Adapter:
      return "adapter (file)";
    case TypeFile::Kind::Data:
      return "data type (file)";
    case TypeFile::Kind::SubApp:
      return "subapplication (file)";
  }
  return "file";
}

/// `jb types`: every type the runtime knows, with its kind and where it comes from.
int list_types(const RunArgs& a) {
  const TypeRegistry& registry = jb::blocks::joint_block_registry();
  std::set<std::string> standard_names;
  for (const BlockTypeInfo* t : builtin_registry().types()) standard_names.insert(t->name);
  std::printf("%-16s %-34s %s\n", "TYPE", "KIND", "FROM");
  for (const BlockTypeInfo* t : registry.types()) {
    const bool standard = standard_names.count(t->name) > 0;
    std::printf("%-16s %-34s %s\n", t->name.c_str(),
                t->generic      ? "C++ block, generic family"
                : t->configured ? "C++ block, configured family"
                                : "C++ block",
                standard ? "built in: IEC 61499 standard and 4diac library blocks"
                         : "built in: jointblocks joint-module blocks");
  }
  for (const char* name : {"VEC3", "MAT3", "VEC6", "POSE", "MAT6"})
    std::printf("%-16s %-34s %s\n", name, "data type (C++)", "built in: jointblocks robot types");
  std::vector<fs::path> dirs;
  for (const auto& d : a.type_dirs) dirs.emplace_back(d);
  dirs.push_back(jb::blocks::joint_types_dir());
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      const auto ext = it->path().extension();
      if (ext == ".fbt" || ext == ".adp" || ext == ".dtp" || ext == ".sub")
        files.push_back(it->path());
    }
    if (ec) {
      std::cerr << "jb types: cannot read " << dir << ": " << ec.message() << '\n';
      return kExitBadInput;
    }
    std::sort(files.begin(), files.end());
    TypeLoader loader({dir});
    for (const fs::path& f : files) {
      const std::string name = f.stem().string();
      if (registry.contains(name)) continue;  // its C++ implementation wins (listed above)
      TypeLibrary types;
      auto tf = loader.load_file(f, types);
      std::string kind = tf ? kind_name(tf->kind) : "unreadable file", why;
      if (tf && tf->body) {
        // A basic or simple FB runs from its Structured Text if the engine takes all of it.
        Result<bool> ok = true;
        if (auto st = loader.st_type(*tf, f, types); !st) {
          ok = st.error();
        } else if (auto block = jb::st::make_block(**st); !block) {
          ok = block.error();
        }
        const bool simple = tf->kind == TypeFile::Kind::Simple;
        kind = std::string(simple ? "simple" : "basic") +
               (ok ? " FB (file, Structured Text)" : " FB (file, interface only)");
        if (!ok) {
          why = ok.error().message;
          // The message starts with the file, which the line shows already.
          if (why.rfind(f.string(), 0) == 0) why = why.substr(f.string().size());
          if (!why.empty() && why[0] == ':') why = why.substr(why.find(' ') + 1);
        }
      }
      std::printf("%-16s %-34s %s%s\n", name.c_str(), kind.c_str(), f.string().c_str(),
                  why.empty() ? "" : ("  (does not run: " + why + ")").c_str());
    }
  }
  return 0;
}

}  // namespace

void add_run_commands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run_cmd = app.add_subcommand(
      "run", "load and run an IEC 61499 system (.sys) or a FORTE boot file (.fboot)");
  run_cmd->add_option("file", args->file, "system file (.sys) or FORTE boot file (.fboot)")
      ->required();
  run_cmd->add_option("--device", args->device,
                      "run only this device; connections to the others go over Fast DDS");
  run_cmd->add_option("--domain", args->domain, "DDS domain id (default $JB_DDS_DOMAIN or 0)");
  run_cmd->add_option("--partition", args->partition,
                      "DDS partition (default $JB_DDS_PARTITION or jb-<file name>)");
  run_cmd->add_option("--interface", args->interfaces,
                      "network address DDS may use (repeatable; default: loopback only)");
  run_cmd->add_option("--peer", args->peers,
                      "with --interface: a host to discover by unicast (repeatable; default: "
                      "multicast discovery)");
  run_cmd->add_option("--wait", args->wait, "how long to wait for the other devices")
      ->capture_default_str();
  run_cmd
      ->add_option("--watchdog", args->watchdog,
                   "with --device: a lockstep cycle whose torques take longer is a fault")
      ->capture_default_str();
  run_cmd
      ->add_option("--hold", args->hold,
                   "with --device: how long the simulator holds the arm after a fault")
      ->capture_default_str();
  run_cmd
      ->add_option("--joint-states", args->joint_states_every,
                   "with --device: publish the simulated arm on ROS 2's /joint_states every "
                   "this many cycles (0: not at all)")
      ->capture_default_str();
  run_cmd->add_option("--ros-namespace", args->ros_namespace,
                      "with --device: publish the joint states as /NS/joint_states (ROS 2 topics "
                      "know no DDS partition: two deployments on one domain need two namespaces)");
  run_cmd->add_flag("--rt", args->rt,
                    "real-time scheduling: SCHED_FIFO for this process (a warning where not "
                    "permitted)");
  run_cmd->add_option("--cpu", args->cpu, "with --rt: pin this process to this CPU");
  run_cmd->add_option("--outcome", args->outcome,
                      "write how the run ended as JSON to this file (for a supervisor: jb deploy, "
                      "the distributed demo)");
  run_cmd->add_option("--app", args->app,
                      "run only this application (on the devices it is mapped to)");
  run_cmd->add_option("--for", args->duration,
                      "stop after this long (e.g. 2s, 500ms); default: until SIGINT/SIGTERM");
  run_cmd->add_flag("--trace", args->trace, "print every event as it is dispatched");
  run_cmd->add_option("--types", args->type_dirs,
                      "more directories to search for .fbt/.adp/.dtp files");
  run_cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                    "a basic or simple FB's .fbt on the type path runs even where a C++ block "
                    "has its name (by default the C++ block wins)");
  run_cmd->callback([&exit_code, args] { exit_code = run(*args); });

  CLI::App* check_cmd = app.add_subcommand("check", "validate a system without running it");
  check_cmd->add_option("file", args->file, "system file (.sys) or FORTE boot file (.fboot)")
      ->required();
  check_cmd->add_option("--device", args->device, "check only this device");
  check_cmd->add_option("--app", args->app, "check only this application");
  check_cmd->add_option("--types", args->type_dirs,
                        "more directories to search for .fbt/.adp/.dtp files");
  check_cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                      "a basic or simple FB's .fbt on the type path runs even where a C++ block "
                      "has its name (by default the C++ block wins)");
  check_cmd->callback([&exit_code, args] { exit_code = check(*args); });

  CLI::App* types_cmd = app.add_subcommand(
      "types", "list the types the runtime knows (name, kind, where from), or export them");
  types_cmd->add_option("--export", args->export_dir,
                        "write .fbt/.dtp interface files here for the 4diac IDE");
  types_cmd->add_option("--types", args->type_dirs, "more directories of type files to list");
  types_cmd->add_option("--coverage", args->coverage_dir,
                        "load and start every type of this library as a one-block system and "
                        "report, per folder, how many run, and why each other one does not");
  types_cmd->callback([&exit_code, args] {
    if (!args->coverage_dir.empty())
      exit_code = type_coverage(args->coverage_dir);
    else
      exit_code = args->export_dir.empty() ? list_types(*args) : export_types(*args);
  });
}

}  // namespace jb::cli
