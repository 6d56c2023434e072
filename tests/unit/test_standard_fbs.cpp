// IEC 61131-3's standard function blocks as 4diac's FB_ types (counters, bistables, edges,
// timers) and the restartable and zero-period event timers, on virtual time. Expected values are
// IEC 61131-3's definitions worked by hand, and FORTE's where it chooses (its timers evaluate on
// each REQ: src/modules/IEC61131-3/Timers/; a zero DT is one tick: src/arch/timerha.cpp).
#include <gtest/gtest.h>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"

namespace jb::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

bool q_after(BlockHarness& h, bool in, std::int64_t advance_ms, const char* q = "Q") {
  h.advance(Time{advance_ms * kMs});
  h.set("IN", Value::of(in));
  return h.fire("REQ")[0][q].as<bool>();
}

TEST(StandardFbs, OnDelayOffDelayAndPulseOnEachReq) {
  auto ton = BlockHarness::create("FB_TON", jb::blocks::standard_registry()).value();
  ton->set("PT", Value::of(Time{100 * kMs}));
  EXPECT_FALSE(q_after(*ton, true, 0));   // the rising edge: counting starts at t = 0
  EXPECT_FALSE(q_after(*ton, true, 60));  // 60 ms < PT
  EXPECT_EQ(ton->output("ET").as<Time>().ns, 60 * kMs);
  EXPECT_TRUE(q_after(*ton, true, 40));  // 100 ms: Q, and ET stops at PT
  EXPECT_EQ(ton->output("ET").as<Time>().ns, 100 * kMs);
  EXPECT_FALSE(q_after(*ton, false, 10));  // IN FALSE resets
  EXPECT_EQ(ton->output("ET").as<Time>().ns, 0);

  auto tof = BlockHarness::create("FB_TOF", jb::blocks::standard_registry()).value();
  tof->set("PT", Value::of(Time{50 * kMs}));
  EXPECT_FALSE(q_after(*tof, false, 0));  // never TRUE yet: nothing to delay
  EXPECT_TRUE(q_after(*tof, true, 0));
  EXPECT_TRUE(q_after(*tof, false, 10));  // the falling edge: Q holds for PT
  EXPECT_TRUE(q_after(*tof, false, 49));
  EXPECT_FALSE(q_after(*tof, false, 1));  // 50 ms after the edge

  auto tp = BlockHarness::create("FB_TP", jb::blocks::standard_registry()).value();
  tp->set("PT", Value::of(Time{30 * kMs}));
  EXPECT_TRUE(q_after(*tp, true, 0));    // a pulse starts
  EXPECT_TRUE(q_after(*tp, false, 20));  // IN falling does not end it
  EXPECT_TRUE(q_after(*tp, false, 20));  // ET = 40 ms now, past PT: ended on the next REQ
  EXPECT_FALSE(q_after(*tp, false, 0));
  EXPECT_FALSE(q_after(*tp, false, 0));  // ET back to 0 with IN FALSE
  EXPECT_EQ(tp->output("ET").as<Time>().ns, 0);
}

TEST(StandardFbs, CountersStopAtTheirTypesBoundsBistablesAndEdges) {
  // FB_CTU counts each REQ with CU up to INT's maximum, and no further (its PV is WITH no event
  // in the library: only a parameter sets it, so here it is 0 and Q is CV >= 0).
  auto ctu = BlockHarness::create("FB_CTU", jb::blocks::standard_registry()).value();
  ctu->set("CU", Value::of(true));
  std::int16_t cv = 0;
  for (int k = 0; k < 32770; ++k) cv = ctu->fire("REQ")[0]["CV"].as<std::int16_t>();
  EXPECT_EQ(cv, 32767);
  ctu->set("R", Value::of(true));
  auto reset = ctu->fire("REQ");
  EXPECT_EQ(reset[0]["CV"].as<std::int16_t>(), 0);
  EXPECT_TRUE(reset[0]["Q"].as<bool>());

  // An unsigned down-counter stops at 0 (its type's minimum), and Q says CV <= 0.
  auto ctd = BlockHarness::create("FB_CTD_UDINT", jb::blocks::standard_registry()).value();
  ctd->set("PV", Value::of(std::uint32_t{1}));
  ctd->set("LD", Value::of(true));
  EXPECT_EQ(ctd->fire("REQ")[0]["CV"].as<std::uint32_t>(), 1u);
  ctd->set("LD", Value::of(false));
  ctd->set("CD", Value::of(true));
  EXPECT_TRUE(ctd->fire("REQ")[0]["Q"].as<bool>());
  EXPECT_EQ(ctd->fire("REQ")[0]["CV"].as<std::uint32_t>(), 0u);

  // CTUD: both CU and CD leave CV as it is.
  auto ctud = BlockHarness::create("FB_CTUD", jb::blocks::standard_registry()).value();
  ctud->set("PV", Value::of(std::int16_t{1}));
  ctud->set("CU", Value::of(true));
  EXPECT_TRUE(ctud->fire("REQ")[0]["QU"].as<bool>());
  ctud->set("CD", Value::of(true));
  EXPECT_EQ(ctud->fire("REQ")[0]["CV"].as<std::int16_t>(), 1);

  auto rs =
      BlockHarness::create("FB_RS", jb::blocks::standard_registry()).value();  // reset dominates
  rs->set("S", Value::of(true));
  rs->set("R1", Value::of(true));
  EXPECT_FALSE(rs->fire("REQ")[0]["Q1"].as<bool>());
  auto sr =
      BlockHarness::create("FB_SR", jb::blocks::standard_registry()).value();  // set dominates
  sr->set("S1", Value::of(true));
  sr->set("R", Value::of(true));
  EXPECT_TRUE(sr->fire("REQ")[0]["Q1"].as<bool>());

  auto f = BlockHarness::create("FB_F_TRIG", jb::blocks::standard_registry()).value();
  f->set("CLK", Value::of(false));
  EXPECT_FALSE(f->fire("REQ")[0]["Q"].as<bool>());  // FALSE at first is no falling edge
  f->set("CLK", Value::of(true));
  EXPECT_FALSE(f->fire("REQ")[0]["Q"].as<bool>());
  f->set("CLK", Value::of(false));
  EXPECT_TRUE(f->fire("REQ")[0]["Q"].as<bool>());
}

TEST(StandardFbs, ARestartableDelayAndAZeroPeriodAreForteS) {
  // E_RDELAY: a second START 60 ms into a 100 ms delay waits 100 ms from then.
  auto rd = BlockHarness::create("E_RDELAY", jb::blocks::standard_registry()).value();
  rd->set("DT", Value::of(Time{100 * kMs}));
  rd->fire("START");
  EXPECT_TRUE(rd->advance(Time{60 * kMs}).empty());
  rd->fire("START");
  EXPECT_TRUE(rd->advance(Time{99 * kMs}).empty());
  EXPECT_EQ(rd->advance(Time{1 * kMs}).size(), 1u);
  // E_DELAY ignores a START while pending (as before).
  auto d = BlockHarness::create("E_DELAY", jb::blocks::standard_registry()).value();
  d->set("DT", Value::of(Time{100 * kMs}));
  d->fire("START");
  d->advance(Time{60 * kMs});
  d->fire("START");
  EXPECT_EQ(d->advance(Time{40 * kMs}).size(), 1u);
  // A zero DT is one FORTE tick (1 ms): E_DELAY fires after it, E_CYCLE once per ms.
  auto z = BlockHarness::create("E_DELAY", jb::blocks::standard_registry()).value();
  z->set("DT", Value::of(Time{0}));
  EXPECT_TRUE(z->fire("START").empty());
  EXPECT_EQ(z->advance(Time{1 * kMs}).size(), 1u);
  auto c = BlockHarness::create("E_CYCLE", jb::blocks::standard_registry()).value();
  c->set("DT", Value::of(Time{0}));
  c->fire("START");
  int fired = 0;
  for (int k = 0; k < 5; ++k) fired += static_cast<int>(c->advance(Time{1 * kMs}).size());
  EXPECT_EQ(fired, 5);
}

}  // namespace
}  // namespace jb::rt
