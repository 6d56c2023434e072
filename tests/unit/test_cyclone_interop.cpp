// DDS of another vendor: a program built on Eclipse Cyclone DDS (tests/interop/cyclone_peer.c,
// its types compiled by Cyclone's idlc from the IDL beside it, not by this project) reads the
// distributed SCARA's joint states as a ROS 2 tool on rmw_cyclonedds would, and drives a device
// of a system over the PUBLISH/SUBSCRIBE bus. Expected values come from the run's own summary
// (the arm's final q, as doubles) and from arithmetic (2.5 + 0.25).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "jointblocks/common/child_process.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::ScratchDir;
using test::shell;

using test::read_file;

/// The rest of the first line of `text` that starts with `key` and a space ("" if none).
std::string field(const std::string& text, const std::string& key) {
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);)
    if (l.rfind(key + " ", 0) == 0) return l.substr(key.size() + 1);
  return "";
}

/// Waits until the program's log says its reader exists (so that it is there before jb is).
bool wait_for_reader(const fs::path& log) {
  for (int i = 0; i < 500; ++i) {
    if (read_file(log).find("cyclone_peer: reading") != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// A Cyclone DDS reader of `topic`, started before the run it watches.
struct CycloneReader {
  fs::path log;
  std::optional<ChildProcess> process;
  CycloneReader(const fs::path& dir, const std::string& name, int domain, const std::string& topic)
      : log(dir / (name + ".log")) {
    auto p =
        ChildProcess::spawn({CYCLONE_PEER, "joint-states", std::to_string(domain), topic}, log);
    if (p) process.emplace(std::move(*p));
  }
  /// Stops it (it prints what it read on SIGTERM) and returns its output.
  std::string finish() {
    if (process) process->stop(5000);
    return read_file(log);
  }
};

/// The summary's final q as the reader prints positions: %.17g, space-separated.
std::string final_q(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("final_q")) return "(no final_q in summary.json)";
  std::string out;
  char buf[40];
  for (const auto& v : j["final_q"]) {
    std::snprintf(buf, sizeof buf, "%s%.17g", out.empty() ? "" : " ", v.get<double>());
    out += buf;
  }
  return out;
}

/// The distributed demo to `to`. Its watchdog is not what these tests check (test_faults does):
/// 2 s, since two demos at once are twelve processes on this machine's two cores, where a cycle
/// was once held 200 ms (CI) with every device alive.
std::string demo(const fs::path& out, int domain, const std::string& ns, const std::string& to) {
  return std::string(JB_BINARY) +
         " demo scara --distributed --no-plots --no-compare --watchdog 2s --domain " +
         std::to_string(domain) + " --ros-namespace " + ns +
         " --from=0.738,0.307,0.160 --to=" + to + " --out '" + out.string() + "'";
}

// 1500 cycles, a joint state every 10th and the last: 151. The feed's writer is reliable and
// keeps the last 10 (a ROS 2 publisher's default), so a reader more than 100 ms behind (a loaded
// host: CI runs this beside other builds) loses the oldest; never the last, which the feed waits
// to see acknowledged. Measured on an idle machine: 151 of 151. The bound below is that of the
// Fast DDS reader's test (test_ros2_joint_states).
constexpr int kSamples = 151;
constexpr int kAtLeast = 100;

TEST(CycloneInterop, ACycloneReaderSeesTheDistributedDemoToItsFinalStateBitForBit) {
  ScratchDir dir("jb_cyclone_demo");
  const int domain = 150 + getpid() % 80;  // nothing else of this machine on it
  CycloneReader reader(dir.path, "reader", domain, "rt/cyclone_arm/joint_states");
  ASSERT_TRUE(reader.process) << "cannot start " << CYCLONE_PEER;
  ASSERT_TRUE(wait_for_reader(reader.log)) << read_file(reader.log);
  const CommandResult run =
      shell(demo(dir.path / "run", domain, "cyclone_arm", "-0.338,-0.728,0.16"));
  const std::string got = reader.finish();
  ASSERT_EQ(run.code, 0) << run.out;

  const int samples = std::atoi(field(got, "samples").c_str());
  // Printed, so that docs/distribution.md's count is reproduced by running this test.
  std::printf("Cyclone DDS read %d of %d joint-state samples\n", samples, kSamples);
  EXPECT_GE(samples, kAtLeast) << got;
  EXPECT_LE(samples, kSamples) << got;
  // The SCARA's URDF names its joints q1..q4 (examples/robots/scara.urdf).
  EXPECT_EQ(field(got, "names"), "q1 q2 q3 q4") << got;
  EXPECT_EQ(field(got, "last"), final_q(dir.path / "run")) << got;
}

TEST(CycloneInterop, TwoRunsOnOneDomainWithTwoNamespacesNeverMix) {
  ScratchDir dir("jb_cyclone_two");
  const int domain = 150 + (getpid() + 40) % 80;
  CycloneReader a(dir.path, "a", domain, "rt/arm_a/joint_states");
  CycloneReader b(dir.path, "b", domain, "rt/arm_b/joint_states");
  CycloneReader global(dir.path, "global", domain, "rt/joint_states");
  ASSERT_TRUE(a.process && b.process && global.process);
  ASSERT_TRUE(wait_for_reader(a.log) && wait_for_reader(b.log) && wait_for_reader(global.log));
  // At once, to two ends of the line: two final states that differ.
  CommandResult run_b{};
  std::thread other(
      [&] { run_b = shell(demo(dir.path / "run_b", domain, "arm_b", "-0.300,-0.700,0.16")); });
  const CommandResult run_a =
      shell(demo(dir.path / "run_a", domain, "arm_a", "-0.338,-0.728,0.16"));
  other.join();
  const std::string got_a = a.finish(), got_b = b.finish(), got_global = global.finish();
  ASSERT_EQ(run_a.code, 0) << run_a.out;
  ASSERT_EQ(run_b.code, 0) << run_b.out;
  const std::string qa = final_q(dir.path / "run_a"), qb = final_q(dir.path / "run_b");
  ASSERT_NE(qa, qb);
  EXPECT_EQ(field(got_a, "last"), qa) << got_a;
  EXPECT_EQ(field(got_b, "last"), qb) << got_b;
  // Neither saw the other's samples (two runs' worth would be up to 302), and nothing was
  // published on the global /joint_states.
  EXPECT_LE(std::atoi(field(got_a, "samples").c_str()), kSamples) << got_a;
  EXPECT_LE(std::atoi(field(got_b, "samples").c_str()), kSamples) << got_b;
  EXPECT_EQ(field(got_global, "samples"), "0") << got_global;
}

TEST(CycloneInterop, ACycloneProgramAndAJbDeviceTalkOverThePublishSubscribeBus) {
  ScratchDir dir("jb_cyclone_echo");
  const int domain = 150 + (getpid() + 20) % 80;
  const std::string partition = "jb-cyclone-" + std::to_string(getpid());
  auto device = ChildProcess::spawn(
      {JB_BINARY, "run", std::string(JB_TESTS_DIR) + "/data/cyclone_echo.sys", "--device", "Echo",
       "--domain", std::to_string(domain), "--partition", partition, "--for", "90s"},
      dir.path / "device.log");
  ASSERT_TRUE(device) << device.error().message;
  // The system is named after its file: its topics are jb/cyclone_echo/pub/<ID>.
  const CommandResult peer = shell(std::string(CYCLONE_PEER) + " echo " + std::to_string(domain) +
                                   " " + partition + " cyclone_echo 2.5");
  const int status = device->stop(5000);
  EXPECT_EQ(peer.code, 0) << peer.out << read_file(dir.path / "device.log");
  // SUBSCRIBE_1 read Cyclone's LREAL, F_ADD added 0.25, PUBLISH_1's message reached Cyclone.
  EXPECT_EQ(field(peer.out, "answer"), "2.75") << peer.out;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << describe_wait_status(status) << read_file(dir.path / "device.log");
}

}  // namespace
}  // namespace jb
