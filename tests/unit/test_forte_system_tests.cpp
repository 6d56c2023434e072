// FORTE's own system tests, run here as FORTE runs them: one application (or one boot file) at a
// time, ended by STEST_END, each TEST_CONDITION printing passed or failed.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/test_report.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = fs::path(JB_SHARED_DIR) / "iec61499";

struct Outcome {
  int passed = -1;
  int failed = -1;
  bool ended = false;
};

Outcome run(const fs::path& file, const std::string& app = {}) {
  test_report().reset();
  SystemOptions opt;
  opt.application = app;
  auto sys = System::load(file, opt);
  EXPECT_TRUE(sys) << (sys ? "" : sys.error().message);
  if (!sys) return {};
  (*sys)->start();
  for (int i = 0; i < 1000 && !test_report().end_requested.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  (*sys)->stop();
  return {test_report().passed.load(), test_report().failed.load(),
          test_report().end_requested.load()};
}

TEST(ForteSystemTests, HardPassExampleBootFile) {
  const Outcome o = run(kShared / "hard_pass_example.fboot");
  EXPECT_TRUE(o.ended);
  EXPECT_EQ(o.passed, 1);
  EXPECT_EQ(o.failed, 0);
}

TEST(ForteSystemTests, PassAndFailExamplesOfSystemTestsSys) {
  const fs::path sys = kShared / "SystemTests" / "SystemTests.sys";
  Outcome hard = run(sys, "Hard_Pass_Example");
  EXPECT_TRUE(hard.ended);
  EXPECT_EQ(hard.passed, 1);
  EXPECT_EQ(hard.failed, 0);
  Outcome soft = run(sys, "Soft_Pass_Example");
  EXPECT_TRUE(soft.ended);
  EXPECT_EQ(soft.passed, 1);
  EXPECT_EQ(soft.failed, 0);
  // FORTE's negative test: SHOULD_FAIL_1 and SHOULD_FAIL_2 fail, SHOULD_NOT_FAIL passes.
  Outcome fail = run(sys, "Fail_Example");
  EXPECT_TRUE(fail.ended);
  EXPECT_EQ(fail.passed, 1);
  EXPECT_EQ(fail.failed, 2);
}

TEST(FunctionBlocks, F_EQ_TypedByItsInputs) {
  auto h = BlockHarness::create("F_EQ").value();
  h->set("IN1", Value::of(std::int32_t{26}));
  h->set("IN2", Value::of(std::int32_t{26}));
  EXPECT_TRUE(h->fire("REQ")[0]["OUT"].as<bool>());
  h->set("IN2", Value::of(std::int32_t{27}));
  EXPECT_FALSE(h->fire("REQ")[0]["OUT"].as<bool>());
}

TEST(FunctionBlocks, F_NOT_and_F_MUX_2) {
  auto n = BlockHarness::create("F_NOT").value();
  n->set("IN", Value::of(true));
  EXPECT_FALSE(n->fire("REQ")[0]["OUT"].as<bool>());
  n->set("IN", Value::of(false));
  EXPECT_TRUE(n->fire("REQ")[0]["OUT"].as<bool>());

  auto m = BlockHarness::create("F_MUX_2").value();
  m->set("IN1", Value::of(1.5));
  m->set("IN2", Value::of(2.5));
  m->set("K", Value::of(std::uint16_t{0}));
  EXPECT_EQ(m->fire("REQ")[0]["OUT"].as<double>(), 1.5);
  m->set("K", Value::of(std::uint16_t{1}));
  EXPECT_EQ(m->fire("REQ")[0]["OUT"].as<double>(), 2.5);
}

TEST(FunctionBlocks, ConversionsAndStopwatch) {
  auto c = BlockHarness::create("DINT2DINT").value();
  c->set("IN", "DINT#-7");
  EXPECT_EQ(c->fire("REQ")[0]["OUT"].as<std::int32_t>(), -7);
  auto s = BlockHarness::create("E_STOPWATCH").value();
  s->fire("START");
  s->advance(Time{42'000'000});
  EXPECT_EQ(s->fire("STOP")[0]["TD"].as<Time>().ns, 42'000'000);
}

TEST(FunctionBlocks, TestConditionPrintsAndCounts) {
  test_report().reset();
  auto t = BlockHarness::create("TEST_CONDITION").value();
  t->set("check", "TRUE");
  testing::internal::CaptureStdout();
  t->fire("REQ");
  t->set("check", "FALSE");
  t->fire("REQ");
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("[TEST_CONDITION_PASSED] TEST_CONDITION passed"), std::string::npos) << out;
  EXPECT_NE(out.find("[TEST_CONDITION_FAILED] TEST_CONDITION failed"), std::string::npos) << out;
  EXPECT_EQ(test_report().passed.load(), 1);
  EXPECT_EQ(test_report().failed.load(), 1);
}

}  // namespace
}  // namespace jb::rt
