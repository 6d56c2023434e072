// A joint process killed mid-run (SIGKILL), on the real thing: `jb deploy` of the distributed
// SCARA (six processes linked by Fast DDS, the simulator in lockstep). Each of the 20 kills,
// each joint process in turn at a different moment of the line, must be seen by the
// simulator's watchdog within 20 ms of the kill (both clocks CLOCK_MONOTONIC; once in the 20,
// time the host held the watchdog's own thread, which it reports, is not counted); the simulator
// names the device, holds the arm with finite torques and a finite state; every surviving
// process reports the failed device and ends by itself with jb run's fault code, none by a
// signal; jb deploy exits with its fault code naming the device.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <time.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace jb {
namespace {

constexpr int kExitFault = 5;  // jb run --device and jb deploy: a device failed during the run

long long monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<long long>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

/// When the simulator's device saw its fault (CLOCK_MONOTONIC), or -1.
long long first_fault_ns(const std::string& out) {
  std::stringstream ss(out);
  for (std::string line; std::getline(ss, line);)
    if (line.rfind("[Sim] ", 0) == 0)
      if (const long long d = test::number_after(line, "fault at monotonic "); d > 0) return d;
  return -1;
}

struct KillOutcome {
  int deploy_code = -1;
  long long kill_ns = 0;
  std::string out;
};

/// Deploys the distributed SCARA, kills `victim` `delay` after the simulator has started, and
/// collects everything jb deploy printed.
KillOutcome deploy_and_kill(const std::string& victim, std::chrono::milliseconds delay) {
  KillOutcome r;
  // From the repository's root, as the README says (the file names its model relative to it).
  const std::string cmd = std::string("cd '") + JB_EXAMPLES_DIR + "/..' && exec " + JB_BINARY +
                          " deploy examples/scara_distributed.sys --for 20s --hold 300ms 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  pid_t pid = -1;
  bool killed = false;
  while (std::fgets(buf, sizeof buf, p)) {
    const std::string line = buf;
    r.out += line;
    if (pid < 0 && line.rfind("jb deploy: ", 0) == 0)
      pid = static_cast<pid_t>(test::number_after(line, victim + " pid "));
    if (!killed && pid > 0 && line.find("[Sim] ") == 0 &&
        line.find("every peer is there") != std::string::npos) {
      std::this_thread::sleep_for(delay);
      r.kill_ns = monotonic_ns();
      killed = ::kill(pid, SIGKILL) == 0;
    }
  }
  const int status = pclose(p);
  r.deploy_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(Faults, EveryKilledJointIsSeenWithin20msAndTheRestHoldAndReportIt) {
  const std::vector<std::string> joints = {"Joint1", "Joint2", "Joint3", "Joint4"};
  const std::vector<std::string> devices = {"Sim", "Task", "Joint1", "Joint2", "Joint3", "Joint4"};
  // The line takes 1500 cycles (0.65-0.75 s here free-running at 2 000-2 300 cycles/s): kills
  // spread over its first part, reproducibly, and before its end up to 3 700 cycles/s.
  std::mt19937 rng(61499);
  std::uniform_int_distribution<int> delay_ms(50, 400);
  long long worst_ns = 0;
  // A fault reported before the kill is a false alarm: a process of the healthy run held for
  // over 15 ms. On this shared VM the hypervisor does that now and then (docs/distribution.md
  // measures how often); one such run in the 20 is redone and reported, a second fails.
  int false_alarms = 0;
  bool host_held = false;
  for (int kill = 0; kill < 20; ++kill) {
    const std::string& victim = joints[static_cast<std::size_t>(kill) % joints.size()];
    const auto delay = std::chrono::milliseconds(delay_ms(rng));
    SCOPED_TRACE("kill " + std::to_string(kill + 1) + " of 20: " + victim + " after " +
                 std::to_string(delay.count()) + " ms");
    const KillOutcome r = deploy_and_kill(victim, delay);
    ASSERT_GT(r.kill_ns, 0) << r.out;
    if (const long long d = first_fault_ns(r.out); d > 0 && d < r.kill_ns) {
      ++false_alarms;
      std::printf("false alarm %.1f ms before kill %d (redone):\n%s\n",
                  static_cast<double>(r.kill_ns - d) / 1e6, kill + 1, r.out.c_str());
      ASSERT_LE(false_alarms, 1) << "a second false alarm in 20 runs";
      --kill;
      continue;
    }
    EXPECT_EQ(r.deploy_code, kExitFault) << r.out;
    EXPECT_NE(r.out.find("jb deploy: failed during the run: device " + victim + "\n"),
              std::string::npos)
        << r.out;
    // The watchdog on the cycle numbers, and the heartbeat naming the device.
    long long detected = -1, watchdog_late = 0;
    bool named = false, held = false;
    std::vector<bool> reported(devices.size(), false);
    std::stringstream ss(r.out);
    for (std::string line; std::getline(ss, line);) {
      if (line.rfind("[Sim] ", 0) == 0) {
        if (const long long d = test::number_after(line, "fault at monotonic "); d > 0) {
          detected = d;
          watchdog_late = std::max(0LL, test::number_after(line, "the watchdog woke "));
        }
        named = named || (line.find("error: device Sim: cycle ") != std::string::npos &&
                          line.find("device " + victim + " stopped beating") != std::string::npos);
        held = held || (line.find("held drive 'arm'") != std::string::npos &&
                        line.find("state and torques finite") != std::string::npos);
      }
      for (std::size_t d = 0; d < devices.size(); ++d) {
        if (devices[d] == "Sim" || devices[d] == victim) continue;
        if (line.rfind("[" + devices[d] + "] ", 0) == 0 &&
            line.find("device " + victim + " failed") != std::string::npos)
          reported[d] = true;
      }
    }
    ASSERT_GT(detected, 0) << r.out;
    const long long after = detected - r.kill_ns;
    EXPECT_GT(after, 0) << r.out;
    if (after > 20'000'000 && after - watchdog_late <= 20'000'000 && !host_held) {
      // The host held the simulator's process (its watchdog woke that much late: steal time on
      // this VM) just then: what the watchdog saw when it ran was in time. Once in the 20,
      // reported; a second is a failure.
      host_held = true;
      std::printf("kill %d: detected %.1f ms after it, the watchdog held %.1f ms by the host\n",
                  kill + 1, static_cast<double>(after) / 1e6,
                  static_cast<double>(watchdog_late) / 1e6);
    } else {
      EXPECT_LE(after, 20'000'000) << r.out;
      worst_ns = std::max(worst_ns, after);
    }
    EXPECT_TRUE(named) << r.out;
    EXPECT_TRUE(held) << r.out;
    // How each process ended: the victim by the kill, every other by itself with the fault code.
    for (std::size_t d = 0; d < devices.size(); ++d) {
      const std::string expected =
          devices[d] == victim ? " killed by Killed;" : " exit " + std::to_string(kExitFault) + ";";
      EXPECT_NE(r.out.find(" " + devices[d] + expected), std::string::npos) << devices[d] << "\n"
                                                                            << r.out;
      if (devices[d] != "Sim" && devices[d] != victim) {
        EXPECT_TRUE(reported[d]) << devices[d] << " did not report " << victim << "\n" << r.out;
      }
    }
  }
  std::printf("worst detection: %.2f ms after the kill; %d false alarm(s) before a kill\n",
              static_cast<double>(worst_ns) / 1e6, false_alarms);
}

/// The pid of the child of `parent` whose command line holds "--device" then `device`, or -1.
pid_t device_child(pid_t parent, const std::string& device) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::ifstream cmd(e.path() / "cmdline");
    std::string args((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (args.find(std::string("--device") + '\0' + device + '\0') != std::string::npos)
      return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

// `jb demo scara --distributed` watches its own devices (scenario/lockstep_devices.cpp), with the
// same fault policy as `jb run --device` (distributed/fault_hold.hpp): a joint killed mid-run ends
// the demo with the fault code, the report names the device, and the arm was held.
TEST(Faults, AJointKilledUnderJbDemoDistributedIsReportedAndTheArmHeld) {
  test::ScratchDir dir("jb_fault_demo");
  const std::string out_dir = (dir.path / "run").string();
  const std::string log = (dir.path / "demo.log").string();
  const pid_t demo = fork();
  if (demo == 0) {
    freopen(log.c_str(), "w", stdout);
    dup2(fileno(stdout), STDERR_FILENO);
    execl(JB_BINARY, JB_BINARY, "demo", "scara", "--distributed", "--duration", "20", "--no-plots",
          "--no-compare", "--out", out_dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(demo, 0);
  pid_t victim = -1;
  for (int i = 0; i < 200 && victim < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    victim = device_child(demo, "Joint2");
  }
  ASSERT_GT(victim, 0) << "no Joint2 process under the demo";
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the start, then cycles
  kill(victim, SIGKILL);
  int status = 0;
  for (int i = 0; i < 600 && waitpid(demo, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (waitpid(demo, &status, WNOHANG) == 0) {
    kill(demo, SIGKILL);
    waitpid(demo, &status, 0);
    FAIL() << "jb demo did not end within 60 s of the kill";
  }
  std::ifstream in(log);
  const std::string printed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status)) << printed;
  EXPECT_EQ(WEXITSTATUS(status), kExitFault) << printed;
  EXPECT_NE(printed.find("jb demo: a device failed: "), std::string::npos) << printed;
  EXPECT_NE(printed.find("device Joint2 stopped beating"), std::string::npos) << printed;
  EXPECT_NE(printed.find("Joint2: killed by Killed"), std::string::npos) << printed;
  // summary.json: the failure, and the held arm's last state, every value a number (a value
  // that was not finite would be written null).
  std::ifstream summary(dir.path / "run" / "summary.json");
  const auto j = nlohmann::json::parse(summary, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << printed;
  const auto failure = j["distributed"]["failure"];
  ASSERT_TRUE(failure.is_string()) << j.dump(1);
  EXPECT_NE(failure.get<std::string>().find("device Joint2 stopped beating"), std::string::npos)
      << failure;
  ASSERT_EQ(j["final_q"].size(), 4u) << j.dump(1);
  for (const auto& q : j["final_q"]) EXPECT_TRUE(q.is_number()) << j["final_q"];
  // When, in the arm's time: within the line (20 s and the settling), where the 3D view marks
  // it.
  const auto at = j["distributed"]["failed_at_s"];
  ASSERT_TRUE(at.is_number()) << j["distributed"].dump(1);
  EXPECT_GT(at.get<double>(), 0.0);
  EXPECT_LT(at.get<double>(), 20.5);
}

}  // namespace
}  // namespace jb
