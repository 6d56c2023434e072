// The device run's watch: the resources started, the run watched until it ends (a fault, a failed
// or departed peer, the tests' end, --for, a signal).
#include <cstdio>
#include <thread>

#include "device_run_phases.hpp"

namespace jb::distributed {

namespace fs = std::filesystem;
using namespace jb::rt;

int DeviceRun::watch_until_end() {
  for (Resource* r : sys->resources()) {
    if (a.trace) r->set_observer(&trace);
  }
  for (Resource* r : sys->resources()) r->start();
  start = std::chrono::steady_clock::now();
  if (a.control) a.control->started.store(true);
  phase.store(DeviceState::Running);
  if (dds && dds->status) dds->status->changed();
  while (!(a.stop && a.stop->load()) && !sys->test_report().end_requested.load() &&
         !(a.control && a.control->end.load()) &&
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
      if (presence) stop_for(a.device);
      break;
    }
    if (!presence) {
      if (simulations_ended(*sys)) {
        log::info("every simulated arm has run its CYCLES (SIM_CONTROL DONE): the run ends");
        break;
      }
      continue;
    }
    if (a.control && drives && a.control->first_cycle_ns.load() == 0)
      for (const auto& server : drives->servers())
        if (const auto t = server->first_cycle_ns(); t != 0) a.control->first_cycle_ns.store(t);
    if (a.control && a.control->hold.load() && !hold_asked && drives) {
      for (const auto& server : drives->servers()) server->hold_now(a.control->hold_reason);
      hold_asked = true;
    }
    if (verdict(std::chrono::steady_clock::now()) == Verdict::End) {
      // Under a host the simulator does not end but for its line's end: a failed device holds
      // the arm (if the watchdog has not yet), held until the host ends the run (it re-forms
      // the arm from the modules still there).
      const bool simulator = a.control && drives && !drives->servers().empty();
      if (!simulator || std::all_of(drives->servers().begin(), drives->servers().end(),
                                    [](const auto& s) { return s->all_run(); }))
        break;
      if (!a.control->faulted.load()) {
        for (const auto& server : drives->servers()) server->hold_now("a device failed");
        a.control->faulted.store(true);
      }
    }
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
    case FaultHold::Step::None:
      break;
    case FaultHold::Step::Naming:
    case FaultHold::Step::Holding:
      return Verdict::Go;
    case FaultHold::Step::Over:
      return Verdict::End;
    case FaultHold::Step::Reported: {
      const auto& f = fault_hold->fault();
      if (!f->requested.empty()) {
        // Asked for by the host (an arm about to be re-formed): no failure, nobody to blame.
        log::info("device " + a.device + ": " + fault_hold->failure() +
                  "; holding the arm (gravity compensated, braking)");
        return Verdict::Go;
      }
      if (a.control) a.control->faulted.store(true);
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
      stop_for(f->who.empty() ? a.device : f->who);
      return Verdict::Go;
    }
  }
  // Any device: a peer that stopped beating, or whose liveliness lapsed (before the ends on
  // purpose below: a simulator that held after a fault and left must not end this one's run
  // as if it were done).
  if (sys->links() && now - start > watch.silence) {
    if (auto p = failed_peer(*presence, watch.silence)) {
      log::error("device " + a.device + ": device " + p->device + " failed (" + p->why +
                 "); this device sends nothing more and stops");
      exit_code = kExitPeerFailed;
      stop_for(p->device);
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
      stop_for(failed);
      return Verdict::End;
    }
  }
  // A device that is silent or gone (not yet failed by the 100 ms above) keeps this one from
  // ending on purpose: a peer that stops because of it says STOPPING too.
  if (!silent_peer(*presence, 3).empty()) return Verdict::Go;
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

void DeviceRun::stop_for(const std::string& failed) {
  if (failed != a.device) {  // a device that stops on its own fault blames nobody else
    std::lock_guard lock(blamed_mutex);
    if (blamed.empty()) blamed = failed;
  }
  presence->stop_for_failure(failed);
  if (dds && dds->status) dds->status->changed();
}

DeviceStatus DeviceRun::status_now() {
  DeviceStatus s;
  s.device = a.device;
  s.state = phase.load();
  {
    std::lock_guard lock(blamed_mutex);
    s.blames = blamed;
  }
  if (drives && !drives->servers().empty()) {
    // The simulator's device: its (first) arm's lockstep cycles.
    const auto& server = *drives->servers().front();
    if (server.faulted()) {
      if (s.state == DeviceState::Running) s.state = DeviceState::Held;
      if (auto f = server.fault(); f && s.blames.empty() && f->requested.empty()) s.blames = f->who;
    }
    const CycleHistogram& h = server.cycle_times();
    s.cycles = h.cycles();
    if (*s.cycles > 0) s.last_cycle_us = static_cast<double>(h.last_ns()) / 1e3;
    s.histogram = h.counts();
  }
  if (dds && dds->joint_states) s.feed_writer = dds->joint_states->writer();
  return s;
}

}  // namespace jb::distributed
