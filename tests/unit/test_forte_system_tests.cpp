// FORTE's own system tests, run here as FORTE runs them: one application (or one boot file) at a
// time, ended by STEST_END, each TEST_CONDITION printing passed or failed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <thread>

#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = test::external("iec61499");

struct Outcome {
  std::map<std::string, bool> conditions;  ///< TEST_CONDITION instance -> passed every time
  bool ended = false;
};

Outcome run(const fs::path& file, const std::string& app = {}, int max_seconds = 20) {
  SystemOptions opt = jb::test::standard_options();
  opt.application = app;
  auto sys = System::load(file, opt);  // counts the STEST_END blocks the run waits for
  EXPECT_TRUE(sys) << (sys ? "" : sys.error().message);
  if (!sys) return {};
  TestReport& report = (*sys)->test_report();  // this system's own
  (*sys)->start();
  for (int i = 0; i < max_seconds * 200 && !report.end_requested.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  (*sys)->stop();
  return {report.snapshot(), report.end_requested.load()};
}

using Conditions = std::map<std::string, bool>;

TEST(ForteSystemTests, HardPassExampleBootFile) {
  JB_REQUIRE_EXTERNAL("iec61499/hard_pass_example.fboot");
  const Outcome o = run(kShared / "hard_pass_example.fboot");
  EXPECT_TRUE(o.ended);
  EXPECT_EQ(o.conditions,
            (Conditions{{"hard_pass_example.Hard_Pass_Example.SHOULD_NOT_FAIL", true}}));
}

const fs::path kSystemTests = kShared / "SystemTests" / "SystemTests.sys";

// The seven applications with TEST_CONDITIONs (24 + the negative test's 3 = 25 blocks), each run
// alone as FORTE runs them: every condition must report, with exactly these outcomes.
TEST(ForteSystemTests, EverySystemTestApplicationButTiming) {
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/SystemTests.sys");
  const std::vector<std::pair<std::string, Conditions>> apps = {
      {"Hard_Pass_Example", {{"Hard_Pass_Example.SHOULD_NOT_FAIL", true}}},
      {"Soft_Pass_Example", {{"Soft_Pass_Example.NOT_ZERO", true}}},
      // FORTE's negative test: SHOULD_FAIL_1 and SHOULD_FAIL_2 fail, SHOULD_NOT_FAIL passes.
      {"Fail_Example",
       {{"Fail_Example.SHOULD_FAIL_1", false},
        {"Fail_Example.SHOULD_FAIL_2", false},
        {"Fail_Example.SHOULD_NOT_FAIL", true}}},
      {"DeInitCommFB", {}},
      {"simpleCommunicationTest",
       {{"simpleCommunicationTest.ReceivedDINTOK", true},
        {"simpleCommunicationTest.ReturnetValueOK", true}}},
      {"MultiDevice",
       {{"MultiDevice.Device1", true},
        {"MultiDevice.Device2", true},
        {"MultiDevice.Device3", true}}},
      {"CSVWriterTests",
       {{"CSVWriterTests.NormalExecution.writeNormal", true},
        {"CSVWriterTests.NormalExecution.InitTest", true},
        {"CSVWriterTests.NormalExecution.DeInitTest", true},
        {"CSVWriterTests.DoubleInit.DoubleInit1", true},
        {"CSVWriterTests.DoubleInit.DoubleInit2", true},
        {"CSVWriterTests.InitDeinitNoWrite.InitTest", true},
        {"CSVWriterTests.InitDeinitNoWrite.DeInitTest", true},
        {"CSVWriterTests.closeNotOpenedFile.DeInitTest", true},
        {"CSVWriterTests.writeWithoutInit.DeInitTest", true},
        {"CSVWriterTests.writeQIFalse.InitTest", true},
        {"CSVWriterTests.writeQIFalse.writeQIFalse", true},
        {"CSVWriterTests.NormalExecutionMultiple.writeNormal", true},
        {"CSVWriterTests.NormalExecutionMultiple.InitTest", true},
        {"CSVWriterTests.NormalExecutionMultiple.DeInitTest", true},
        {"CSVWriterTests.noNameFile.InitTest", true}}},
  };
  // The CSV writers write into the working directory, as in FORTE.
  const fs::path work = fs::temp_directory_path() / "jb_forte_system_tests";
  fs::create_directories(work);
  const fs::path here = fs::current_path();
  fs::current_path(work);
  std::size_t reported = 0;
  for (const auto& [app, expected] : apps) {
    const Outcome o = run(kSystemTests, app);
    EXPECT_TRUE(o.ended) << app << ": STEST_END did not end the run";
    EXPECT_EQ(o.conditions, expected) << app;
    reported += o.conditions.size();
  }
  fs::current_path(here);
  // Every TEST_CONDITION of the file (subapplications included; Timing has none) reported: the
  // table above leaves no application or condition out.
  TypeLibrary types = jb::test::standard_types();
  auto sys = load_system_file(kSystemTests, types);
  ASSERT_TRUE(sys) << sys.error().message;
  std::function<std::size_t(const NetworkSpec&)> count = [&](const NetworkSpec& net) {
    std::size_t n = 0;
    for (const BlockSpec& b : net.blocks) {
      if (b.type == "TEST_CONDITION") ++n;
      if (auto it = sys->subapps.find(b.type); it != sys->subapps.end())
        n += count(it->second->body);
    }
    return n;
  };
  std::size_t in_file = 0;
  for (const ApplicationSpec& a : sys->applications) {
    const std::size_t n = count(a.network);
    in_file += n;
    const bool listed = std::any_of(apps.begin(), apps.end(),
                                    [&](const auto& entry) { return entry.first == a.name; });
    EXPECT_TRUE(listed || n == 0) << a.name << " has " << n << " TEST_CONDITIONs the table omits";
  }
  EXPECT_EQ(reported, in_file);
  EXPECT_EQ(in_file, 25u);  // tests/README.md: 25 TEST_CONDITION checks in SystemTests.sys
}

TEST(FunctionBlocks, F_EQ_TypedByItsInputs) {
  auto h = BlockHarness::create("F_EQ", jb::blocks::standard_registry()).value();
  h->set("IN1", Value::of(std::int32_t{26}));
  h->set("IN2", Value::of(std::int32_t{26}));
  EXPECT_TRUE(h->fire("REQ")[0]["OUT"].as<bool>());
  h->set("IN2", Value::of(std::int32_t{27}));
  EXPECT_FALSE(h->fire("REQ")[0]["OUT"].as<bool>());
}

TEST(FunctionBlocks, F_NOT_and_F_MUX_2) {
  auto n = BlockHarness::create("F_NOT", jb::blocks::standard_registry()).value();
  n->set("IN", Value::of(true));
  EXPECT_FALSE(n->fire("REQ")[0]["OUT"].as<bool>());
  n->set("IN", Value::of(false));
  EXPECT_TRUE(n->fire("REQ")[0]["OUT"].as<bool>());
  auto w = BlockHarness::create("F_NOT", jb::blocks::standard_registry()).value();
  w->set("IN", Value::of(Word{0x00FF}));
  EXPECT_EQ(w->fire("REQ")[0]["OUT"].as<Word>().bits, 0xFF00);

  auto m = BlockHarness::create("F_MUX_2", jb::blocks::standard_registry()).value();
  m->set("IN1", Value::of(1.5));
  m->set("IN2", Value::of(2.5));
  m->set("K", Value::of(std::uint16_t{0}));
  EXPECT_EQ(m->fire("REQ")[0]["OUT"].as<double>(), 1.5);
  m->set("K", Value::of(std::uint16_t{1}));
  EXPECT_EQ(m->fire("REQ")[0]["OUT"].as<double>(), 2.5);
}

TEST(FunctionBlocks, F_AND_F_OR_F_XOR_OnBoolAndOnBits) {
  struct Case {
    const char* type;
    bool tt, tf, ff;
    std::uint16_t word;  ///< of 0x00FF with 0x0FF0
  };
  for (const Case& c :
       {Case{"F_AND", true, false, false, 0x00F0}, Case{"F_OR", true, true, false, 0x0FFF},
        Case{"F_XOR", false, true, false, 0x0F0F}}) {
    auto b = BlockHarness::create(c.type, jb::blocks::standard_registry()).value();
    b->set("IN1", Value::of(true));
    b->set("IN2", Value::of(true));
    EXPECT_EQ(b->fire("REQ")[0]["OUT"].as<bool>(), c.tt) << c.type;
    b->set("IN2", Value::of(false));
    EXPECT_EQ(b->fire("REQ")[0]["OUT"].as<bool>(), c.tf) << c.type;
    b->set("IN1", Value::of(false));
    EXPECT_EQ(b->fire("REQ")[0]["OUT"].as<bool>(), c.ff) << c.type;
    auto w = BlockHarness::create(c.type, jb::blocks::standard_registry())
                 .value();  // typed WORD by its inputs
    w->set("IN1", Value::of(Word{0x00FF}));
    w->set("IN2", Value::of(Word{0x0FF0}));
    EXPECT_EQ(w->fire("REQ")[0]["OUT"].as<Word>().bits, c.word) << c.type;
  }
}

TEST(FunctionBlocks, ConversionsAndStopwatch) {
  auto c = BlockHarness::create("DINT2DINT", jb::blocks::standard_registry()).value();
  c->set("IN", "DINT#-7");
  EXPECT_EQ(c->fire("REQ")[0]["OUT"].as<std::int32_t>(), -7);
  auto s = BlockHarness::create("E_STOPWATCH", jb::blocks::standard_registry()).value();
  s->fire("START");
  s->advance(Time{42'000'000});
  EXPECT_EQ(s->fire("STOP")[0]["TD"].as<Time>().ns, 42'000'000);
}

TEST(FunctionBlocks, TestConditionPrintsAndCounts) {
  auto t = BlockHarness::create("TEST_CONDITION", jb::blocks::standard_registry()).value();
  t->set("check", "TRUE");
  testing::internal::CaptureStdout();
  t->fire("REQ");
  t->set("check", "FALSE");
  t->fire("REQ");
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("[TEST_CONDITION_PASSED] TEST_CONDITION passed"), std::string::npos) << out;
  EXPECT_NE(out.find("[TEST_CONDITION_FAILED] TEST_CONDITION failed"), std::string::npos) << out;
  EXPECT_EQ(t->services().test_report().passed.load(), 1);
  EXPECT_EQ(t->services().test_report().failed.load(), 1);
}

}  // namespace
}  // namespace jb::rt
