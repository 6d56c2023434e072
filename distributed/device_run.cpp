// The device run (device_run.hpp): the helpers, the opening phases and the entry point
// (device_run_phases.hpp has the class).
#include <cstdio>
#include <iostream>

#include "device_run_phases.hpp"

namespace jb::distributed {

namespace fs = std::filesystem;
using namespace jb::rt;

std::string exact_joint_values(const jb::blocks::SimulatedArm& arm) {
  std::string q;
  char buf[40];
  for (double v : arm.q()) {
    std::snprintf(buf, sizeof buf, " %.17g", v);
    q += buf;
  }
  return q;
}

bool simulations_ended(const System& system) {
  return simulations_ended(system.services());
}

bool simulations_ended(SystemServices& services) {
  const auto& registry = jb::blocks::drive_registry(services);
  int arms = 0;
  for (const std::string& name : registry.names()) {
    const auto arm = registry.find_arm(name);
    if (!arm) continue;
    if (!arm->ended()) return false;
    ++arms;
  }
  return arms > 0;
}

namespace {

Result<Distribution> open_distribution(const DeviceRunOptions& a) {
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

}  // namespace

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
  auto loaded =
      load_system(a, false, dds ? dds->transport.get() : nullptr, dds ? dds->services : nullptr);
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
    if (a.control && a.control->observe)
      for (const auto& server : drives->servers()) server->observe_states(a.control->observe, 1);
    else if (!drives->servers().empty() && a.joint_states_every > 0)
      dds->joint_states = std::make_unique<JointStateFeed>(*dds->participant, *drives,
                                                           a.joint_states_every, a.ros_namespace);
    auto beacon = StatusBeacon::create(*dds->participant, fs::path(a.file).stem().string(),
                                       [this] { return status_now(); });
    if (!beacon) {
      std::cerr << "jb run: the status topic: " << beacon.error().message << '\n';
      return kExitBadInput;
    }
    dds->status = std::move(*beacon);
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
    auto ready = start_barrier(*links, drives.get(), *dds->presence,
                               std::chrono::duration_cast<std::chrono::milliseconds>(*wait),
                               a.control ? &a.control->end : a.stop);
    if (!ready && a.control && a.control->end.load()) {
      // Its host ended it before it ran (the arm re-formed again): it did not run, so not 0.
      std::cerr << "jb run: device " << a.device
                << ": ended by its host before every peer was there; it did not run\n";
      return kExitPeersMissing;
    }
    if (!ready && a.stop && a.stop->load()) {
      std::cerr << "jb run: device " << a.device
                << ": stopped (a signal) before every peer was there; it did not run\n";
      return kExitPeersMissing;
    }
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
                    [p = presence] { return silent_peer(*p, 3, true); });
  }
  return kExitOk;
}

int run_device(const DeviceRunOptions& a, DeviceOutcome& out) {
  return DeviceRun(a, out).run();
}

}  // namespace jb::distributed
