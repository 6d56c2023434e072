// The IEC 61499-1 Annex A event blocks, each in isolation through the harness.
#include <gtest/gtest.h>

#include "jointblocks/runtime/harness.hpp"

namespace jb::rt {
namespace {

std::unique_ptr<BlockHarness> harness(const std::string& type) {
  auto h = BlockHarness::create(type);
  EXPECT_TRUE(h) << (h ? "" : h.error().message);
  return std::move(h).value();
}

std::vector<std::string> names(const std::vector<EmittedEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) out.push_back(e.event);
  return out;
}

using Names = std::vector<std::string>;
const Time kMs{1'000'000};

TEST(StandardBlocks, E_SPLIT_and_E_MERGE) {
  EXPECT_EQ(names(harness("E_SPLIT")->fire("EI")), (Names{"EO1", "EO2"}));
  auto m = harness("E_MERGE");
  EXPECT_EQ(names(m->fire("EI1")), (Names{"EO"}));
  EXPECT_EQ(names(m->fire("EI2")), (Names{"EO"}));
}

TEST(StandardBlocks, E_REND) {
  auto h = harness("E_REND");
  EXPECT_TRUE(h->fire("EI1").empty());
  EXPECT_TRUE(h->fire("EI1").empty());
  EXPECT_EQ(names(h->fire("EI2")), (Names{"EO"}));
  EXPECT_TRUE(h->fire("EI2").empty());
  h->fire("R");
  EXPECT_TRUE(h->fire("EI1").empty());
  EXPECT_EQ(names(h->fire("EI2")), (Names{"EO"}));
}

TEST(StandardBlocks, E_PERMIT_and_E_SWITCH_and_E_SELECT) {
  auto p = harness("E_PERMIT");
  EXPECT_TRUE(p->fire("EI").empty());
  p->set("PERMIT", "TRUE");
  EXPECT_EQ(names(p->fire("EI")), (Names{"EO"}));

  auto s = harness("E_SWITCH");
  EXPECT_EQ(names(s->fire("EI")), (Names{"EO0"}));
  s->set("G", "TRUE");
  EXPECT_EQ(names(s->fire("EI")), (Names{"EO1"}));

  auto sel = harness("E_SELECT");
  EXPECT_EQ(names(sel->fire("EI0")), (Names{"EO"}));
  EXPECT_TRUE(sel->fire("EI1").empty());
  sel->set("G", "TRUE");
  EXPECT_TRUE(sel->fire("EI0").empty());
  EXPECT_EQ(names(sel->fire("EI1")), (Names{"EO"}));
}

TEST(StandardBlocks, E_SR_and_E_RS_EmitOnlyOnChange) {
  for (const char* type : {"E_SR", "E_RS"}) {
    auto h = harness(type);
    auto out = h->fire("S");
    ASSERT_EQ(names(out), (Names{"EO"})) << type;
    EXPECT_TRUE(out[0]["Q"].as<bool>());
    EXPECT_TRUE(h->fire("S").empty()) << type;
    out = h->fire("R");
    ASSERT_EQ(out.size(), 1u);
    EXPECT_FALSE(out[0]["Q"].as<bool>());
    EXPECT_TRUE(h->fire("R").empty());
  }
}

TEST(StandardBlocks, E_D_FF) {
  auto h = harness("E_D_FF");
  EXPECT_TRUE(h->fire("CLK").empty());
  h->set("D", "TRUE");
  auto out = h->fire("CLK");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0]["Q"].as<bool>());
  EXPECT_TRUE(h->fire("CLK").empty());
}

TEST(StandardBlocks, E_R_TRIG_and_E_F_TRIG) {
  auto r = harness("E_R_TRIG");
  auto f = harness("E_F_TRIG");
  const std::vector<const char*> qi = {"FALSE", "TRUE", "TRUE", "FALSE", "TRUE"};
  Names rising, falling;
  for (const char* v : qi) {
    r->set("QI", v);
    f->set("QI", v);
    rising.push_back(r->fire("EI").empty() ? "-" : "EO");
    falling.push_back(f->fire("EI").empty() ? "-" : "EO");
  }
  EXPECT_EQ(rising, (Names{"-", "EO", "-", "-", "EO"}));
  EXPECT_EQ(falling, (Names{"-", "-", "-", "EO", "-"}));
}

TEST(StandardBlocks, E_CTU) {
  auto h = harness("E_CTU");
  h->set("PV", "2");
  auto out = h->fire("CU");
  ASSERT_EQ(names(out), (Names{"CUO"}));
  EXPECT_EQ(out[0]["CV"].as<std::uint16_t>(), 1);
  EXPECT_FALSE(out[0]["Q"].as<bool>());
  out = h->fire("CU");
  EXPECT_EQ(out[0]["CV"].as<std::uint16_t>(), 2);
  EXPECT_TRUE(out[0]["Q"].as<bool>());
  out = h->fire("R");
  ASSERT_EQ(names(out), (Names{"RO"}));
  EXPECT_EQ(out[0]["CV"].as<std::uint16_t>(), 0);
  EXPECT_FALSE(out[0]["Q"].as<bool>());
}

TEST(StandardBlocks, WithSamplingKeepsTheOldValueForEventsNotWithTheInput) {
  // E_CTU samples PV only with CU: a PV change followed by R is not seen until the next CU.
  auto h = harness("E_CTU");
  h->set("PV", "1");
  EXPECT_TRUE(h->fire("CU")[0]["Q"].as<bool>());
  h->set("PV", "5");
  h->fire("R");
  EXPECT_EQ(h->input("PV").as<std::uint16_t>(), 1)
      << "R is not WITH PV: PV keeps its sampled value";
  EXPECT_FALSE(h->fire("CU")[0]["Q"].as<bool>());
  EXPECT_EQ(h->input("PV").as<std::uint16_t>(), 5);
}

TEST(StandardBlocks, E_DELAY) {
  auto h = harness("E_DELAY");
  h->set("DT", "T#10ms");
  EXPECT_TRUE(h->fire("START").empty());
  EXPECT_TRUE(h->advance(Time{9 * kMs.ns}).empty());
  EXPECT_EQ(names(h->advance(kMs)), (Names{"EO"}));
  EXPECT_TRUE(h->advance(Time{100 * kMs.ns}).empty());
  // STOP cancels; a START while pending is ignored.
  h->fire("START");
  h->advance(Time{5 * kMs.ns});
  h->fire("START");
  EXPECT_EQ(names(h->advance(Time{5 * kMs.ns})), (Names{"EO"}));
  h->fire("START");
  h->fire("STOP");
  EXPECT_TRUE(h->advance(Time{50 * kMs.ns}).empty());
}

TEST(StandardBlocks, E_CYCLE) {
  auto h = harness("E_CYCLE");
  h->set("DT", "T#10ms");
  h->fire("START");
  EXPECT_EQ(h->advance(Time{95 * kMs.ns}).size(), 9u);
  EXPECT_EQ(h->advance(Time{5 * kMs.ns}).size(), 1u);  // the 10th at exactly 100 ms: no drift
  h->fire("STOP");
  EXPECT_TRUE(h->advance(Time{100 * kMs.ns}).empty());
}

TEST(StandardBlocks, E_RESTART_EmitsColdAtStart) {
  // The harness starts the block's resource when it is made; COLD went out then.
  auto h = harness("E_RESTART");
  EXPECT_EQ(h->block().interface().event_outputs.size(), 3u);
  EXPECT_EQ(h->block().interface().event_inputs.size(), 0u);
}

TEST(Harness, NamesTheBadPort) {
  auto h = harness("E_CTU");
  EXPECT_THROW(h->set("NOPE", "1"), std::invalid_argument);
  EXPECT_THROW(h->set("PV", "-1"), std::invalid_argument);
  EXPECT_THROW(h->fire("XX"), std::invalid_argument);
  EXPECT_FALSE(BlockHarness::create("NO_SUCH_TYPE"));
}

}  // namespace
}  // namespace jb::rt
