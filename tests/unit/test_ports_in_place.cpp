// Ports read or written in place of their connection's value (docs/runtime.md, "Ports in
// place"): where a block's code may use the channel itself, and that the values every block sees
// are still those of IEC 61499's sampling and publishing, event for event, where it may not.
// The expected values are worked out by hand from the standard's semantics (an input holds what
// its connection held when an event WITH it arrived; a connection holds what its output was when
// an event WITH it was emitted).
#include <gtest/gtest.h>

#include "jointblocks/runtime/system.hpp"
#include "scratch_project.hpp"

namespace jb::rt {
namespace {

/// The system `network` in the scratch project (the test fails where it does not load).
std::unique_ptr<System> load(const test::ScratchProject& p, const std::string& network,
                             const std::vector<std::string>& fbs) {
  auto s = p.load(network, fbs);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? std::move(*s) : nullptr;
}

/// Sends event input `event` of `fb` and runs until nothing is left to do.
void fire(System& s, const char* fb, const char* event) {
  Block* b = s.find(std::string("App.") + fb);
  ASSERT_NE(b, nullptr) << fb;
  const int e = b->interface().find_event_input(event);
  ASSERT_GE(e, 0) << event;
  b->resource()->enqueue(EventTarget{b, static_cast<std::uint32_t>(e)});
  s.run_until_idle();
}

template <class T>
T output(System& s, const char* fb, const char* port) {
  Block* b = s.find(std::string("App.") + fb);
  return *static_cast<const T*>(b->data_output_storage(b->interface().find_data_output(port)));
}

template <class T>
void set_input(System& s, const char* fb, const char* port, T v) {
  Block* b = s.find(std::string("App.") + fb);
  *static_cast<T*>(b->data_input_storage(b->interface().find_data_input(port))) = v;
}

bool input_in_place(System& s, const char* fb, const char* port) {
  Block* b = s.find(std::string("App.") + fb);
  const int i = b->interface().find_data_input(port);
  return b->input_channel(i) != nullptr && b->data_input_storage(i) == b->input_channel(i)->data();
}

bool output_in_place(System& s, const char* fb, const char* port) {
  Block* b = s.find(std::string("App.") + fb);
  const int o = b->interface().find_data_output(port);
  return b->output_channel(o) != nullptr &&
         b->data_output_storage(o) == b->output_channel(o)->data();
}

const char* kOneInOneOut =
    "<EventInputs><Event Name=\"REQ\"><With Var=\"N\"/></Event></EventInputs>"
    "<EventOutputs><Event Name=\"CNF\"><With Var=\"Q\"/></Event></EventOutputs>"
    "<InputVars><VarDeclaration Name=\"N\" Type=\"DINT\"/></InputVars>"
    "<OutputVars><VarDeclaration Name=\"Q\" Type=\"DINT\"/></OutputVars>";

std::string simple(const std::string& algorithms) {
  return "<SimpleFB>" + algorithms + "</SimpleFB>";
}
std::string algorithm(const std::string& name, const std::string& st) {
  return "<Algorithm Name=\"" + name + "\"><ST Text=\"" + st + "\"/></Algorithm>";
}

TEST(PortsInPlace, AGenericFunctionReadsAndWritesItsConnectionsAndAddsAsIec) {
  // SRC (Q := N * 2) -> F_ADD (IN2 = DINT#1) -> DST (Q := N * 2). N = 20: 40, 41, 82.
  test::ScratchProject p("ports_in_place");
  p.type("Double", kOneInOneOut, simple(algorithm("REQ", "Q := N * 2;")));
  auto s = load(
      p,
      "<FB Name=\"SRC\" Type=\"Double\"/><FB Name=\"ADD\" Type=\"F_ADD\"><Parameter Name=\"IN2\" "
      "Value=\"DINT#1\"/></FB><FB Name=\"DST\" Type=\"Double\"/>"
      "<EventConnections><Connection Source=\"SRC.CNF\" Destination=\"ADD.REQ\"/>"
      "<Connection Source=\"ADD.CNF\" Destination=\"DST.REQ\"/></EventConnections>"
      "<DataConnections><Connection Source=\"SRC.Q\" Destination=\"ADD.IN1\"/>"
      "<Connection Source=\"ADD.OUT\" Destination=\"DST.N\"/></DataConnections>",
      {"SRC", "ADD", "DST"});
  ASSERT_TRUE(s);
  EXPECT_TRUE(input_in_place(*s, "ADD", "IN1"));
  EXPECT_TRUE(output_in_place(*s, "ADD", "OUT"));
  EXPECT_TRUE(input_in_place(*s, "DST", "N"));  // a user's block too
  set_input<std::int32_t>(*s, "SRC", "N", 20);
  fire(*s, "SRC", "REQ");
  EXPECT_EQ(output<std::int32_t>(*s, "ADD", "OUT"), 41);
  EXPECT_EQ(output<std::int32_t>(*s, "DST", "Q"), 82);
  set_input<std::int32_t>(*s, "SRC", "N", -3);
  fire(*s, "SRC", "REQ");
  EXPECT_EQ(output<std::int32_t>(*s, "DST", "Q"), -10);  // (-6 + 1) * 2
}

TEST(PortsInPlace, AFunctionRunsAlikeWhetherItsEventFindsTheQueueEmptyOrNot) {
  // SRC (N = 5: 10) -> E_SPLIT -> A1 (+ 1) and A2 (+ 2), then B1 (A1 + 100), B2 (A2 + 200).
  // A1 runs with A2's event waiting, and its own goes behind it: the other way of pushing.
  test::ScratchProject p("ports_in_place");
  p.type("Double", kOneInOneOut, simple(algorithm("REQ", "Q := N * 2;")));
  auto add = [](const char* name, const char* in2) {
    return std::string("<FB Name=\"") + name +
           "\" Type=\"F_ADD\"><Parameter Name=\"IN2\" Value=\"" + in2 + "\"/></FB>";
  };
  auto s = load(p,
                "<FB Name=\"SRC\" Type=\"Double\"/><FB Name=\"SPLIT\" Type=\"E_SPLIT\"/>" +
                    add("A1", "DINT#1") + add("A2", "DINT#2") + add("B1", "DINT#100") +
                    add("B2", "DINT#200") +
                    "<EventConnections><Connection Source=\"SRC.CNF\" Destination=\"SPLIT.EI\"/>"
                    "<Connection Source=\"SPLIT.EO1\" Destination=\"A1.REQ\"/>"
                    "<Connection Source=\"SPLIT.EO2\" Destination=\"A2.REQ\"/>"
                    "<Connection Source=\"A1.CNF\" Destination=\"B1.REQ\"/>"
                    "<Connection Source=\"A2.CNF\" Destination=\"B2.REQ\"/></EventConnections>"
                    "<DataConnections><Connection Source=\"SRC.Q\" Destination=\"A1.IN1\"/>"
                    "<Connection Source=\"SRC.Q\" Destination=\"A2.IN1\"/>"
                    "<Connection Source=\"A1.OUT\" Destination=\"B1.IN1\"/>"
                    "<Connection Source=\"A2.OUT\" Destination=\"B2.IN1\"/></DataConnections>",
                {"SRC", "SPLIT", "A1", "A2", "B1", "B2"});
  ASSERT_TRUE(s);
  set_input<std::int32_t>(*s, "SRC", "N", 5);
  fire(*s, "SRC", "REQ");
  EXPECT_EQ(output<std::int32_t>(*s, "A1", "OUT"), 11);
  EXPECT_EQ(output<std::int32_t>(*s, "A2", "OUT"), 12);
  EXPECT_EQ(output<std::int32_t>(*s, "B1", "OUT"), 111);
  EXPECT_EQ(output<std::int32_t>(*s, "B2", "OUT"), 212);
  set_input<std::int32_t>(*s, "SRC", "N", -50);
  fire(*s, "SRC", "REQ");
  EXPECT_EQ(output<std::int32_t>(*s, "B1", "OUT"), 1);    // -100 + 1 + 100
  EXPECT_EQ(output<std::int32_t>(*s, "B2", "OUT"), 102);  // -100 + 2 + 200
}

TEST(PortsInPlace, AnInputTheCodeWritesKeepsItsOwnCopy) {
  // SRC.Q fans out to B1.N and B2.N; Bump writes its input (N := N + 1). B1 runs first: were
  // its N the connection itself, B2 would read 11 and give 12. Each must see SRC's 10.
  test::ScratchProject p("ports_in_place");
  p.type("Double", kOneInOneOut, simple(algorithm("REQ", "Q := N * 2;")));
  p.type("Bump", kOneInOneOut, simple(algorithm("REQ", "N := N + 1; Q := N;")));
  auto s = load(p,
                "<FB Name=\"SRC\" Type=\"Double\"/><FB Name=\"B1\" Type=\"Bump\"/>"
                "<FB Name=\"B2\" Type=\"Bump\"/>"
                "<EventConnections><Connection Source=\"SRC.CNF\" Destination=\"B1.REQ\"/>"
                "<Connection Source=\"B1.CNF\" Destination=\"B2.REQ\"/></EventConnections>"
                "<DataConnections><Connection Source=\"SRC.Q\" Destination=\"B1.N\"/>"
                "<Connection Source=\"SRC.Q\" Destination=\"B2.N\"/></DataConnections>",
                {"SRC", "B1", "B2"});
  ASSERT_TRUE(s);
  EXPECT_FALSE(input_in_place(*s, "B1", "N"));
  set_input<std::int32_t>(*s, "SRC", "N", 5);
  fire(*s, "SRC", "REQ");
  EXPECT_EQ(output<std::int32_t>(*s, "B1", "Q"), 11);
  EXPECT_EQ(output<std::int32_t>(*s, "B2", "Q"), 11);
  EXPECT_EQ(output<std::int32_t>(*s, "SRC", "Q"), 10);
}

TEST(PortsInPlace, AnInputNotEveryEventSamplesHoldsWhatItsLastSampleSaw) {
  // Hold: REQ samples N (Q := N), SHOW samples nothing (Q := N + 0 reads the N of the last REQ).
  // SRC gives 2 to Hold's REQ, then 8 with its event going elsewhere: SHOW must still say 2.
  test::ScratchProject p("ports_in_place");
  p.type("Double", kOneInOneOut, simple(algorithm("REQ", "Q := N * 2;")));
  p.type("Hold",
         "<EventInputs><Event Name=\"REQ\"><With Var=\"N\"/></Event><Event Name=\"SHOW\"/>"
         "</EventInputs><EventOutputs><Event Name=\"CNF\"><With Var=\"Q\"/></Event>"
         "<Event Name=\"SHOWO\"><With Var=\"Q\"/></Event></EventOutputs>"
         "<InputVars><VarDeclaration Name=\"N\" Type=\"DINT\"/></InputVars>"
         "<OutputVars><VarDeclaration Name=\"Q\" Type=\"DINT\"/></OutputVars>",
         simple(algorithm("REQ", "Q := N;") + algorithm("SHOW", "Q := N + 0;")));
  auto s =
      load(p,
           "<FB Name=\"SRC\" Type=\"Double\"/><FB Name=\"H\" Type=\"Hold\"/>"
           "<FB Name=\"SW\" Type=\"E_SWITCH\"/>"
           "<EventConnections><Connection Source=\"SRC.CNF\" Destination=\"SW.EI\"/>"
           "<Connection Source=\"SW.EO0\" Destination=\"H.REQ\"/></EventConnections>"
           "<DataConnections><Connection Source=\"SRC.Q\" Destination=\"H.N\"/></DataConnections>",
           {"SRC", "H", "SW"});
  ASSERT_TRUE(s);
  EXPECT_FALSE(input_in_place(*s, "H", "N"));
  set_input<std::int32_t>(*s, "SRC", "N", 1);
  fire(*s, "SRC", "REQ");  // SW.G FALSE: EO0 -> H.REQ samples 2
  EXPECT_EQ(output<std::int32_t>(*s, "H", "Q"), 2);
  set_input<bool>(*s, "SW", "G", true);  // SRC's next event goes to EO1: H is not told
  set_input<std::int32_t>(*s, "SRC", "N", 4);
  fire(*s, "SRC", "REQ");
  fire(*s, "H", "SHOW");
  EXPECT_EQ(output<std::int32_t>(*s, "H", "Q"), 2);
}

TEST(PortsInPlace, AnOutputAnEventChangesWithoutPublishingItStaysPublishedByCopy) {
  // Two: REQ (Q := Q + 1, CNF WITH Q) and SET (Q := Q + 100, SETO WITH nothing). R samples Q on
  // SETO: it must read the Q of the last CNF (1), not the 101 that SET made and never published.
  test::ScratchProject p("ports_in_place");
  p.type("Two",
         "<EventInputs><Event Name=\"REQ\"/><Event Name=\"SET\"/></EventInputs>"
         "<EventOutputs><Event Name=\"CNF\"><With Var=\"Q\"/></Event><Event Name=\"SETO\"/>"
         "</EventOutputs><OutputVars><VarDeclaration Name=\"Q\" Type=\"DINT\"/></OutputVars>",
         simple(algorithm("REQ", "Q := Q + 1;") + algorithm("SET", "Q := Q + 100;")));
  p.type("Copy", kOneInOneOut, simple(algorithm("REQ", "Q := N + 0;")));
  auto s =
      load(p,
           "<FB Name=\"T\" Type=\"Two\"/><FB Name=\"R\" Type=\"Copy\"/>"
           "<EventConnections><Connection Source=\"T.SETO\" Destination=\"R.REQ\"/>"
           "</EventConnections>"
           "<DataConnections><Connection Source=\"T.Q\" Destination=\"R.N\"/></DataConnections>",
           {"T", "R"});
  ASSERT_TRUE(s);
  EXPECT_FALSE(output_in_place(*s, "T", "Q"));
  EXPECT_TRUE(input_in_place(*s, "R", "N"));
  fire(*s, "T", "REQ");
  fire(*s, "T", "SET");
  EXPECT_EQ(output<std::int32_t>(*s, "T", "Q"), 101);
  EXPECT_EQ(output<std::int32_t>(*s, "R", "Q"), 1);
}

TEST(PortsInPlace, AnOutputOfCodeThatCanFaultIsPublishedByCopy) {
  // Q := X[K] faults for K out of bounds, after which the block stops with Q not published: an
  // output written in place would hand its connection whatever the failed statement stored.
  test::ScratchProject p("ports_in_place");
  p.type("Pick",
         "<EventInputs><Event Name=\"REQ\"><With Var=\"K\"/></Event></EventInputs>"
         "<EventOutputs><Event Name=\"CNF\"><With Var=\"Q\"/></Event></EventOutputs>"
         "<InputVars><VarDeclaration Name=\"K\" Type=\"DINT\"/></InputVars>"
         "<OutputVars><VarDeclaration Name=\"Q\" Type=\"DINT\"/></OutputVars>",
         "<SimpleFB><InternalVars><VarDeclaration Name=\"X\" Type=\"DINT\" ArraySize=\"3\" "
         "InitialValue=\"[7, 8, 9]\"/></InternalVars>" +
             algorithm("REQ", "Q := X[K];") + "</SimpleFB>");
  p.type("Copy", kOneInOneOut, simple(algorithm("REQ", "Q := N + 0;")));
  auto s =
      load(p,
           "<FB Name=\"P\" Type=\"Pick\"/><FB Name=\"R\" Type=\"Copy\"/>"
           "<EventConnections><Connection Source=\"P.CNF\" Destination=\"R.REQ\"/>"
           "</EventConnections>"
           "<DataConnections><Connection Source=\"P.Q\" Destination=\"R.N\"/></DataConnections>",
           {"P", "R"});
  ASSERT_TRUE(s);
  EXPECT_FALSE(output_in_place(*s, "P", "Q"));
  set_input<std::int32_t>(*s, "P", "K", 2);
  fire(*s, "P", "REQ");
  EXPECT_EQ(output<std::int32_t>(*s, "R", "Q"), 9);
}

}  // namespace
}  // namespace jb::rt
