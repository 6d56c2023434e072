// Networks built from specs: resolution through composites and adapters, resources, and every
// wiring error with its location. Nothing is built when something is wrong.
#include <gtest/gtest.h>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/event_queue.hpp"
#include "jointblocks/runtime/network.hpp"
#include "read_on.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

BlockSpec fb(std::string name, std::string type, std::vector<ParameterSpec> params = {},
             std::string res = {}) {
  return BlockSpec{
      std::move(name), std::move(type), std::move(params), {"app.sys", 7, "FB"}, std::move(res)};
}
ConnectionSpec ev(std::string s, std::string d) {
  return {ConnectionKind::Event, std::move(s), std::move(d), {"app.sys", 12, "Connection"}};
}
ConnectionSpec da(std::string s, std::string d) {
  return {ConnectionKind::Data, std::move(s), std::move(d), {"app.sys", 13, "Connection"}};
}
ConnectionSpec ad(std::string s, std::string d) {
  return {ConnectionKind::Adapter, std::move(s), std::move(d), {"app.sys", 14, "Connection"}};
}

struct Rig {
  Device device{"dev", true};
  Resource& res = device.add_resource("RES");
  TypeLibrary types = jb::test::standard_types();
  Placement placement;
  Rig() {
    placement.default_resource = &res;
    placement.resources["dev.RES"] = &res;
  }
  Result<BuiltNetwork> build(const NetworkSpec& spec) {
    return build_network(spec, types, placement);
  }
};

Value output(Block* b, const char* port) {
  const int o = b->interface().find_data_output(port);
  Value v(b->data_output_type(o));
  v.type()->copy(v.data(), b->data_output_storage(o));
  return v;
}

TEST(Network, EventsAndDataFlowWithWithSampling) {
  // RESTART.COLD -> SPLIT; SPLIT.EO1 -> C1.CU, SPLIT.EO2 -> C1.CU; C1.CUO -> C2.CU; C1.CV is not
  // connected anywhere, C1.Q -> SW.G, C1.CUO -> SW.EI.
  Rig rig;
  NetworkSpec s;
  s.blocks = {fb("START", "E_RESTART"),
              fb("SPLIT", "E_SPLIT"),
              fb("C1", "E_CTU", {{"PV", "2", {}}}),
              fb("C2", "E_CTU", {{"PV", "10", {}}}),
              fb("SW", "E_SWITCH"),
              fb("HIT", "E_CTU")};
  s.connections = {ev("START.COLD", "SPLIT.EI"),
                   ev("SPLIT.EO1", "C1.CU"),
                   ev("SPLIT.EO2", "C1.CU"),
                   ev("C1.CUO", "C2.CU"),
                   ev("C1.CUO", "SW.EI"),
                   ev("SW.EO1", "HIT.CU"),
                   da("C1.Q", "SW.G")};
  auto built = rig.build(s);
  ASSERT_TRUE(built) << built.error().message;
  rig.res.start_manual();
  rig.res.run_until_idle();
  EXPECT_EQ(output(built->find("C1"), "CV").as<std::uint16_t>(), 2);
  EXPECT_EQ(output(built->find("C2"), "CV").as<std::uint16_t>(), 2);
  // FIFO: both C1.CU ran before either SW.EI, and SW samples G when its event is dispatched
  // (as FORTE does), so both SW events see Q = TRUE: two hits.
  EXPECT_EQ(output(built->find("HIT"), "CV").as<std::uint16_t>(), 2);
}

std::shared_ptr<CompositeType> counter_pair() {
  // A composite: event input GO, output DONE WITH CNT; two counters in series.
  auto c = std::make_shared<CompositeType>();
  c->name = "COUNTER_PAIR";
  c->interface.event_inputs = {{"GO", {0}}};
  c->interface.event_outputs = {{"DONE", {0}}};
  c->interface.data_inputs = {{"LIMIT", find_builtin_type("UINT"), "3"}};
  c->interface.data_outputs = {{"CNT", find_builtin_type("UINT"), ""}};
  c->body.blocks = {fb("A", "E_CTU"), fb("B", "E_CTU")};
  c->body.connections = {ev("GO", "A.CU"), ev("A.CUO", "B.CU"), ev("B.CUO", "DONE"),
                         da("LIMIT", "A.PV"), da("B.CV", "CNT")};
  return c;
}

TEST(Network, CompositesFlattenAndNest) {
  Rig rig;
  rig.types.composites["COUNTER_PAIR"] = counter_pair();
  auto outer = std::make_shared<CompositeType>();  // a composite holding a composite
  outer->name = "OUTER";
  outer->interface.event_inputs = {{"GO", {}}};
  outer->interface.event_outputs = {{"DONE", {}}};
  outer->body.blocks = {fb("P", "COUNTER_PAIR", {{"LIMIT", "1", {}}})};
  outer->body.connections = {ev("GO", "P.GO"), ev("P.DONE", "DONE")};
  rig.types.composites["OUTER"] = outer;

  NetworkSpec s;
  s.blocks = {fb("START", "E_RESTART"), fb("X", "OUTER"), fb("AFTER", "E_CTU")};
  s.connections = {ev("START.COLD", "X.GO"), ev("X.DONE", "AFTER.CU")};
  auto built = rig.build(s);
  ASSERT_TRUE(built) << built.error().message;
  ASSERT_NE(built->find("X.P.A"), nullptr);
  rig.res.start_manual();
  rig.res.run_until_idle();
  EXPECT_EQ(output(built->find("X.P.B"), "CV").as<std::uint16_t>(), 1);
  EXPECT_EQ(output(built->find("AFTER"), "CV").as<std::uint16_t>(), 1);
  // The composite's parameter LIMIT = 1 reached the inner counter's PV through the interface.
  EXPECT_TRUE(output(built->find("X.P.A"), "Q").as<bool>());
}

/// A block with a plug: REQ out, CNF in, VAL out (plug view).
class PingPlug final : public BasicBlock {
 public:
  EventIn GO{*this, "GO"};
  Out<double> VAL{*this, "P.VAL"};
  EventOut REQ{*this, "P.REQ", {&VAL}};
  In<double> ECHO{*this, "P.ECHO"};
  EventIn CNF{*this, "P.CNF", {&ECHO}};
  Out<double> GOT{*this, "GOT"};
  EventOut DONE{*this, "DONE", {&GOT}};
  PingPlug() { declare_adapter("P", "PING", true); }
  void on(const EventIn& e) override {
    if (&e == &GO) {
      VAL = 21.0;
      REQ();
    } else {
      GOT = *ECHO;
      DONE();
    }
  }
};

class PingSocket final : public BasicBlock {
 public:
  In<double> VAL{*this, "S.VAL"};
  EventIn REQ{*this, "S.REQ", {&VAL}};
  Out<double> ECHO{*this, "S.ECHO"};
  EventOut CNF{*this, "S.CNF", {&ECHO}};
  PingSocket() { declare_adapter("S", "PING", false); }
  void on(const EventIn&) override {
    ECHO = 2.0 * *VAL;
    CNF();
  }
};

std::shared_ptr<AdapterType> ping_adapter() {
  auto ping = std::make_shared<AdapterType>();
  ping->name = "PING";
  ping->interface.event_outputs = {{"REQ", {0}}};
  ping->interface.data_outputs = {{"VAL", find_builtin_type("LREAL"), ""}};
  ping->interface.event_inputs = {{"CNF", {0}}};
  ping->interface.data_inputs = {{"ECHO", find_builtin_type("LREAL"), ""}};
  return ping;
}

/// A rig that knows the PING adapter and its two blocks.
struct PingRig : Rig {
  TypeRegistry reg = jb::blocks::standard_registry();
  PingRig() {
    reg.add<PingPlug>("PING_PLUG");
    reg.add<PingSocket>("PING_SOCKET");
    types.registry = &reg;
    types.adapters["PING"] = ping_adapter();
  }
};

TEST(Network, AdapterConnectionsCarryEventsAndDataBothWays) {
  PingRig rig;
  NetworkSpec s;
  s.blocks = {fb("START", "E_RESTART"), fb("A", "PING_PLUG"), fb("B", "PING_SOCKET")};
  s.connections = {ev("START.COLD", "A.GO"), ad("A.P", "B.S")};
  auto built = rig.build(s);
  ASSERT_TRUE(built) << built.error().message;
  rig.res.start_manual();
  rig.res.run_until_idle();
  EXPECT_EQ(output(built->find("A"), "GOT").as<double>(), 42.0);
}

TEST(Network, CompositesPassTheirPlugsAndSocketsThrough) {
  // A composite with a socket of its own: outside, a plug connects to it; inside, the socket
  // reaches an inner block's socket by an adapter connection (WRAP) or port by port (SPLIT).
  PingRig rig;
  auto wrap = std::make_shared<CompositeType>();
  wrap->name = "WRAP";
  wrap->interface.sockets = {{"S", "PING", false}};
  wrap->body.blocks = {fb("B", "PING_SOCKET")};
  wrap->body.connections = {ad("S", "B.S")};
  rig.types.composites["WRAP"] = wrap;
  auto split = std::make_shared<CompositeType>();
  split->name = "SPLIT_WRAP";
  split->interface.sockets = {{"S", "PING", false}};
  split->body.blocks = {fb("B", "PING_SOCKET")};
  split->body.connections = {ev("S.REQ", "B.S.REQ"), da("S.VAL", "B.S.VAL"), ev("B.S.CNF", "S.CNF"),
                             da("B.S.ECHO", "S.ECHO")};
  rig.types.composites["SPLIT_WRAP"] = split;
  NetworkSpec s;
  s.blocks = {fb("START", "E_RESTART"), fb("A", "PING_PLUG"), fb("W", "WRAP"), fb("C", "PING_PLUG"),
              fb("X", "SPLIT_WRAP")};
  s.connections = {ev("START.COLD", "A.GO"), ev("START.COLD", "C.GO"), ad("A.P", "W.S"),
                   ad("C.P", "X.S")};
  auto built = rig.build(s);
  ASSERT_TRUE(built) << built.error().message;
  rig.res.start_manual();
  rig.res.run_until_idle();
  EXPECT_EQ(output(built->find("A"), "GOT").as<double>(), 42.0);
  EXPECT_EQ(output(built->find("C"), "GOT").as<double>(), 42.0);
}

TEST(Network, ACompositesUnknownAdapterTypeIsNamed) {
  Rig rig;
  auto wrap = std::make_shared<CompositeType>();
  wrap->name = "WRAP";
  wrap->interface.plugs = {{"P", "NO_SUCH_ADAPTER", true}};
  rig.types.composites["WRAP"] = wrap;
  NetworkSpec s;
  s.blocks = {fb("W", "WRAP")};
  auto built = rig.build(s);
  ASSERT_FALSE(built);
  EXPECT_NE(built.error().message.find("unknown adapter type 'NO_SUCH_ADAPTER' of P"),
            std::string::npos)
      << built.error().message;
}

/// E_MERGE's members exactly (two event inputs, one event output): what an event reads of it.
class PassThrough final : public Basic<PassThrough> {
 public:
  EventIn EI1{*this, "EI1"};
  EventIn EI2{*this, "EI2"};
  EventOut EO{*this, "EO"};
  void on(const EventIn&) override { EO(); }
};

TEST(BlockLayout, APassThroughBlockIsTwoCacheLinesStartingOnOne) {
  // The hot fields, the EventIns and the EventOut's inline route; the rest lies behind cold_.
  EXPECT_EQ(alignof(PassThrough), kCacheLine);
  EXPECT_EQ(sizeof(PassThrough), 2 * kCacheLine);
  auto merge = jb::blocks::standard_registry().create("E_MERGE");
  ASSERT_TRUE(merge);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(merge->get()) % kCacheLine, 0u);
}

TEST(EventQueue, IsFirstInFirstOutThroughItsFrontSlotAndItsGrowth) {
  std::vector<std::unique_ptr<Block>> blocks;
  for (int i = 0; i < 8; ++i)
    blocks.push_back(std::move(jb::blocks::standard_registry().create("E_MERGE")).value());
  auto target = [&](int i) { return EventTarget{blocks[static_cast<std::size_t>(i)].get(), 0}; };
  EventQueue q(4);
  EXPECT_TRUE(q.empty());
  for (int i = 0; i < 7; ++i) q.push(target(i));  // the front slot, 4 in the ring, then it grows
  EXPECT_EQ(q.size(), 7u);
  EXPECT_EQ(q.growths(), 1u);
  for (int i = 0; i < 7; ++i) {
    ASSERT_FALSE(q.empty());
    EXPECT_EQ(q.pop_front().block, blocks[static_cast<std::size_t>(i)].get()) << i;
  }
  EXPECT_TRUE(q.empty());
  // Interleaved: an event pushed while older ones wait goes behind them.
  q.push(target(0));
  q.push(target(1));
  EXPECT_EQ(q.pop_front().block, blocks[0].get());
  q.push(target(2));  // the front slot is free but the ring is not: into the ring
  EXPECT_EQ(q.pop_front().block, blocks[1].get());
  q.push(target(3));
  EXPECT_EQ(q.pop_front().block, blocks[2].get());
  EXPECT_EQ(q.pop_front().block, blocks[3].get());
  EXPECT_TRUE(q.empty());
  EventTarget t;
  EXPECT_FALSE(q.pop(t));
  q.push(target(4));
  q.clear();
  EXPECT_TRUE(q.empty());
}

/// Emits A, B, C and D on GO: A goes to one block (the direct route), B to two (fan-out), C to
/// nothing, D with a data output; BasicBlock's EventOut takes its inline route only for A.
class FourWays final : public Basic<FourWays> {
 public:
  Out<bool> ODD{*this, "ODD"};
  EventIn GO{*this, "GO"};
  EventOut A{*this, "A"};
  EventOut B{*this, "B"};
  EventOut C{*this, "C"};
  EventOut D{*this, "D", {&ODD}};
  void on(const EventIn&) override {
    *ODD = !*ODD;
    A();
    B();
    C();
    D();
  }
  DirectRoute route(const EventOut& e) const { return direct_route(e.index()); }
};

class DispatchLog final : public DispatchObserver {
 public:
  void dispatched(const Resource&, const EventTarget& t) override {
    names.push_back(t.block->name() + "." + t.block->interface().event_inputs[t.event].name);
  }
  std::vector<std::string> names;
};

TEST(Network, EveryKindOfEventOutputKeepsTheQueueInOrder) {
  Rig rig;
  TypeRegistry reg = jb::blocks::standard_registry();
  reg.add<FourWays>("FOUR_WAYS");
  rig.types.registry = &reg;
  NetworkSpec s;
  s.blocks = {fb("F", "FOUR_WAYS"), fb("X", "E_MERGE"),  fb("Y1", "E_MERGE"),
              fb("Y2", "E_MERGE"),  fb("Z", "E_SWITCH"), fb("HIT", "E_CTU")};
  s.connections = {ev("F.A", "X.EI1"), ev("F.B", "Y1.EI1"), ev("F.B", "Y2.EI2"),
                   ev("F.D", "Z.EI"),  da("F.ODD", "Z.G"),  ev("Z.EO1", "HIT.CU")};
  auto built = rig.build(s);
  ASSERT_TRUE(built) << built.error().message;
  auto* f = static_cast<FourWays*>(built->find("F"));
  // What each EventOut keeps (the builder wires, then hands the block to its resource: both
  // refresh it) and what the wiring says.
  EXPECT_TRUE(f->A.direct());
  EXPECT_FALSE(f->B.direct());
  EXPECT_FALSE(f->C.direct());
  EXPECT_FALSE(f->D.direct());
  EXPECT_NE(f->route(f->A).queue, nullptr);
  EXPECT_EQ(f->route(f->A).target.block, built->find("X"));
  EXPECT_EQ(f->route(f->B).queue, nullptr);
  EXPECT_FALSE(f->route(f->B).silent);
  EXPECT_TRUE(f->route(f->C).silent);
  EXPECT_EQ(f->route(f->D).queue, nullptr);
  EXPECT_FALSE(f->route(f->D).silent);

  DispatchLog log;
  rig.res.set_observer(&log);
  rig.res.start_manual();
  for (int round = 0; round < 2; ++round) {
    rig.res.enqueue(EventTarget{f, 0});
    rig.res.run_until_idle();
  }
  // In emission order whatever the route; Z saw ODD = TRUE (published by D) in round one only.
  const std::vector<std::string> expected = {"F.GO", "X.EI1", "Y1.EI1", "Y2.EI2", "Z.EI", "HIT.CU",
                                             "F.GO", "X.EI1", "Y1.EI1", "Y2.EI2", "Z.EI"};
  EXPECT_EQ(log.names, expected);
  EXPECT_EQ(output(built->find("HIT"), "CV").as<std::uint16_t>(), 1);
}

TEST(Network, AnUntypedLiteralOnAGenericInputTakesTheTypeItsSiblingGets) {
  // F_AND's IN1 is connected to a BOOL; IN2 has the parameter TRUE: typed BOOL through IN1.
  Rig rig;
  NetworkSpec s;
  s.blocks = {fb("SR", "E_SR"), fb("AND", "F_AND", {{"IN2", "TRUE", {}}})};
  s.connections = {da("SR.Q", "AND.IN1"), ev("SR.EO", "AND.REQ")};
  auto built = rig.build(s);
  ASSERT_TRUE(built) << built.error().message;
  rig.res.start_manual();
  Block* sr = built->find("SR");
  rig.res.enqueue(
      EventTarget{sr, static_cast<std::uint32_t>(sr->interface().find_event_input("S"))});
  rig.res.run_until_idle();
  EXPECT_TRUE(output(built->find("AND"), "OUT").as<bool>());  // TRUE AND TRUE
}

TEST(Network, ResourcesOnTheirOwnThreads) {
  Device device("dev");
  Resource& r1 = device.add_resource("R1");
  Resource& r2 = device.add_resource("R2");
  Placement placement;
  placement.resources = {{"dev.R1", &r1}, {"dev.R2", &r2}};
  TypeLibrary types = jb::test::standard_types();
  NetworkSpec s;
  s.blocks = {fb("START", "E_RESTART", {}, "dev.R1"),
              fb("C1", "E_CTU", {{"PV", "3", {}}}, "dev.R1"), fb("SW", "E_SWITCH", {}, "dev.R2"),
              fb("C2", "E_CTU", {}, "dev.R2")};
  s.connections = {ev("START.COLD", "C1.CU"), ev("C1.CUO", "C1.CU"), ev("C1.CUO", "SW.EI"),
                   da("C1.Q", "SW.G"), ev("SW.EO1", "C2.CU")};
  auto built = build_network(s, types, placement);
  ASSERT_TRUE(built) << built.error().message;
  r2.start();
  r1.start();
  // C1 counts until 65535 feeding itself; every CUO crosses to R2 with its Q value.
  // C2's output read on R2's thread while it runs (a block's data are its resource thread's).
  std::uint16_t seen = 0;
  for (int i = 0; i < 2000 && seen < 65533; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    seen = read_on(r2, [&] { return output(built->find("C2"), "CV").as<std::uint16_t>(); });
  }
  r1.stop();
  r2.stop();
  // Q was TRUE from CV = 3 on: SW.EO1 for CV = 3 .. 65535.
  EXPECT_EQ(output(built->find("C2"), "CV").as<std::uint16_t>(), 65533);
}

struct BadCase {
  const char* what;
  NetworkSpec spec;
  std::string expected;
};

TEST(Network, EveryWiringErrorNamesWhereAndBuildsNothing) {
  std::vector<BadCase> cases = {
      {"unknown type",
       {{fb("A", "NO_SUCH")}, {}},
       "app.sys:7: FB: block 'A': unknown block type 'NO_SUCH'"},
      {"duplicate",
       {{fb("A", "E_SPLIT"), fb("A", "E_MERGE")}, {}},
       "app.sys:7: FB: a block named 'A' already exists here"},
      {"unknown block",
       {{fb("A", "E_SPLIT")}, {ev("A.EO1", "B.EI")}},
       "app.sys:12: Connection: no block named 'B'"},
      {"unknown port",
       {{fb("A", "E_SPLIT"), fb("B", "E_SPLIT")}, {ev("A.EO9", "B.EI")}},
       "no event port 'EO9' on A (E_SPLIT)"},
      {"event to data",
       {{fb("A", "E_SPLIT"), fb("B", "E_PERMIT")}, {ev("A.EO1", "B.PERMIT")}},
       "event connection to data port B.PERMIT"},
      {"data to event",
       {{fb("A", "E_SR"), fb("B", "E_PERMIT")}, {da("A.Q", "B.EI")}},
       "data connection to event port B.EI"},
      {"wrong direction",
       {{fb("A", "E_SPLIT"), fb("B", "E_SPLIT")}, {ev("A.EI", "B.EI")}},
       "A.EI cannot be a connection's source"},
      {"type mismatch",
       {{fb("A", "E_CTU"), fb("B", "E_PERMIT")}, {da("A.CV", "B.PERMIT")}},
       "type mismatch: A.CV is UINT, B.PERMIT is BOOL"},
      {"a type outside a generic input's class",
       {{fb("A", "E_CTU"), fb("B", "F_AND")}, {da("A.CV", "B.IN1")}},
       "generic input B.IN1 (ANY_BIT) cannot take A.CV's UINT"},
      {"a typed literal outside a generic input's class",
       {{fb("B", "F_NOT", {{"IN", "LREAL#1.5", {"app.sys", 8, "Parameter"}}})}, {}},
       "app.sys:8: Parameter: parameter B.IN: a LREAL does not fit this generic input (ANY_BIT)"},
      {"fan-in",
       {{fb("A", "E_SR"), fb("B", "E_SR"), fb("C", "E_PERMIT")},
        {da("A.Q", "C.PERMIT"), da("B.Q", "C.PERMIT")}},
       "data input C.PERMIT already has a connection (from A.Q)"},
      {"bad literal",
       {{fb("A", "E_CTU", {{"PV", "seven", {"app.sys", 8, "Parameter"}}})}, {}},
       "app.sys:8: Parameter: parameter A.PV: 'seven' is not a valid UINT literal"},
      {"unknown parameter",
       {{fb("A", "E_CTU", {{"XX", "1", {"app.sys", 8, "Parameter"}}})}, {}},
       "has no data input 'XX'"},
      {"bad mapping",
       {{fb("A", "E_CTU", {}, "dev.NOPE")}, {}},
       "mapped to 'dev.NOPE', which is not a resource here"},
  };
  for (auto& c : cases) {
    Rig rig;
    auto r = rig.build(c.spec);
    ASSERT_FALSE(r) << c.what;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos)
        << c.what << ": " << r.error().message;
    EXPECT_TRUE(rig.res.blocks().empty()) << c.what << ": something was built";
  }
  // Unmapped, with no default resource.
  Device d("dev", true);
  Placement p;
  TypeLibrary t = jb::test::standard_types();
  auto r = build_network({{fb("A", "E_CTU")}, {}}, t, p);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not mapped to any resource"), std::string::npos);
}

}  // namespace
}  // namespace jb::rt
