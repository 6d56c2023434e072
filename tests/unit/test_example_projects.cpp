// The 4diac example projects (eclipse-4diac/4diac-examples, in the shared files) application by
// application, each held to its row of docs/compatibility.md: it loads here, or it needs a named
// type this runtime lacks, or its file has an error FORTE would refuse too; and the coverage of
// both IDE libraries (`jb types --coverage`) does not fall below what docs/compatibility.md gives.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <map>
#include <sstream>

#include "external_data.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/st/st_block.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

struct Row {
  const char* file;  ///< under iec61499/
  const char* application;
  const char* lacks;  ///< empty: loads; else what the error says it needs
};

// clang-format off
constexpr Row kRows[] = {
      {"examples/skills/Skills.sys", "SkillsApp", "type 'String2LocalizedText'"},
      {"examples/skills/Skills.sys", "test", ""},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest1RegisterUnregister", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest2DoubleRegister", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest3RegisterMoreServices", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest0CleanALL", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest4SameServiceTwice", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest5VersionAndMetadata", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest6RegisterMoreServiceSubApp", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest7OrchestrationNoRules", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest8OrchestrationWithRules", "%orchStoreEndpoint% is not in the virtual DNS"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest1RegisterUnregister", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest2DoubleRegister", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest3RegisterMoreServices", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest0CleanALL", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest4SameServiceTwice", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest5VersionAndMetadata", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest6RegisterMoreServiceSubApp", "type 'ServiceRegistryEntry2ServiceRegistryEntry'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest7OrchestrationNoRules", "type 'OrchestrationForm2OrchestrationForm'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest8OrchestrationWithRules", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "OpcUaTest9PublishSubscribe", "type 'ANYToJSON'"},
      {"examples/Arrowhead/ArrowheadTests.sys", "HTTPTest9PublishSubscribe", "type 'ANYToJSON'"},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaWrongParameters", ""},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaLocalWorking", ""},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaBothWorking", "type 'LocalizedText2LocalizedText'"},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaBothFailingCases", "SUBSCRIBE_150.RD_1 is DINT, OpcUaBothFailingCases.STRING2STRING.IN is INT"},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaDelayedWorking", ""},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaTypes", "type 'LocalizedText2LocalizedText'"},
      {"examples/OPCUATests/OPCUATests.sys", "ShortTests", ""},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaFailAction", ""},
      {"examples/OPCUATests/OPCUATests.sys", "OpcUaClientAuth", ""},
      {"examples/OPCUATests/OPCUATests.sys", "DoubleResources", ""},
      {"examples/OPCUATests/OPCUATests.sys", "fastWrite", ""},
      {"examples/Xquery/Xquery.sys", "selfInitializationApp", ""},
      {"SystemTests/SystemTests.sys", "Timing", ""},
      {"SystemTests/SystemTests.sys", "Soft_Pass_Example", ""},
      {"SystemTests/SystemTests.sys", "Fail_Example", ""},
      {"SystemTests/SystemTests.sys", "Hard_Pass_Example", ""},
      {"SystemTests/SystemTests.sys", "DeInitCommFB", ""},
      {"SystemTests/SystemTests.sys", "simpleCommunicationTest", ""},
      {"SystemTests/SystemTests.sys", "CSVWriterTests", ""},
      {"SystemTests/SystemTests.sys", "MultiDevice", ""},
};
// clang-format on

TEST(ExampleProjects, EveryApplicationIsHeldToItsRow) {
  JB_REQUIRE_EXTERNAL("iec61499/examples");
  int loaded = 0;
  for (const Row& r : kRows) {
    SystemOptions opt = jb::test::standard_options();
    opt.manual_clock = true;
    opt.application = r.application;
    auto sys = System::load(test::external_root() / "iec61499" / r.file, opt);
    if (std::string(r.lacks).empty()) {
      EXPECT_TRUE(sys) << r.file << " " << r.application << ": " << sys.error().message;
      loaded += sys ? 1 : 0;
    } else {
      ASSERT_FALSE(sys) << r.file << " " << r.application << " loads now: update its row";
      EXPECT_NE(sys.error().message.find(r.lacks), std::string::npos)
          << r.file << " " << r.application << ": " << sys.error().message;
    }
  }
  EXPECT_EQ(loaded, 18);
}

TEST(ExampleProjects, XqueryRunsToItsEnd) {
  JB_REQUIRE_EXTERNAL("iec61499/examples/Xquery/Xquery.sys");
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  auto sys = System::load(test::external_root() / "iec61499/examples/Xquery/Xquery.sys", opt);
  ASSERT_TRUE(sys) << sys.error().message;
  (*sys)->start_manual();
  (*sys)->run_until_idle();
  // Worked from the file: START.COLD initialises the three CLIENTs one after the other (QI TRUE
  // from the file, then each one's QO into the next one's QI) and then DummyRollgang; its INITO
  // asks FetchSpeed, whose CNF asks FetchSuccessor, whose CNF asks FetchPredecessor, whose CNF
  // is DummyRollgang's INITxq: eight events at least. No SERVER of ID virtuals::local is in the
  // project (FORTE's xquery layer would answer it), so each request is answered that there is
  // none: QO FALSE, and a STATUS that says so.
  std::uint64_t events = 0;
  for (const Resource* r : (*sys)->resources()) events += r->dispatched();
  EXPECT_GE(events, 8u);
  for (const char* c : {"selfInitializationApp.FetchSpeed", "selfInitializationApp.FetchSuccessor",
                        "selfInitializationApp.FetchPredecessor"}) {
    Block* b = (*sys)->find(c);
    ASSERT_NE(b, nullptr) << c;
    const int qo = b->interface().find_data_output("QO");
    const int status = b->interface().find_data_output("STATUS");
    EXPECT_FALSE(*static_cast<const bool*>(b->data_output_storage(qo))) << c;
    EXPECT_EQ(*static_cast<const std::string*>(b->data_output_storage(status)),
              "no server for ID virtuals::local")
        << c;
  }
  // And no block of it stopped on a fault.
  for (const auto& [path, b] : (*sys)->blocks()) {
    if (const std::string* fault = st::st_fault(*b)) {
      EXPECT_EQ(*fault, "") << path;
    }
  }
  (*sys)->stop();
}

/// `jb types --coverage DIR`'s table: folder -> how many run.
std::map<std::string, int> coverage(const std::string& dir) {
  const std::string cmd = std::string(JB_BINARY) + " types --coverage " + dir + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  EXPECT_NE(p, nullptr) << cmd;
  if (!p) return {};
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  EXPECT_EQ(pclose(p), 0) << out;
  std::map<std::string, int> run;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string folder;
    int types = 0, known = 0, runs = 0;
    if (f >> folder >> types >> known >> runs) run[folder] = runs;
  }
  return run;
}

TEST(ExampleProjects, TheCoverageOfBothLibrariesDoesNotFall) {
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-3.0");
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-2.x");
  // docs/compatibility.md: every type of these folders runs (all of them: no more can); the
  // other counts are floors.
  auto v3 = coverage(test::external("iec61499/typelibrary-3.0"));
  EXPECT_EQ(v3["iec61131-3-1.0.0"], 389);
  EXPECT_EQ(v3["events-1.0.0"], 34);
  EXPECT_EQ(v3["net-1.0.0"], 26);
  EXPECT_EQ(v3["convert-1.0.0"], 17);
  EXPECT_EQ(v3["utils-1.0.0"], 30);
  EXPECT_GE(v3["total"], 499);
  auto v2 = coverage(test::external("iec61499/typelibrary-2.x"));
  EXPECT_EQ(v2["iec61131-3"], 352);
  EXPECT_EQ(v2["events"], 26);
  EXPECT_EQ(v2["net"], 26);
  EXPECT_EQ(v2["convert"], 17);
  EXPECT_EQ(v2["utils"], 24);
  EXPECT_GE(v2["total"], 446);
}

}  // namespace
}  // namespace jb::rt
