#include "jointblocks/distributed/device_supervisor.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "jointblocks/common/exit_codes.hpp"

namespace jb::distributed {

Result<SupervisedDevice> SupervisedDevice::spawn(const std::string& device,
                                                 const std::vector<std::string>& argv) {
  auto process = ChildProcess::spawn_piped(argv);
  if (!process) return process.error();
  return SupervisedDevice{device, std::move(*process), {}, true, 0, "starting"};
}

void SupervisedDevice::drain() {
  process.read_output(partial);
  for (auto nl = partial.find('\n'); nl != std::string::npos; nl = partial.find('\n')) {
    const std::string line = partial.substr(0, nl);
    partial.erase(0, nl + 1);
    std::printf("[%s] %s\n", device.c_str(), line.c_str());
    if (line.find("every peer is there") != std::string::npos) state = "running";
  }
  std::fflush(stdout);
}

Supervision supervise(std::vector<SupervisedDevice>& children, const std::string& name,
                      const std::atomic<int>& signal) {
  // Supervise: print, reap; once one has ended, the others get a moment to end on their own
  // (each runs to its own STEST_END or --for), then they are stopped.
  Supervision out;
  std::string& failed = out.failed;
  std::string& not_started = out.not_started;
  bool& tests_failed = out.tests_failed;
  // A device that died during the run (a signal not sent by us) or one that saw a peer fail
  // (jb run's exit 5): a fault; the others get the time to see it and hold before they stop.
  bool& fault = out.fault;
  std::optional<std::chrono::steady_clock::time_point> stop_at;
  bool stopping = false;
  for (;;) {
    std::vector<pollfd> fds;
    for (auto& c : children)
      if (c.process.output() >= 0) fds.push_back({c.process.output(), POLLIN, 0});
    if (!fds.empty()) poll(fds.data(), fds.size(), 50);
    for (auto& c : children) {
      c.drain();
      if (!c.running) continue;
      if (const auto ended = c.process.poll()) {
        const int status = *ended;
        c.running = false;
        c.status = status;
        c.drain();
        const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        const bool test_failure = WIFEXITED(status) && WEXITSTATUS(status) == 1;
        const bool saw_fault = WIFEXITED(status) && WEXITSTATUS(status) == kExitPeerFailed;
        const bool died = WIFSIGNALED(status) && !stopping;
        tests_failed = tests_failed || test_failure;
        if (WIFEXITED(status) && WEXITSTATUS(status) == kExitStartFailed && not_started.empty())
          not_started = c.device;
        const auto now = std::chrono::steady_clock::now();
        if (saw_fault || died) {
          if (!fault) stop_at = now + std::chrono::seconds(3);  // the simulator holds, then ends
          fault = true;
        }
        if (!ok && !test_failure && !saw_fault && failed.empty() && !stopping) {
          failed = c.device;
          std::printf("%s: device %s failed (%s)%s\n", name.c_str(), c.device.c_str(),
                      describe_wait_status(status).c_str(),
                      died ? "; the others hold and stop" : "; stopping the others");
          if (!died) stop_at = now;
        } else if (saw_fault && !stopping) {
          std::printf("%s: device %s saw a device fail and stopped (see its log)\n", name.c_str(),
                      c.device.c_str());
        }
        if (!stop_at) stop_at = now + std::chrono::seconds(3);
      }
    }
    const bool all_done = std::none_of(children.begin(), children.end(),
                                       [](const SupervisedDevice& c) { return c.running; });
    if (all_done) break;
    if (!stopping &&
        (signal.load() != 0 || (stop_at && std::chrono::steady_clock::now() >= *stop_at))) {
      stopping = true;
      for (auto& c : children)
        if (c.running) c.process.signal(SIGTERM);
      stop_at = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    } else if (stopping && std::chrono::steady_clock::now() >= *stop_at) {
      for (auto& c : children)
        if (c.running) c.process.signal(SIGKILL);
    }
  }
  return out;
}

}  // namespace jb::distributed
