// `jb serve` as the 4diac IDE meets it: a device on a TCP port that takes FORTE's management
// requests. FORTE's own boot files, sent request by request over TCP, run and pass their
// TEST_CONDITIONs (hard_pass_example on one device; MultiDevice on three `jb serve` processes
// whose PUBLISH/SUBSCRIBE meet on Fast DDS); two connections are served at once, and a broken
// frame closes only its own connection.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "command.hpp"
#include "external_data.hpp"
#include "jointblocks/common/child_process.hpp"
#include "management_client.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;
const std::string kJb = JB_BINARY;

/// The wait status once it ends, within `limit` (nullopt: it did not, and was stopped).
std::optional<int> wait_end(ChildProcess& p, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (auto s = p.poll()) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  p.stop();
  return std::nullopt;
}

ChildProcess serve(const std::vector<std::string>& extra, const fs::path& log) {
  std::vector<std::string> argv = {kJb, "serve"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto p = ChildProcess::spawn(argv, log);
  EXPECT_TRUE(p) << p.error().message;
  return std::move(*p);
}

bool all_ok(const std::vector<std::string>& responses) {
  for (const auto& r : responses) {
    if (r.find("Reason") != std::string::npos || r.find("<Response") != 0) return false;
  }
  return !responses.empty();
}

TEST(Serve, FortesHardPassBootFileSentOverTcpPasses) {
  JB_REQUIRE_EXTERNAL("iec61499/hard_pass_example.fboot");
  test::ScratchDir dir("jb_serve_pass");
  const int port = test::free_port();
  ChildProcess p = serve({"--local-bus", "--port", std::to_string(port)}, dir.path / "serve.log");
  test::ManagementClient ide(port);
  ASSERT_TRUE(ide.connected());
  const auto responses = ide.send_boot_file(test::external("iec61499/hard_pass_example.fboot"));
  EXPECT_EQ(responses.size(), 11u);
  EXPECT_TRUE(all_ok(responses)) << responses.front();
  const auto status = wait_end(p, std::chrono::seconds(20));
  const std::string log = test::read_file(dir.path / "serve.log");
  ASSERT_TRUE(status.has_value()) << log;
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << log;
  EXPECT_NE(log.find("[TEST_CONDITION_PASSED] jb.Hard_Pass_Example.SHOULD_NOT_FAIL passed"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("1 passed, 0 failed"), std::string::npos) << log;
}

TEST(Serve, FortesMultiDeviceRunsOnThreeServedDevices) {
  for (const char* f : {"multiDevice1.fboot", "multiDevice2.fboot", "multiDevice3.fboot"})
    JB_REQUIRE_EXTERNAL(std::string("iec61499/") + f);
  test::ScratchDir dir("jb_serve_multi");
  const std::string partition = "jb-serve-test-" + std::to_string(getpid());
  std::vector<ChildProcess> devices;
  std::vector<int> ports;
  for (int i = 1; i <= 3; ++i) {
    ports.push_back(test::free_port());
    devices.push_back(serve({"--name", "dev" + std::to_string(i), "--port",
                             std::to_string(ports.back()), "--partition", partition},
                            dir.path / ("serve" + std::to_string(i) + ".log")));
  }
  // The end first: each device's subscribers wait for what the one before sends.
  for (int i = 3; i >= 1; --i) {
    test::ManagementClient ide(ports[static_cast<std::size_t>(i - 1)]);
    ASSERT_TRUE(ide.connected());
    const auto r =
        ide.send_boot_file(test::external("iec61499/multiDevice" + std::to_string(i) + ".fboot"));
    EXPECT_TRUE(all_ok(r)) << "device " << i;
  }
  for (int i = 1; i <= 3; ++i) {
    auto& p = devices[static_cast<std::size_t>(i - 1)];
    const auto status = wait_end(p, std::chrono::seconds(30));
    const std::string log = test::read_file(dir.path / ("serve" + std::to_string(i) + ".log"));
    ASSERT_TRUE(status.has_value()) << "device " << i << ":\n" << log;
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << log;
    EXPECT_NE(log.find("1 passed, 0 failed"), std::string::npos) << log;
  }
}

TEST(Serve, TwoConnectionsAtOnceAndABrokenFrameClosesOnlyItsOwn) {
  test::ScratchDir dir("jb_serve_conn");
  const int port = test::free_port();
  ChildProcess p = serve({"--local-bus", "--port", std::to_string(port)}, dir.path / "serve.log");
  test::ManagementClient ide(port), monitor(port), broken(port);
  ASSERT_TRUE(ide.connected() && monitor.connected() && broken.connected());
  EXPECT_EQ(
      ide.request(
          "", "<Request ID=\"0\" Action=\"CREATE\"><FB Name=\"R\" Type=\"EMB_RES\" /></Request>"),
      "<Response ID=\"0\" />");
  // Not a STRING data point: that connection is closed; the others go on.
  ASSERT_TRUE(broken.send_bytes(std::string("\x44\x00\x00\x00\x01", 5)));
  EXPECT_TRUE(broken.closed_by_peer());
  EXPECT_EQ(monitor.request(
                "", "<Request ID=\"1\" Action=\"QUERY\"><FB Name=\"*\" Type=\"*\"/></Request>"),
            "<Response ID=\"1\">\n  <FBList>\n    <FB name=\"R\" type=\"EMB_RES\"/>\n  "
            "</FBList>\n</Response>");
  // A request that is no XML is refused as FORTE refuses it, and the connection stays.
  EXPECT_EQ(ide.request("R", "<Request ID=\"2\""),
            "<Response ID=\"\" Reason=\"UNSUPPORTED_CMD\" />");
  EXPECT_EQ(ide.request("", "<Request ID=\"3\" Action=\"KILL\"></Request>"),
            "<Response ID=\"3\" />");
  const auto status = wait_end(p, std::chrono::seconds(10));
  ASSERT_TRUE(status.has_value()) << test::read_file(dir.path / "serve.log");
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
  EXPECT_NE(test::read_file(dir.path / "serve.log").find("not a management request"),
            std::string::npos);
}

TEST(Serve, AnotherHostThanLoopbackIsWarnedOf) {
  test::ScratchDir dir("jb_serve_host");
  const int port = test::free_port();
  ChildProcess p = serve({"--local-bus", "--host", "0.0.0.0", "--port", std::to_string(port)},
                         dir.path / "serve.log");
  test::ManagementClient ide(port);
  ASSERT_TRUE(ide.connected());
  EXPECT_EQ(ide.request("", "<Request ID=\"1\" Action=\"KILL\"></Request>"),
            "<Response ID=\"1\" />");
  ASSERT_TRUE(wait_end(p, std::chrono::seconds(10)).has_value());
  EXPECT_NE(test::read_file(dir.path / "serve.log").find("has no authentication"),
            std::string::npos);
  // A port in use is refused with the address named.
  ChildProcess a = serve({"--local-bus", "--port", std::to_string(port)}, dir.path / "a.log");
  test::ManagementClient wait_for_a(port);
  ChildProcess b = serve({"--local-bus", "--port", std::to_string(port)}, dir.path / "b.log");
  const auto sb = wait_end(b, std::chrono::seconds(10));
  ASSERT_TRUE(sb.has_value());
  EXPECT_EQ(WEXITSTATUS(*sb), 2);
  EXPECT_NE(test::read_file(dir.path / "b.log")
                .find("cannot listen on 127.0.0.1:" + std::to_string(port)),
            std::string::npos);
  a.stop();
}

}  // namespace
}  // namespace jb
