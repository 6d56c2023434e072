// The distributed SCARA drawn as a 4diac user draws it (examples/scara_fbdk.sys): no connection
// crosses a device; its links are PUBLISH/SUBSCRIBE blocks over FORTE's IP layer
// (fbdk[].ip[127.0.0.1:PORT], unicast UDP) and its adapters leave a device through bridge
// blocks. Deployed one process per device it must end where the in-process run of the same
// application (examples/scara_line.sys) ends, to the last bit; so must the file run in one
// process, its links still over UDP. A joint killed mid-run must be reported and the arm held,
// though fbdk links carry no beats and no cycle numbers: the devices' presence does.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "command.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;

constexpr int kExitFault = 5;  // jb deploy: a device failed during the run

/// `jb ARGS` from the repository's root, as the README runs it, stdout and stderr together.
test::CommandResult jb(const std::string& args) {
  return test::shell(std::string("cd '") + JB_EXAMPLES_DIR + "/..' && " + JB_BINARY + " " + args);
}

/// The text after `prefix` to the end of the first line that has it ("" if none).
std::string rest_of_line(const std::string& out, const std::string& prefix) {
  const auto at = out.find(prefix);
  if (at == std::string::npos) return {};
  const auto end = out.find('\n', at);
  return out.substr(at + prefix.size(), end == std::string::npos ? end : end - at - prefix.size());
}

/// How often `what` occurs in `text`.
int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The final q of the in-process run of the same application, each value to the last bit.
const std::string& q_in_one_process() {
  static const std::string q = [] {
    const test::CommandResult one = jb("run examples/scara_line.sys --for 60s 2>&1");
    EXPECT_EQ(one.code, 0) << one.out;
    return rest_of_line(one.out, "jb run: drive 'arm' made 1500 steps; q =");
  }();
  return q;
}

TEST(ScaraFbdk, TheFileHasNoConnectionBetweenDevices) {
  // jb check lists what a distributed run would carry between its processes: nothing.
  const test::CommandResult r = jb("check examples/scara_fbdk.sys 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(" in 6 resources)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("carried between devices"), std::string::npos) << r.out;
}

TEST(ScaraFbdk, DeployedOverFortesIpLayerItEndsWhereOneProcessEndsBitForBit) {
  const std::string& expected = q_in_one_process();
  ASSERT_FALSE(expected.empty());
  const test::CommandResult r = jb("deploy examples/scara_fbdk.sys --for 60s 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("jb deploy: 6 devices"), std::string::npos) << r.out;
  EXPECT_EQ(rest_of_line(r.out, "[Sim] jb run: device Sim: drive 'arm' made 1500 steps; q ="),
            expected)
      << r.out;
  // Every joint's torque of every cycle was taken: none refused as of another cycle.
  EXPECT_NE(r.out.find("device Sim: drive 'arm' cycle median "), std::string::npos) << r.out;
  EXPECT_EQ(count(r.out, " refused"), count(r.out, " 0 refused")) << r.out;
  EXPECT_EQ(count(r.out, " drive messages, 0 refused, 0 late\n"), 6) << r.out;
}

TEST(ScaraFbdk, InOneProcessItsUdpLinksGiveTheSameRun) {
  const std::string& expected = q_in_one_process();
  ASSERT_FALSE(expected.empty());
  const test::CommandResult r = jb("run examples/scara_fbdk.sys --for 60s 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(rest_of_line(r.out, "jb run: drive 'arm' made 1500 steps; q ="), expected) << r.out;
}

/// examples/scara_fbdk.sys in `dir` with `from` replaced by `to` (once), its model where the file
/// says, beside it; false if `from` is not in the file.
bool write_changed_copy(const fs::path& dir, const std::string& from, const std::string& to) {
  std::ifstream in(std::string(JB_EXAMPLES_DIR) + "/scara_fbdk.sys");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  if (at == std::string::npos) return false;
  s.replace(at, from.size(), to);
  std::ofstream(dir / "scara_fbdk.sys") << s;
  fs::create_directory_symlink(fs::path(JB_EXAMPLES_DIR) / "robots", dir / "robots");
  return true;
}

TEST(ScaraFbdk, ALostMessageStallsTheLockstepAndTheWatchdogHoldsTheArm) {
  // FIRST_LINK's pose request goes to a port nobody listens on: lost, as a dropped datagram is.
  // No link counts it; the cycle stalls with every device beating: a stuck device, held.
  test::ScratchDir dir("jb_fbdk_scara_lost");
  // (The first block with that ID in the file is the PUBLISH, on Joint1.)
  const std::string id = "<Parameter Name=\"ID\" Value=\"fbdk[].ip[127.0.0.1:";
  ASSERT_TRUE(write_changed_copy(dir.path, id + "61509]\"/>", id + "61599]\"/>"));
  const test::CommandResult r =
      test::shell(std::string(JB_BINARY) + " deploy '" + (dir.path / "scara_fbdk.sys").string() +
                  "' --for 30s --hold 300ms 2>&1");
  EXPECT_EQ(r.code, kExitFault) << r.out;
  EXPECT_NE(r.out.find("error: device Sim: cycle 1 did not complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no device stopped beating (one is stuck)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("state and torques finite"), std::string::npos) << r.out;
}

TEST(ScaraFbdk, AJointKilledMidRunIsReportedAndTheArmHeld) {
  // The file with a line of 20 000 cycles, so that the kill surely falls inside it.
  test::ScratchDir dir("jb_fbdk_scara_kill");
  ASSERT_TRUE(write_changed_copy(dir.path, "<Parameter Name=\"CYCLES\" Value=\"1500\"/>",
                                 "<Parameter Name=\"CYCLES\" Value=\"20000\"/>"));
  const std::string cmd = std::string(JB_BINARY) + " deploy '" +
                          (dir.path / "scara_fbdk.sys").string() + "' --for 30s --hold 300ms 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  pid_t victim = -1;
  bool killed = false;
  while (std::fgets(buf, sizeof buf, p)) {
    const std::string line = buf;
    out += line;
    if (victim < 0 && line.rfind("jb deploy: ", 0) == 0)
      victim = static_cast<pid_t>(test::number_after(line, "Joint2 pid "));
    // The simulator starts its INIT half a second after every peer is there (BOUND): by 1.2 s
    // the arm has been cycling for a while.
    if (!killed && victim > 0 && line.rfind("[Sim] ", 0) == 0 &&
        line.find("every peer is there") != std::string::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1200));
      killed = ::kill(victim, SIGKILL) == 0;
    }
  }
  const int status = pclose(p);
  ASSERT_TRUE(killed) << out;
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), kExitFault) << out;
  EXPECT_NE(out.find("jb deploy: failed during the run: device Joint2\n"), std::string::npos)
      << out;
  // The simulator's watchdog saw the cycle stall and the presence named the device.
  EXPECT_NE(out.find("device Joint2 stopped beating"), std::string::npos) << out;
  EXPECT_NE(out.find("held drive 'arm'"), std::string::npos) << out;
  EXPECT_NE(out.find("state and torques finite"), std::string::npos) << out;
}

}  // namespace
}  // namespace jb
