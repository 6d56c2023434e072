// Devices as processes, linked by Fast DDS: `jb deploy` (one `jb run --device` per device) on
// real files, with the outcomes a single process gives; two deployments on one host that must
// not see each other.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "external_data.hpp"
#include "jointblocks/common/child_process.hpp"

namespace jb {
namespace {

using test::CommandResult;

/// `jb ARGS` through the shell, its stdout and stderr together.
CommandResult run(const std::string& args) {
  return test::shell(std::string(JB_BINARY) + " " + args);
}

// (No std::regex here: GCC 12's libstdc++ regex trips -Wmaybe-uninitialized under ASan.)

std::vector<std::string> lines_of(const std::string& out) {
  std::vector<std::string> v;
  std::stringstream ss(out);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

/// The number that follows `prefix` in the first line that has it, which must be followed by
/// `suffix` (-1 if there is none).
long long number_after(const std::string& out, const std::string& prefix,
                       const std::string& suffix = "") {
  for (const std::string& l : lines_of(out)) {
    const auto at = l.find(prefix);
    if (at == std::string::npos) continue;
    std::size_t end = at + prefix.size();
    while (end < l.size() && std::isdigit(static_cast<unsigned char>(l[end]))) ++end;
    if (end == at + prefix.size() || l.compare(end, suffix.size(), suffix) != 0) continue;
    return std::stoll(l.substr(at + prefix.size(), end - at - prefix.size()));
  }
  return -1;
}

/// "[TEST_CONDITION_PASSED] App.X passed" lines: condition -> passed.
std::map<std::string, bool> conditions(const std::string& out) {
  std::map<std::string, bool> c;
  for (const std::string& l : lines_of(out)) {
    const auto at = l.find("[TEST_CONDITION_");
    if (at == std::string::npos) continue;
    std::stringstream ss(l.substr(at));
    std::string tag, name, word;
    ss >> tag >> name >> word;
    if (tag != "[TEST_CONDITION_PASSED]" && tag != "[TEST_CONDITION_FAILED]") continue;
    if (word != "passed" && word != "failed") continue;
    c[name] = tag == "[TEST_CONDITION_PASSED]";
  }
  return c;
}

TEST(Processes, ForteMultiDeviceTestsPassWithEachDeviceInItsOwnProcess) {
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/SystemTests.sys");
  const std::string file = test::external("iec61499/SystemTests/SystemTests.sys");
  for (const char* app : {"MultiDevice", "simpleCommunicationTest"}) {
    const CommandResult one = run("run " + file + " --app " + app + " --for 20s");
    const CommandResult many = run("deploy " + file + " --app " + app + " --for 20s");
    EXPECT_EQ(many.code, 0) << many.out;
    const auto expected = conditions(one.out);
    EXPECT_FALSE(expected.empty()) << one.out;
    EXPECT_EQ(conditions(many.out), expected) << many.out;
    // Each device ran in a process of its own.
    EXPECT_NE(
        many.out.find("jb deploy: " + std::string(app == std::string("MultiDevice") ? "3" : "2") +
                      " devices"),
        std::string::npos)
        << many.out;
  }
}

TEST(Processes, TwoDeploymentsOnOneHostNeverSeeEachOther) {
  const std::string file = std::string(JB_TESTS_DIR) + "/data/ticker.sys";
  auto a = std::async(std::launch::async, [&] { return run("deploy " + file + " --for 1500ms"); });
  auto b = std::async(std::launch::async, [&] { return run("deploy " + file + " --for 1500ms"); });
  const CommandResult ra = a.get(), rb = b.get();
  for (const CommandResult* r : {&ra, &rb}) {
    ASSERT_EQ(r->code, 0) << r->out;
    const long long n_sent = number_after(r->out, "device A: ", " messages sent");
    const long long n_received =
        number_after(r->out, "device B: 0 messages sent, ", " received, 0 refused");
    ASSERT_GE(n_sent, 0) << r->out;
    ASSERT_GE(n_received, 0) << r->out;
    // B got what its own A sent (its last tick may be in flight at stop), never the other's.
    EXPECT_GE(n_sent, 10) << r->out;
    EXPECT_LE(n_received, n_sent) << r->out;
    EXPECT_GE(n_received, n_sent - 1) << r->out;
    // And printed its counts in order, each once.
    int expected = 1;
    for (const std::string& l : lines_of(r->out))
      if (l.rfind("[B] count ", 0) == 0) {
        EXPECT_EQ(l, "[B] count " + std::to_string(expected++));
      }
  }
}

std::vector<std::vector<std::string>> read_csv(const std::string& file,
                                               std::vector<std::string>& header) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (first) {
      header = cells;
      first = false;
    } else {
      rows.push_back(cells);
    }
  }
  return rows;
}

TEST(Processes, TheDistributedScaraComputesWhatOneProcessComputesBitForBit) {
  // The paper's task in one process, then with every joint module, the planner and the
  // simulator in processes of their own, linked by Fast DDS in lockstep: every recorded value
  // of every cycle (time, q, qd, the joints' desired rates, torques, flange, waypoint, damping,
  // distance from the line) is the same text of the same double: the joint processes report
  // their desired rates and damping with their torques.
  const auto dir = std::filesystem::temp_directory_path() / "jb_processes_scara";
  std::filesystem::remove_all(dir);
  const CommandResult one =
      run("demo scara --no-plots --no-compare --out " + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.out;
  const CommandResult many =
      // The watchdog is not what this checks (test_faults does): a wide one, so that a vCPU the
      // hypervisor holds for 15 ms does not end the comparison.
      run("demo scara --distributed --watchdog 200ms --no-plots --no-compare --out " +
          (dir / "many").string());
  ASSERT_EQ(many.code, 0) << many.out;
  std::vector<std::string> h1, h2;
  const auto a = read_csv((dir / "one" / "trace.csv").string(), h1);
  const auto b = read_csv((dir / "many" / "trace.csv").string(), h2);
  ASSERT_EQ(h1, h2);
  ASSERT_EQ(a.size(), 1500u);
  ASSERT_EQ(b.size(), a.size());
  int compared = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (std::size_t c = 0; c < h1.size(); ++c) {
      ASSERT_EQ(a[k][c], b[k][c]) << "cycle " << k << ", column " << h1[c];
      ++compared;
    }
  }
  // t; q, qd, qd_des, tau of 4 joints; flange and waypoint; damping of 4; deviation, damped
  EXPECT_EQ(compared, 1500 * (1 + 4 * 4 + 6 + 4 + 2));
  const nlohmann::json summary =
      nlohmann::json::parse(std::ifstream(dir / "many" / "summary.json"));
  const nlohmann::json alone = nlohmann::json::parse(std::ifstream(dir / "one" / "summary.json"));
  // What the joints recorded makes the same figures: joint 1 damped in about half the cycles.
  EXPECT_EQ(summary["damped_fraction"], alone["damped_fraction"]);
  EXPECT_GT(alone["damped_fraction"][0].get<double>(), 0.4);
  EXPECT_EQ(summary["max_path_deviation_undamped_mm"], alone["max_path_deviation_undamped_mm"]);
  EXPECT_EQ(summary["safety"], alone["safety"]);
  EXPECT_EQ(summary["distributed"]["processes"], 6);
  EXPECT_EQ(summary["distributed"]["missed_cycles"], 0);
  EXPECT_EQ(summary["distributed"]["rejected_messages"], 0);
  // FOLDED on n = 4 joints: 3(n - 1) neighbour messages (backward; forward with the dynamics'
  // forward step riding on it, one message; the dynamics' backward step), CYCLE, the pose
  // request and its answer, LAST_LINK's residual, the state and n torques: 18 (and what the
  // INIT chain sent once, spread over the cycles).
  EXPECT_GE(summary["distributed"]["messages_per_cycle"].get<double>(), 18.0);
  EXPECT_LT(summary["distributed"]["messages_per_cycle"].get<double>(), 18.1);
  EXPECT_EQ(summary["distributed"]["late_events"], 0);  // TORQUE_SET rides on the drive
}

TEST(Processes, ADeviceThatCannotFindItsPeersSaysWhoIsMissing) {
  const std::string file = std::string(JB_TESTS_DIR) + "/data/ticker.sys";
  const CommandResult r = run("run " + file + " --device B --wait 300ms --partition jb-alone");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("device B: no answer from A after 300ms"), std::string::npos) << r.out;
}

// SIGTERM while the device waits for its peers ends the wait at once, with a line that says so
// (not "no answer after 30s"), and the exit code of a run that did not start for want of peers.
TEST(Processes, ASignalDuringTheStartBarrierEndsTheWaitAndSaysSo) {
  const std::string file = std::string(JB_TESTS_DIR) + "/data/ticker.sys";
  auto p = ChildProcess::spawn_piped(
      {JB_BINARY, "run", file, "--device", "B", "--wait", "30s", "--partition", "jb-signalled"});
  ASSERT_TRUE(p) << p.error().message;
  // Sent once the process catches SIGTERM (/proc's SigCgt), so the default action cannot race.
  const auto caught = [pid = p->pid()] {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigCgt:", 0) == 0)
        return (std::stoull(line.substr(7), nullptr, 16) >> (SIGTERM - 1) & 1) != 0;
    return false;
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!caught() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(caught());
  const auto sent = std::chrono::steady_clock::now();
  p->signal(SIGTERM);
  std::optional<int> status;
  std::string out;
  while (!(status = p->poll()) &&
         std::chrono::steady_clock::now() - sent < std::chrono::seconds(10)) {
    p->read_output(out);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  p->read_output(out);
  ASSERT_TRUE(status) << out;
  EXPECT_LT(std::chrono::steady_clock::now() - sent, std::chrono::seconds(5));
  ASSERT_TRUE(WIFEXITED(*status)) << out;
  EXPECT_EQ(WEXITSTATUS(*status), 3) << out;
  EXPECT_NE(out.find("device B: stopped (a signal) before every peer was there"), std::string::npos)
      << out;
}

// jb deploy passes jb run's options on: a system whose types are on a path of the user's runs
// only when each device is given it (--types; the 4diac IDE's E_TRAIN here).
TEST(Processes, DeployPassesTheTypePathOnToEveryDevice) {
  JB_REQUIRE_EXTERNAL("iec61499/E_TRAIN.fbt");
  const std::string file = std::string(JB_TESTS_DIR) + "/data/train.sys";
  const CommandResult without = run("deploy " + file + " --for 300ms");
  EXPECT_EQ(without.code, 4) << without.out;  // a device that failed to start
  EXPECT_NE(without.out.find("E_TRAIN"), std::string::npos) << without.out;
  const CommandResult with =
      run("deploy " + file + " --for 300ms --types " + test::external("iec61499"));
  EXPECT_EQ(with.code, 0) << with.out;
  EXPECT_NE(with.out.find("jb deploy: 1 device ("), std::string::npos) << with.out;
}

// A device whose INIT fails (its model does not load) ends the deployment with exit code 4, the
// failed device named and its reason among its lines; the others stop.
TEST(Processes, ADeviceThatCannotStartFailsTheDeploymentNamingItsBlock) {
  std::string text;
  {
    std::ifstream in(std::string(JB_EXAMPLES_DIR) + "/scara_distributed.sys");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::string key = "robots/scara.urdf";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "robots/no_such_arm.urdf");
  const auto file = std::filesystem::temp_directory_path() / "jb_processes_bad_model.sys";
  std::ofstream(file) << text;
  const CommandResult r = run("deploy " + file.string() + " --for 20s");
  std::filesystem::remove(file);
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("[Sim] jb run: device Sim: INIT failed: ScaraDistributed.SIM: MODEL: "),
            std::string::npos)
      << r.out;
  // Read from the device's outcome (JSON), not its log.
  EXPECT_NE(r.out.find("jb deploy: failed to start: device Sim (INIT failed: ScaraDistributed.SIM: "
                       "MODEL: "),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace jb
