#include "lockstep_devices.hpp"

#include <chrono>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <thread>

#include "jointblocks/distributed/device_outcome.hpp"
#include "jointblocks/distributed/fault_hold.hpp"
#include "jointblocks/distributed/peer_watch.hpp"

namespace jb::scenario {

/// Every device of the system but the simulator's: a `jb run --device` of its own, on the same
/// file and partition, its output into <logs>/<device>.log and its outcome into
/// <logs>/<device>.outcome.json.
Result<bool> spawn_devices(const TrackingTask& task, const rt::System& system,
                           const std::filesystem::path& system_file, const std::string& partition,
                           std::vector<ChildProcess>& children,
                           std::vector<std::string>& child_devices) {
  std::set<std::string> devices;
  for (const auto& [path, b] : system.blocks()) {
    if (!system.runs_here(b)) devices.insert(b->resource()->device()->name());
  }
  std::error_code ec;
  std::filesystem::create_directories(task.distribution.logs, ec);
  const std::string file = std::filesystem::absolute(system_file).string();
  const std::string wait = std::to_string(static_cast<int>(task.distribution.wait_s * 1000)) + "ms";
  for (const std::string& device : devices) {
    std::vector<std::string> argv = {
        task.distribution.jb,
        "--log-level",
        "info",
        "run",
        file,
        "--device",
        device,
        "--partition",
        partition,
        "--domain",
        std::to_string(task.distribution.domain),
        "--wait",
        wait,
        "--outcome",
        (task.distribution.logs / (device + ".outcome.json")).string()};
    if (task.distribution.rt) argv.push_back("--rt");
    auto child = ChildProcess::spawn(argv, task.distribution.logs / (device + ".log"));
    if (!child) return child.error();
    children.push_back(std::move(*child));
    child_devices.push_back(device);
  }
  return true;
}

/// After a distributed run: the other devices stopped (one that saw the failure ends by itself
/// first), and what every device sent and refused, from this one's counters and the others'
/// outcome files. `controlled`: the cycles the controller completed.
DistributedStats stop_and_count(const TrackingTask& task, const rt::System& system,
                                const blocks::DriveLinks& drive_links,
                                std::vector<ChildProcess>& children,
                                const std::vector<std::string>& child_devices,
                                const std::string& failure, long controlled, long cycles) {
  DistributedStats d;
  d.processes = static_cast<int>(children.size()) + 1;
  d.devices = child_devices;
  d.devices.insert(d.devices.begin(), "Sim");
  for (std::size_t i = 0; i < children.size(); ++i) {
    // A device that saw the failure ends by itself; the others are stopped now.
    const auto grace =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(failure.empty() ? 0 : 500);
    while (!children[i].poll() && std::chrono::steady_clock::now() < grace)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const int status = children[i].stop();
    d.ended.push_back(child_devices[i] + ": " + describe_wait_status(status));
  }
  // What this device sent and refused.
  const rt::LinkCounters& own = system.links()->counters();
  std::uint64_t messages = own.sent.load();
  std::uint64_t rejected = own.rejected();
  d.late_events = own.old_cycle.load();
  for (const auto& server : drive_links.servers()) {
    messages += server->counters().states.load();
    rejected += server->counters().refused.load();
  }
  // Each device reported what it sent and refused (its outcome file: JSON, not its log).
  bool counted = true;
  for (const std::string& dev : child_devices) {
    auto o = distributed::read_outcome(task.distribution.logs / (dev + ".outcome.json"));
    if (!o || !o->links) {
      counted = false;  // one that was killed before it could say: the totals are unknown
      continue;
    }
    messages += o->links->sent + o->drive_messages.value_or(0);
    rejected += o->links->refused;
  }
  d.messages_per_cycle = counted && controlled > 0
                             ? static_cast<double>(messages) / static_cast<double>(controlled)
                             : std::numeric_limits<double>::quiet_NaN();
  d.missed_cycles = cycles - controlled;
  if (counted) d.rejected_messages = rejected;
  d.failure = failure;
  return d;
}

/// A distributed run from its start: until the arm has made every step, a device has ended (the
/// watchdog having had its say), or nothing moved for the devices' wait. A device that failed
/// starts the hold; the run ends after it, with `failure` and `failed_cycle` set. Returns the
/// free-running rate, steps per second of wall time from the first step seen to the last.
double watch_lockstep(const TrackingTask& task, const SimulatedArm& arm,
                      const blocks::DriveServer& server, std::vector<ChildProcess>& children,
                      long cycles, std::string& failure, long& failed_cycle) {
  double rate = 0.0;
  // The simulator's resource runs on its thread; every other device in its process. Done
  // when the arm has made every step, or a device has ended, or nothing moves for long.
  long last = -1;
  const auto wait = std::chrono::milliseconds(static_cast<long>(task.distribution.wait_s * 1000));
  auto quiet_since = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> child_ended;
  distributed::FaultHold fault_hold(
      std::chrono::milliseconds(static_cast<long>(task.distribution.watchdog_s * 1000)),
      std::chrono::milliseconds(static_cast<long>(task.distribution.hold_s * 1000)));
  // The free-running rate: steps over the wall time from the first step seen to the last.
  std::optional<std::chrono::steady_clock::time_point> first_step;
  long first_steps = 0;
  for (;;) {
    // The watchdog holds the arm on its own thread; this loop reports and ends: 10 ms apart is
    // soon enough, and leaves the two cores to the cycle (it was 1 ms).
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto now = std::chrono::steady_clock::now();
    // A device failed: the hold is on (the arm keeps stepping); reported and ended as
    // distributed/fault_hold.hpp says, as `jb run --device` does.
    const distributed::FaultHold::Step step = fault_hold.look({&server}, now);
    if (step == distributed::FaultHold::Step::Over) break;
    if (step == distributed::FaultHold::Step::Reported) {
      failure = fault_hold.failure();
      failed_cycle = static_cast<long>(fault_hold.fault()->cycle);
    }
    if (step != distributed::FaultHold::Step::None) continue;
    const long steps = arm.steps();
    if (steps > 0 && !first_step) {
      first_step = now;
      first_steps = steps;
    }
    if (steps != last && first_step && now > *first_step)
      rate = static_cast<double>(steps - first_steps) /
             std::chrono::duration<double>(now - *first_step).count();
    if (steps >= cycles) break;
    if (steps != last) {
      last = steps;
      quiet_since = now;
    }
    // A device that ended: the watchdog has its say first.
    for (auto& ch : children)
      if (!child_ended && ch.poll().has_value()) child_ended = now;
    if ((child_ended && now - *child_ended > std::chrono::milliseconds(500)) ||
        now - quiet_since > wait)
      break;
  }
  return rate;
}

}  // namespace jb::scenario
