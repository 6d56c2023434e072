// Devices as processes, linked by Fast DDS: `jb deploy` (one `jb run --device` per device) on
// real files, with the outcomes a single process gives; two deployments on one host that must
// not see each other.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <future>
#include <map>
#include <regex>
#include <string>

#include "external_data.hpp"

namespace jb {
namespace {

struct CommandResult {
  int code;
  std::string out;
};

CommandResult run(const std::string& args) {
  const std::string cmd = std::string(JB_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// "[TEST_CONDITION_PASSED] App.X passed" lines: condition -> passed.
std::map<std::string, bool> conditions(const std::string& out) {
  std::map<std::string, bool> c;
  const std::regex line(R"(\[TEST_CONDITION_(PASSED|FAILED)\] (\S+) (passed|failed))");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator();
       ++it)
    c[(*it)[2]] = (*it)[1] == "PASSED";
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
    const std::regex sent(R"(device A: (\d+) messages sent)");
    const std::regex received(R"(device B: 0 messages sent, (\d+) received, 0 refused)");
    std::smatch s, g;
    ASSERT_TRUE(std::regex_search(r->out, s, sent)) << r->out;
    ASSERT_TRUE(std::regex_search(r->out, g, received)) << r->out;
    // B got what its own A sent (its last tick may be in flight at stop), never the other's.
    const int n_sent = std::stoi(s[1]), n_received = std::stoi(g[1]);
    EXPECT_GE(n_sent, 10) << r->out;
    EXPECT_LE(n_received, n_sent) << r->out;
    EXPECT_GE(n_received, n_sent - 1) << r->out;
    // And printed its counts in order, each once.
    int expected = 1;
    const std::regex count(R"(\[B\] count (\d+))");
    for (auto it = std::sregex_iterator(r->out.begin(), r->out.end(), count);
         it != std::sregex_iterator(); ++it)
      EXPECT_EQ(std::stoi((*it)[1]), expected++) << r->out;
  }
}

TEST(Processes, ADeviceThatCannotFindItsPeersSaysWhoIsMissing) {
  const std::string file = std::string(JB_TESTS_DIR) + "/data/ticker.sys";
  const CommandResult r = run("run " + file + " --device B --wait 300ms --partition jb-alone");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("device B: no answer from A after 300ms"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace jb
