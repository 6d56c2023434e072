// The device run's report at the end: events, tests, drives, links, and the outcome its supervisor
// reads.
#include <cmath>
#include <cstdio>

#include "device_run_phases.hpp"
#include "jointblocks/common/percentile.hpp"

namespace jb::distributed {

namespace fs = std::filesystem;
using namespace jb::rt;

int DeviceRun::report_end(int code) {
  exit_code = code;
  // The status's last word, published as the transport closes below.
  phase.store(code == kExitStartFailed || code == kExitBadInput ? DeviceState::Failed
                                                                : DeviceState::Stopped);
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
      // From the state of a cycle published to its last torque taken (docs/performance.md).
      if (const auto& t = arm->cycle_times(); !t.empty())
        std::fprintf(stderr,
                     "jb run: device %s: drive '%s' cycle median %.1f us, p99 %.1f us over %zu "
                     "cycles\n",
                     a.device.c_str(), server->name().c_str(), percentile(t, 0.5) * 1e6,
                     percentile(t, 0.99) * 1e6, t.size());
      std::optional<std::int64_t> first;
      if (server->first_cycle_ns() != 0) first = server->first_cycle_ns();
      out.drives.push_back({server->name(), arm->steps(),
                            std::vector<double>(arm->q().begin(), arm->q().end()),
                            std::vector<double>(arm->qd().begin(), arm->qd().end()), first});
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
      out.drives.push_back({name, arm->steps(),
                            std::vector<double>(arm->q().begin(), arm->q().end()),
                            std::vector<double>(arm->qd().begin(), arm->qd().end()), std::nullopt});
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
      std::uint64_t drive_messages = 0, refused = 0, late = 0;
      for (const auto& s : drives->servers()) {
        drive_messages += s->counters().states.load();
        refused += s->counters().refused.load();
      }
      for (const auto& d : drives->remotes()) {
        drive_messages += d->counters().torques.load();
        refused += d->counters().refused.load();
        late += d->counters().late.load();
      }
      out.drive_messages = drive_messages;
      // Refused: a torque or state of another cycle, NaN, malformed; late: a read that waited
      // for its cycle's state in vain (docs/distribution.md).
      std::fprintf(stderr, "jb run: device %s: %llu drive messages, %llu refused, %llu late\n",
                   a.device.c_str(), static_cast<unsigned long long>(drive_messages),
                   static_cast<unsigned long long>(refused), static_cast<unsigned long long>(late));
    }
  }
}

}  // namespace jb::distributed
