// The IEC 61499-1 Annex A event blocks, each in isolation through the harness.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/system.hpp"
#include "read_on.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

std::unique_ptr<BlockHarness> harness(const std::string& type) {
  auto h = BlockHarness::create(type, jb::blocks::standard_registry());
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

TEST(StandardBlocks, E_RESTART_EmitsColdOnceAtStartAndStopAtStop) {
  // A resource's START block: COLD once when the resource starts, never WARM here, STOP when it
  // stops. Counted by three E_CTUs.
  const auto file = std::filesystem::temp_directory_path() / "jb_restart.sys";
  std::ofstream(file)
      << "<System Name=\"S\"><Application Name=\"A\"><SubAppNetwork><FB Name=\"Cold\" "
         "Type=\"E_CTU\"/><FB Name=\"Warm\" Type=\"E_CTU\"/><FB Name=\"Stop\" "
         "Type=\"E_CTU\"/></SubAppNetwork></Application><Device Name=\"D\"><Resource "
         "Name=\"R\" Type=\"EMB_RES\"><FBNetwork><FB Name=\"START\" Type=\"E_RESTART\"/>"
         "<EventConnections><Connection Source=\"START.COLD\" Destination=\"Cold.CU\"/>"
         "<Connection Source=\"START.WARM\" Destination=\"Warm.CU\"/><Connection "
         "Source=\"START.STOP\" Destination=\"Stop.CU\"/></EventConnections></FBNetwork>"
         "</Resource></Device><Mapping From=\"A.Cold\" To=\"D.R.Cold\"/><Mapping "
         "From=\"A.Warm\" To=\"D.R.Warm\"/><Mapping From=\"A.Stop\" To=\"D.R.Stop\"/>"
         "</System>";
  auto sys = System::load(file, jb::test::standard_options());
  ASSERT_TRUE(sys) << sys.error().message;
  auto cv = [&](const char* block) {
    Block* b = (*sys)->find(std::string("A.") + block);
    return *static_cast<const std::uint16_t*>(
        b->data_output_storage(b->interface().find_data_output("CV")));
  };
  (*sys)->start();
  // Read on the resource's thread while it runs (its blocks' data are that thread's).
  Resource& r = *(*sys)->resources().at(0);
  std::uint16_t cold = 0;
  for (int i = 0; i < 400 && cold == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    cold = read_on(r, [&] { return cv("Cold"); });
  }
  (*sys)->stop();
  EXPECT_EQ(cv("Cold"), 1);
  EXPECT_EQ(cv("Warm"), 0);
  EXPECT_EQ(cv("Stop"), 1);
}

TEST(Harness, NamesTheBadPort) {
  auto h = harness("E_CTU");
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no exception)");
  };
  EXPECT_NE(message([&] { h->set("NOPE", "1"); }).find("NOPE"), std::string::npos);
  const std::string pv = message([&] { h->set("PV", "-1"); });
  EXPECT_NE(pv.find("PV"), std::string::npos) << pv;
  EXPECT_NE(pv.find("-1"), std::string::npos) << pv;
  EXPECT_NE(message([&] { h->fire("XX"); }).find("XX"), std::string::npos);
  auto none = BlockHarness::create("NO_SUCH_TYPE", jb::blocks::standard_registry());
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("NO_SUCH_TYPE"), std::string::npos);
}

}  // namespace
}  // namespace jb::rt
