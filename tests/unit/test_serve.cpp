// `jb serve` as the 4diac IDE meets it: a device on a TCP port that takes FORTE's management
// requests. FORTE's own boot files, sent request by request over TCP, run and pass their
// TEST_CONDITIONs (hard_pass_example on one device; MultiDevice on three `jb serve` processes
// whose PUBLISH/SUBSCRIBE meet on Fast DDS); two connections are served at once, and a broken
// frame closes only its own connection.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/common/child_process.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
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

/// `jb serve` with `extra` options, its output into `log`; in `folder` if given (FORTE's relative
/// paths are relative to where it runs, and so are a served device's).
ChildProcess serve(const std::vector<std::string>& extra, const fs::path& log,
                   const fs::path& folder = {}) {
  std::vector<std::string> argv = {kJb, "serve"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  if (!folder.empty()) {
    std::string cmd = "cd '" + folder.string() + "' && exec";
    for (const auto& a : argv) cmd += " '" + a + "'";
    argv = {"/bin/sh", "-c", cmd};
  }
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
  // 127.0.0.2 is loopback too (so nothing is opened to a network), but not 127.0.0.1: warned.
  ChildProcess p = serve({"--local-bus", "--host", "127.0.0.2", "--port", std::to_string(port)},
                         dir.path / "serve.log");
  std::string log;
  // The device's own line comes after the warning: once it is there, both are whole.
  const std::string device_line = "listening on 127.0.0.2:" + std::to_string(port) + "\n";
  for (int i = 0; i < 500 && log.find(device_line) == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    log = test::read_file(dir.path / "serve.log");
  }
  EXPECT_NE(log.find("listening on 127.0.0.2:" + std::to_string(port)), std::string::npos) << log;
  EXPECT_NE(log.find("has no authentication"), std::string::npos) << log;
  p.stop();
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

/// A boot file's requests without their IDs, sorted (the IDE numbers them as it sends them).
std::vector<std::string> requests_of(const std::string& text, const std::string& resource = "*") {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto semi = line.find(';');
    if (semi == std::string::npos) continue;
    const std::string dst = line.substr(0, semi);
    // A resource's own requests, and the device's CREATE of it.
    if (resource != "*" && dst != resource &&
        line.find("<FB Name=\"" + resource + "\"") == std::string::npos)
      continue;
    const auto id = line.find(" ID=\"");
    line.erase(id, line.find('"', id + 5) - id + 1);
    out.push_back(line);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Boot, TheRequestsOfSystemTestsAreThoseOfFortesBootFiles) {
  // FORTE's boot files were written by the 4diac IDE from this system: jb boot must send the same
  // requests (IDs aside) for each of their resources.
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/SystemTests.sys");
  rt::TypeLibrary types;
  types.registry = &blocks::standard_registry();
  auto sys = rt::load_system_file(test::external("iec61499/SystemTests/SystemTests.sys"), types);
  ASSERT_TRUE(sys) << sys.error().message;
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"Client", "multiDeviceStart", "multiDevice1.fboot"},
      {"MiddleSystem", "multiDeviceMiddle", "multiDevice2.fboot"},
      {"Server", "multiDeviceEnd", "multiDevice3.fboot"},
      {"DuT", "Hard_Pass_Example", "hard_pass_example.fboot"}};
  for (const auto& [device, resource, file] : cases) {
    JB_REQUIRE_EXTERNAL("iec61499/" + file);
    auto text = rt::boot_file_text(*sys, device, {resource});
    ASSERT_TRUE(text) << text.error().message;
    EXPECT_EQ(requests_of(*text), requests_of(test::read_file(test::external("iec61499/" + file))))
        << device << "." << resource;
    // The resource first, its START last.
    EXPECT_EQ(text->rfind(";<Request ID=\"0\" Action=\"CREATE\"><FB Name=\"" + resource, 0), 0u);
    EXPECT_NE(text->find(resource + ";<Request ID=\""), std::string::npos);
    EXPECT_EQ(text->substr(text->rfind('\n', text->size() - 2) + 1).find(resource + ";"), 0u);
  }
  // A subapplication's blocks (FBNuTest.E_CTU) and their values read back from the boot file, as
  // `jb run FILE.fboot` reads it.
  auto timing = rt::boot_file_text(*sys, "DuT", {"TimingTestRes"});
  ASSERT_TRUE(timing) << timing.error().message;
  test::ScratchDir dir("jb_boot_read");
  const fs::path file = dir.path / "timing.fboot";
  std::ofstream(file) << *timing;
  auto read = rt::load_boot_file(file);
  ASSERT_TRUE(read) << read.error().message;
  bool found = false;
  for (const auto& b : read->devices.at(0).resources.at(0).network.blocks) {
    if (b.name != "FBNuTest.E_CTU") continue;
    found = true;
    ASSERT_EQ(b.parameters.size(), 1u);
    EXPECT_EQ(b.parameters[0].port, "PV");
    EXPECT_EQ(b.parameters[0].value, "100");
  }
  EXPECT_TRUE(found);
  EXPECT_FALSE(rt::boot_file_text(*sys, "NoSuchDevice"));
  EXPECT_FALSE(rt::boot_file_text(*sys, "DuT", {"NoSuchResource"}));
}

TEST(Boot, SystemTestsDeployedDeviceByDeviceAsFortesTestsExpect) {
  // Every device of FORTE's SystemTests, as jb boot writes it, sent to a jb serve of its own:
  // of its 25 TEST_CONDITIONs exactly Fail_Example's SHOULD_FAIL_1 and _2 fail (as the system
  // says they must). TimingTestRes is left out: its 12.9 billion events take a minute.
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/SystemTests.sys");
  test::ScratchDir dir("jb_boot_systemtests");
  const std::string sys = test::external("iec61499/SystemTests/SystemTests.sys");
  const std::vector<std::pair<std::string, std::string>> devices = {
      {"DuT",
       "--resource Hard_Pass_Example --resource Soft_Pass_Example --resource Fail_Example "
       "--resource DeInitCommFB"},
      {"Client", ""},
      {"Server", ""},
      {"CSVWriterTestDevice", ""},
      {"MiddleSystem", ""}};
  const std::string partition = "jb-boot-test-" + std::to_string(getpid());
  std::vector<ChildProcess> served;
  std::vector<int> ports;
  for (const auto& [device, only] : devices) {
    const auto r = test::shell(kJb + " boot " + sys + " --device " + device + " " + only + " -o " +
                               (dir.path / (device + ".fboot")).string());
    ASSERT_EQ(r.code, 0) << r.out;
    ports.push_back(test::free_port());
    served.push_back(
        serve({"--name", device, "--port", std::to_string(ports.back()), "--partition", partition},
              dir.path / (device + ".log"), dir.path));
  }
  // The servers first: a client's first request finds its server.
  for (const std::size_t i : {2u, 1u, 0u, 3u, 4u}) {
    test::ManagementClient ide(ports[i]);
    ASSERT_TRUE(ide.connected());
    EXPECT_TRUE(all_ok(ide.send_boot_file((dir.path / (devices[i].first + ".fboot")).string())))
        << devices[i].first;
  }
  std::set<std::string> passed, failed;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const auto status = wait_end(served[i], std::chrono::seconds(30));
    const std::string log = test::read_file(dir.path / (devices[i].first + ".log"));
    ASSERT_TRUE(status.has_value()) << devices[i].first << " did not end:\n" << log;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
      for (const auto& [tag, into] : {std::pair{"[TEST_CONDITION_PASSED] ", &passed},
                                      std::pair{"[TEST_CONDITION_FAILED] ", &failed}}) {
        if (line.rfind(tag, 0) == 0)
          into->insert(line.substr(std::strlen(tag), line.rfind(' ') - std::strlen(tag)));
      }
    }
  }
  EXPECT_EQ(failed, (std::set<std::string>{"DuT.Fail_Example.SHOULD_FAIL_1",
                                           "DuT.Fail_Example.SHOULD_FAIL_2"}));
  for (const auto& f : failed) passed.erase(f);
  EXPECT_EQ(passed.size() + failed.size(), 25u);
}

TEST(Boot, TheScaraDeployedToAServedDeviceRunsAsJbRunRunsIt) {
  // examples/scara_line.sys through jb boot and jb serve (in its folder, where its MODEL is):
  // the simulated arm ends where `jb run` leaves it, to the last bit.
  test::ScratchDir dir("jb_boot_scara");
  const fs::path examples = JB_EXAMPLES_DIR;
  const auto boot = test::shell(kJb + " boot " + (examples / "scara_line.sys").string() +
                                " --device Controller -o " + (dir.path / "scara.fboot").string());
  ASSERT_EQ(boot.code, 0) << boot.out;
  const int port = test::free_port();
  ChildProcess p =
      serve({"--local-bus", "--port", std::to_string(port)}, dir.path / "serve.log", examples);
  test::ManagementClient ide(port);
  ASSERT_TRUE(ide.connected());
  EXPECT_TRUE(all_ok(ide.send_boot_file((dir.path / "scara.fboot").string())));
  const auto status = wait_end(p, std::chrono::seconds(60));
  const std::string log = test::read_file(dir.path / "serve.log");
  ASSERT_TRUE(status.has_value()) << log;
  const auto run = test::shell(kJb + " run " + (examples / "scara_line.sys").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const std::string mark = "drive 'arm' made";
  ASSERT_NE(log.find(mark), std::string::npos) << log;
  EXPECT_EQ(test::final_state(log), test::final_state(run.out));
}

TEST(Boot, EveryDeviceOfTheExamplesIsDeployedToAServedDeviceAsItsBootFileSays) {
  // Each device of each examples/ system through jb boot, sent over TCP to a jb serve started in
  // the file's folder (its relative paths are relative to it): every request answered without a
  // Reason, and each resource holds the blocks its boot file creates, by name and type.
  test::ScratchDir dir("jb_boot_examples");
  int devices = 0;
  for (const auto& entry : fs::recursive_directory_iterator(JB_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".sys") continue;
    const std::string text = test::read_file(entry.path());
    for (auto at = text.find("<Device Name=\""); at != std::string::npos;
         at = text.find("<Device Name=\"", at + 1)) {
      const auto from = at + std::strlen("<Device Name=\"");
      const std::string device = text.substr(from, text.find('"', from) - from);
      SCOPED_TRACE(entry.path().filename().string() + ", device " + device);
      const fs::path boot = dir.path / (device + ".fboot");
      const auto made = test::shell(kJb + " boot '" + entry.path().string() + "' --device " +
                                    device + " -o '" + boot.string() + "'");
      ASSERT_EQ(made.code, 0) << made.out;
      const int port = test::free_port();
      const fs::path folder = entry.path().parent_path();
      ChildProcess p =
          serve({"--local-bus", "--port", std::to_string(port), "--types", folder.string()},
                dir.path / "serve.log", folder);
      test::ManagementClient ide(port);
      ASSERT_TRUE(ide.connected());
      EXPECT_TRUE(all_ok(ide.send_boot_file(boot.string())));
      // What each resource was told to create, and what it says it holds.
      std::map<std::string, std::set<std::string>> told, holds;
      std::istringstream lines(test::read_file(boot));
      for (std::string line; std::getline(lines, line);) {
        const auto semi = line.find(';');
        const auto fb = line.find("Action=\"CREATE\"><FB Name=\"");
        if (semi == 0 || semi == std::string::npos || fb == std::string::npos) continue;
        const auto name = fb + std::strlen("Action=\"CREATE\"><FB Name=\"");
        const auto type = line.find("Type=\"", name) + std::strlen("Type=\"");
        told[line.substr(0, semi)].insert(line.substr(name, line.find('"', name) - name) + ":" +
                                          line.substr(type, line.find('"', type) - type));
      }
      EXPECT_FALSE(told.empty());
      for (const auto& created : told) {
        const std::string& resource = created.first;
        const auto list = ide.request(
            resource, "<Request ID=\"1\" Action=\"QUERY\"><FB Name=\"*\" Type=\"*\"/></Request>");
        ASSERT_TRUE(list.has_value());
        for (auto fb = list->find("<FB name=\""); fb != std::string::npos;
             fb = list->find("<FB name=\"", fb + 1)) {
          const auto name = fb + std::strlen("<FB name=\"");
          const auto type = list->find("type=\"", name) + std::strlen("type=\"");
          holds[resource].insert(list->substr(name, list->find('"', name) - name) + ":" +
                                 list->substr(type, list->find('"', type) - type));
        }
        holds[resource].erase("START:E_RESTART");  // every resource has it; a boot file makes none
      }
      EXPECT_EQ(holds, told);
      ide.request("", "<Request ID=\"2\" Action=\"KILL\"></Request>");
      EXPECT_TRUE(wait_end(p, std::chrono::seconds(10)).has_value());
      ++devices;
    }
  }
  EXPECT_EQ(devices, 15);  // blinky, scara_line, st_blocks: 1 each; the two distributed: 6 each
}

}  // namespace
}  // namespace jb
