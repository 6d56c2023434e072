// Service sequences (the <Service> of an .fbt) run as a block's unit tests (`jb test`): FORTE's
// own E_CTU and E_PERMIT files against this runtime's C++ blocks, and sequences written here
// for the failure messages, the value parsing and ST blocks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/service_sequence.hpp"
#include "jointblocks/runtime/type_registry.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::rt {
namespace {

using Kind = SequenceOutcome::Kind;
namespace fs = std::filesystem;

/// Each sequence of `service` on a fresh C++ block of `type`: name -> outcome.
std::map<std::string, SequenceOutcome> run_all(const TypeService& service,
                                               const std::string& type) {
  std::map<std::string, SequenceOutcome> out;
  for (const ServiceSequence& s : service.sequences) {
    auto h = BlockHarness::create(type, jb::blocks::standard_registry());
    EXPECT_TRUE(h) << (h ? "" : h.error().message);
    if (!h) continue;
    out[s.name] = run_sequence(service, s, **h);
  }
  return out;
}

/// Each sequence of an ST block's own file text on a fresh instance of that block: name ->
/// outcome (empty, with a failure recorded, if the text does not load).
std::map<std::string, SequenceOutcome> run_all_of_text(const char* fbt, const std::string& file) {
  std::map<std::string, SequenceOutcome> out;
  auto service = parse_service(fbt, file);
  EXPECT_TRUE(service) << (service ? "" : service.error().message);
  TypeLibrary types;
  auto tf = parse_type_file(fbt, file, types);
  EXPECT_TRUE(tf) << (tf ? "" : tf.error().message);
  if (!service || !tf) return out;
  const st::StType type{tf->name, file, tf->interface, tf->body, tf->arrays};
  for (const ServiceSequence& s : service->sequences) {
    auto block = st::make_block(type);
    EXPECT_TRUE(block) << (block ? "" : block.error().message);
    if (!block) continue;
    (*block)->set_identity(tf->name, tf->name);
    BlockHarness h(std::move(*block));
    out[s.name] = run_sequence(*service, s, h);
  }
  return out;
}

TEST(ServiceSequences, AssignmentsAsTheIdeWritesThem) {
  auto a = parse_assignments("PV:=5;Q:=FALSE; S := 'a;b$'c' ;");
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_EQ(a->size(), 3u);
  EXPECT_EQ((*a)[0], std::make_pair(std::string("PV"), std::string("5")));
  EXPECT_EQ((*a)[1], std::make_pair(std::string("Q"), std::string("FALSE")));
  EXPECT_EQ((*a)[2], std::make_pair(std::string("S"), std::string("'a;b$'c'")));
  EXPECT_TRUE(parse_assignments("")->empty());
  EXPECT_FALSE(parse_assignments("DT"));  // a description, not a value
}

TEST(ServiceSequences, FortesOwnECtuAndEPermitAgainstOurCppBlocks) {
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/events/E_CTU.fbt");
  auto ctu = load_service(test::external("iec61499/SystemTests/events/E_CTU.fbt"));
  ASSERT_TRUE(ctu) << ctu.error().message;
  ASSERT_EQ(ctu->sequences.size(), 3u);
  auto r = run_all(*ctu, "E_CTU");
  EXPECT_EQ(r["Initial Count-up"].kind, Kind::Passed) << r["Initial Count-up"].message;
  EXPECT_EQ(r["Count up with changing PV-values"].kind, Kind::Passed)
      << r["Count up with changing PV-values"].message;
  // This sequence expects R to leave Q as it was (TRUE after a count past PV = 0); the 4diac
  // library's own E_CTU (R: CV := 0; Q := FALSE;), which our C++ E_CTU follows
  // (StBlocks.FortesOwnBasicFbsRunFromTheirFilesAsOurCppBlocksDo), does not, and neither does
  // this file's own first transaction's reading. Its failure is the file's, and is named.
  EXPECT_EQ(r["Count up and reset with PV=0"].kind, Kind::Failed);
  EXPECT_EQ(r["Count up and reset with PV=0"].message,
            "transaction 3: expected RO with Q:=TRUE;CV:=0, got RO with Q:=FALSE;CV:=0");

  auto permit = load_service(test::external("iec61499/SystemTests/events/E_PERMIT.fbt"));
  ASSERT_TRUE(permit) << permit.error().message;
  auto p = run_all(*permit, "E_PERMIT");
  EXPECT_EQ(p["EventTerminationTest"].kind, Kind::Passed) << p["EventTerminationTest"].message;
  EXPECT_EQ(p["EventPropagationTest"].kind, Kind::Passed) << p["EventPropagationTest"].message;
  // A negative test: PERMIT:=true, and it expects nothing. It must fail, and does.
  EXPECT_EQ(p["Negative Test"].kind, Kind::Failed);
  EXPECT_EQ(p["Negative Test"].message, "transaction 1: expected no output event, got EO");
}

TEST(ServiceSequences, TimingSequencesThatDescribeAreSkippedWithTheReason) {
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/events/E_DELAY.fbt");
  auto delay = load_service(test::external("iec61499/SystemTests/events/E_DELAY.fbt"));
  ASSERT_TRUE(delay) << delay.error().message;
  for (const auto& [name, o] : run_all(*delay, "E_DELAY")) {
    EXPECT_EQ(o.kind, Kind::Skipped) << name;
    EXPECT_NE(o.message.find("Parameters=\"DT\" describe rather than give values"),
              std::string::npos)
        << o.message;
  }
  auto restart = load_service(test::external("iec61499/SystemTests/events/E_RESTART.fbt"));
  ASSERT_TRUE(restart) << restart.error().message;
  for (const auto& [name, o] : run_all(*restart, "E_RESTART")) {
    EXPECT_EQ(o.kind, Kind::Skipped) << name;
    EXPECT_NE(o.message.find("comes from the RESOURCE side"), std::string::npos) << o.message;
  }
}

const char* kCounterTest = R"(<?xml version="1.0" encoding="UTF-8"?>
<FBType Name="E_CTU">
  <InterfaceList/>
  <Service LeftInterface="FB interface" RightInterface="Runtime Environment">
    <ServiceSequence Name="counts">
      <ServiceTransaction>
        <InputPrimitive Event="CU" Interface="FB interface" Parameters="PV:=2;"/>
        <OutputPrimitive Event="CUO" Interface="FB interface" Parameters="Q:=FALSE;CV:=1;"/>
      </ServiceTransaction>
      <ServiceTransaction>
        <InputPrimitive Event="CU" Interface="FB interface" Parameters="PV:=2;"/>
        <OutputPrimitive Event="CUO" Interface="FB interface" Parameters="CV:=3;"/>
      </ServiceTransaction>
    </ServiceSequence>
    <ServiceSequence Name="event only">
      <ServiceTransaction>
        <InputPrimitive Event="R" Interface="FB interface"/>
        <OutputPrimitive Event="CUO" Interface="FB interface"/>
      </ServiceTransaction>
    </ServiceSequence>
    <ServiceSequence Name="no port">
      <ServiceTransaction>
        <InputPrimitive Event="CU" Interface="FB interface" Parameters="PRESET:=2;"/>
      </ServiceTransaction>
    </ServiceSequence>
    <ServiceSequence Name="bad value">
      <ServiceTransaction>
        <InputPrimitive Event="CU" Interface="FB interface" Parameters="PV:=-3;"/>
      </ServiceTransaction>
    </ServiceSequence>
    <ServiceSequence Name="no event">
      <ServiceTransaction>
        <InputPrimitive Event="COUNT" Interface="FB interface"/>
      </ServiceTransaction>
    </ServiceSequence>
    <ServiceSequence Name="a wrong value and a port it does not have">
      <ServiceTransaction>
        <InputPrimitive Event="CU" Interface="FB interface" Parameters="PV:=2;"/>
        <OutputPrimitive Event="CUO" Interface="FB interface" Parameters="CV:=9;NOPE:=1;"/>
      </ServiceTransaction>
    </ServiceSequence>
  </Service>
</FBType>
)";

TEST(ServiceSequences, AFailureSaysWhatWasExpectedAndWhatCame) {
  auto service = parse_service(kCounterTest, "counter_test.fbt");
  ASSERT_TRUE(service) << service.error().message;
  auto r = run_all(*service, "E_CTU");
  EXPECT_EQ(r["counts"].kind, Kind::Failed);
  EXPECT_EQ(r["counts"].message, "transaction 2: expected CUO with CV:=3, got CUO with CV:=2");
  EXPECT_EQ(r["event only"].message, "transaction 1: expected CUO, got RO");
  EXPECT_EQ(r["no port"].message,
            "counter_test.fbt:23: transaction 1: E_CTU has no data input PRESET");
  EXPECT_NE(r["bad value"].message.find("counter_test.fbt:28: transaction 1: PV:=-3: "),
            std::string::npos)
      << r["bad value"].message;
  EXPECT_EQ(r["no event"].message,
            "counter_test.fbt:33: transaction 1: E_CTU has no event input COUNT");
  // Every listed output is checked before any is compared: no throw, the port named.
  EXPECT_EQ(r["a wrong value and a port it does not have"].message,
            "counter_test.fbt:39: transaction 1: E_CTU has no data output NOPE");
}

TEST(ServiceSequences, AStructuredTextBlockAndItsFault) {
  // A basic FB from its text, with a sequence that passes, and one that divides by zero: the
  // block stops, the case fails with why, and nothing throws.
  const char* fbt = R"(<FBType Name="Div"><InterfaceList>
<EventInputs><Event Name="REQ"><With Var="A"/><With Var="B"/></Event></EventInputs>
<EventOutputs><Event Name="CNF"><With Var="Q"/></Event></EventOutputs>
<InputVars><VarDeclaration Name="A" Type="DINT"/><VarDeclaration Name="B" Type="DINT"/></InputVars>
<OutputVars><VarDeclaration Name="Q" Type="DINT"/></OutputVars></InterfaceList>
<SimpleFB><Algorithm Name="REQ"><ST Text="Q := A / B;"/></Algorithm></SimpleFB>
<Service LeftInterface="Div" RightInterface="RESOURCE">
<ServiceSequence Name="divides"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="Div" Parameters="A:=-7;B:=2;"/>
<OutputPrimitive Event="CNF" Interface="Div" Parameters="Q:=-3;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="by zero"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="Div" Parameters="A:=1;B:=0;"/>
<OutputPrimitive Event="CNF" Interface="Div" Parameters="Q:=0;"/></ServiceTransaction>
</ServiceSequence></Service></FBType>)";
  auto r = run_all_of_text(fbt, "Div.fbt");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r["divides"].kind, Kind::Passed) << r["divides"].message;
  EXPECT_EQ(r["by zero"].kind, Kind::Failed);
  EXPECT_NE(r["by zero"].message.find("transaction 1: the block stopped: algorithm REQ, line 1: "
                                      "division by zero"),
            std::string::npos)
      << r["by zero"].message;
}

TEST(ServiceSequences, NaNIsASequencesLiteralForRealsAndAnExpectedNaNIsMetByOne) {
  // IEC 61131-3 has no literal for a value that is not a number; a test of a guard against one
  // needs it. A sequence's NaN is one for REAL and LREAL ports only.
  const char* fbt = R"(<FBType Name="Pass"><InterfaceList>
<EventInputs><Event Name="REQ"><With Var="X"/><With Var="F"/><With Var="N"/></Event></EventInputs>
<EventOutputs><Event Name="CNF"><With Var="Y"/><With Var="G"/><With Var="ISNAN"/></Event></EventOutputs>
<InputVars><VarDeclaration Name="X" Type="LREAL"/><VarDeclaration Name="F" Type="REAL"/>
<VarDeclaration Name="N" Type="INT"/></InputVars>
<OutputVars><VarDeclaration Name="Y" Type="LREAL"/><VarDeclaration Name="G" Type="REAL"/>
<VarDeclaration Name="ISNAN" Type="BOOL"/></OutputVars></InterfaceList>
<SimpleFB><Algorithm Name="REQ"><ST Text="Y := X; G := F; ISNAN := X &lt;&gt; X;"/></Algorithm></SimpleFB>
<Service LeftInterface="Pass" RightInterface="RESOURCE">
<ServiceSequence Name="a NaN goes through"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="Pass" Parameters="X:=nan;F:=NaN;"/>
<OutputPrimitive Event="CNF" Interface="Pass" Parameters="Y:=NaN;G:=NaN;ISNAN:=TRUE;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="a number is no NaN"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="Pass" Parameters="X:=1.5;"/>
<OutputPrimitive Event="CNF" Interface="Pass" Parameters="Y:=NaN;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="an INT has no NaN"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="Pass" Parameters="N:=NaN;"/></ServiceTransaction>
</ServiceSequence></Service></FBType>)";
  auto r = run_all_of_text(fbt, "Pass.fbt");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r["a NaN goes through"].kind, Kind::Passed) << r["a NaN goes through"].message;
  EXPECT_EQ(r["a number is no NaN"].kind, Kind::Failed);
  EXPECT_EQ(r["a number is no NaN"].message.rfind("transaction 1: expected CNF with Y:=NaN, got "
                                                  "CNF with Y:=1.5",
                                                  0),
            0u)
      << r["a number is no NaN"].message;
  EXPECT_EQ(r["an INT has no NaN"].kind, Kind::Failed);
  EXPECT_NE(r["an INT has no NaN"].message.find("Pass.fbt:19: transaction 1: N:=NaN: "),
            std::string::npos)
      << r["an INT has no NaN"].message;
}

TEST(ServiceSequences, AGenericPortTakesTheTypeItsLiteralNames) {
  // F_MUX_2's K is ANY_INT, IN1, IN2 and OUT are ANY: a typed literal gives each its type, and
  // OUT's expected value is read as the type the block gave it (its inputs').
  const char* fbt = R"(<FBType Name="F_MUX_2"><InterfaceList/>
<Service LeftInterface="F_MUX_2" RightInterface="RESOURCE">
<ServiceSequence Name="picks by K"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=USINT#0;IN1:=INT#-5;IN2:=INT#7;"/>
<OutputPrimitive Event="CNF" Interface="F_MUX_2" Parameters="OUT:=-5;"/></ServiceTransaction>
<ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=USINT#1;"/>
<OutputPrimitive Event="CNF" Interface="F_MUX_2" Parameters="OUT:=7;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="strings too"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=UINT#1;IN1:='a';IN2:='b';"/>
<OutputPrimitive Event="CNF" Interface="F_MUX_2" Parameters="OUT:='b';"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="an untyped number"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="IN1:=5;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="a hash in a text, then an untyped value once typed"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=USINT#1;IN1:='x';IN2:='a#b';"/>
<OutputPrimitive Event="CNF" Interface="F_MUX_2" Parameters="OUT:='a#b';"/></ServiceTransaction>
<ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=0;"/>
<OutputPrimitive Event="CNF" Interface="F_MUX_2" Parameters="OUT:='x';"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="dates by their short prefix"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=USINT#0;IN1:=D#2024-01-31;IN2:=D#2024-02-01;"/>
<OutputPrimitive Event="CNF" Interface="F_MUX_2" Parameters="OUT:=D#2024-01-31;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="outside the generic type"><ServiceTransaction>
<InputPrimitive Event="REQ" Interface="F_MUX_2" Parameters="K:=LREAL#0.0;"/></ServiceTransaction>
</ServiceSequence></Service></FBType>)";
  auto service = parse_service(fbt, "mux.fbt");
  ASSERT_TRUE(service) << service.error().message;
  auto r = run_all(*service, "F_MUX_2");
  EXPECT_EQ(r["picks by K"].kind, Kind::Passed) << r["picks by K"].message;
  EXPECT_EQ(r["strings too"].kind, Kind::Passed) << r["strings too"].message;
  EXPECT_EQ(r["a hash in a text, then an untyped value once typed"].kind, Kind::Passed)
      << r["a hash in a text, then an untyped value once typed"].message;
  EXPECT_EQ(r["dates by their short prefix"].kind, Kind::Passed)
      << r["dates by their short prefix"].message;
  EXPECT_EQ(r["an untyped number"].message,
            "mux.fbt:15: transaction 1: IN1:=5: the port is generic (ANY): give the value its "
            "type, as INT#5, LREAL#0.5 or T#1s");
  EXPECT_EQ(r["outside the generic type"].message,
            "mux.fbt:29: transaction 1: K:=LREAL#0.0: the port is ANY_INT, which takes no LREAL");
}

TEST(ServiceSequences, PrimitivesOnAPlugDriveAndCheckTheAdaptersPorts) {
  // A basic FB with a plug P of an adapter written here: its sequence drives P's event in and
  // checks P's event out, naming P as the primitive's Interface.
  const fs::path dir =
      fs::temp_directory_path() / ("jb_service_sequences_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "Pair.adp")
      << "<AdapterType Name=\"Pair\"><InterfaceList>"
         "<EventInputs><Event Name=\"EI\"><With Var=\"DI\"/></Event></EventInputs>"
         "<EventOutputs><Event Name=\"EO\"><With Var=\"D0\"/></Event></EventOutputs>"
         "<InputVars><VarDeclaration Name=\"DI\" Type=\"INT\"/></InputVars>"
         "<OutputVars><VarDeclaration Name=\"D0\" Type=\"INT\"/></OutputVars>"
         "</InterfaceList></AdapterType>";
  const fs::path file = dir / "PlugUser.fbt";
  std::ofstream(file) << R"(<FBType Name="PlugUser"><InterfaceList>
<EventInputs><Event Name="EI"><With Var="I"/></Event></EventInputs>
<EventOutputs><Event Name="EO"><With Var="O"/></Event></EventOutputs>
<InputVars><VarDeclaration Name="I" Type="INT"/></InputVars>
<OutputVars><VarDeclaration Name="O" Type="INT"/></OutputVars>
<Plugs><AdapterDeclaration Name="P" Type="Pair"/></Plugs></InterfaceList>
<BasicFB><ECC><ECState Name="START"/>
<ECState Name="Send"><ECAction Algorithm="send" Output="P.EO"/></ECState>
<ECState Name="Take"><ECAction Algorithm="take" Output="EO"/></ECState>
<ECTransition Source="START" Destination="Send" Condition="EI"/>
<ECTransition Source="Send" Destination="START" Condition="1"/>
<ECTransition Source="START" Destination="Take" Condition="P.EI"/>
<ECTransition Source="Take" Destination="START" Condition="1"/></ECC>
<Algorithm Name="send"><ST Text="P.D0 := I + 1;"/></Algorithm>
<Algorithm Name="take"><ST Text="O := P.DI * 2;"/></Algorithm></BasicFB>
<Service LeftInterface="PlugUser" RightInterface="RESOURCE">
<ServiceSequence Name="through the plug">
<ServiceTransaction><InputPrimitive Event="EI" Interface="PlugUser" Parameters="I:=4;"/>
<OutputPrimitive Event="EO" Interface="P" Parameters="D0:=5;"/></ServiceTransaction>
<ServiceTransaction><InputPrimitive Event="EI" Interface="P" Parameters="DI:=9;"/>
<OutputPrimitive Event="EO" Interface="PlugUser" Parameters="O:=18;"/></ServiceTransaction>
</ServiceSequence>
<ServiceSequence Name="a wrong value on the plug">
<ServiceTransaction><InputPrimitive Event="EI" Interface="PlugUser" Parameters="I:=4;"/>
<OutputPrimitive Event="EO" Interface="P" Parameters="D0:=4;"/></ServiceTransaction>
</ServiceSequence></Service></FBType>)";
  auto service = load_service(file);
  ASSERT_TRUE(service) << service.error().message;
  TypeLoader loader({dir});
  TypeLibrary types;
  auto tf = loader.load_file(file, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto type = loader.st_type(*tf, file, types);
  ASSERT_TRUE(type) << type.error().message;
  std::map<std::string, SequenceOutcome> r;
  for (const ServiceSequence& s : service->sequences) {
    auto block = st::make_block(**type);
    ASSERT_TRUE(block) << block.error().message;
    (*block)->set_identity("PlugUser", "PlugUser");
    BlockHarness h(std::move(*block));
    r[s.name] = run_sequence(*service, s, h);
  }
  EXPECT_EQ(r["through the plug"].kind, Kind::Passed) << r["through the plug"].message;
  EXPECT_EQ(r["a wrong value on the plug"].message,
            "transaction 1: expected P.EO with P.D0:=4, got P.EO with P.D0:=5");
  fs::remove_all(dir);
}

TEST(ServiceSequences, ARecordingReplaysAsASequenceThatPasses) {
  auto table = parse_input_table("event,PV\nR\n# a comment\nCU,2\nCU,\nCU,\"2\"\nR\n", "in.csv");
  ASSERT_TRUE(table) << table.error().message;
  ASSERT_EQ(table->size(), 5u);
  EXPECT_EQ((*table)[1].values, (std::vector<std::pair<std::string, std::string>>{{"PV", "2"}}));
  EXPECT_TRUE((*table)[2].values.empty());  // an empty cell sets nothing
  EXPECT_EQ((*table)[4].line, 7);
  auto h = BlockHarness::create("E_CTU", jb::blocks::standard_registry());
  ASSERT_TRUE(h);
  auto seq = record_sequence("pinned", "E_CTU", *table, **h);
  ASSERT_TRUE(seq) << seq.error().message;
  ASSERT_EQ(seq->transactions.size(), 5u);
  EXPECT_EQ(seq->transactions[3].outputs[0].parameters, "Q:=TRUE;CV:=3;");
  // Into a file with an empty <Service/> (what `jb types --export` writes), one with none, and
  // one with sequences: each reads back with the sequence, which passes on a fresh block.
  for (const std::string& service :
       {std::string("  <Service Comment=\"implemented in C++\"/>\n"), std::string(),
        std::string("  <Service LeftInterface=\"E_CTU\" RightInterface=\"RESOURCE\">\n"
                    "    <ServiceSequence Name=\"other\"/>\n  </Service>\n")}) {
    const std::string fbt =
        "<?xml version=\"1.0\"?>\n<FBType Name=\"E_CTU\">\n"
        "  <InterfaceList/>\n" +
        service + "</FBType>\n";
    auto text = with_sequence(fbt, *seq, "E_CTU");
    ASSERT_TRUE(text) << text.error().message;
    auto back = parse_service(*text, "E_CTU.fbt");
    ASSERT_TRUE(back) << back.error().message << "\n" << *text;
    ASSERT_EQ(back->sequences.size(), service.find("other") != std::string::npos ? 2u : 1u);
    auto fresh = BlockHarness::create("E_CTU", jb::blocks::standard_registry());
    ASSERT_TRUE(fresh);
    const SequenceOutcome o = run_sequence(*back, back->sequences.back(), **fresh);
    EXPECT_EQ(o.kind, Kind::Passed) << o.message << "\n" << *text;
  }
  // A port the block does not have, and a table with no header: named by line.
  auto bad = parse_input_table("event,PRESET\nCU,3\n", "in.csv");
  ASSERT_TRUE(bad);
  auto fresh = BlockHarness::create("E_CTU", jb::blocks::standard_registry());
  ASSERT_TRUE(fresh);
  auto r = record_sequence("x", "E_CTU", *bad, **fresh);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "line 2: no data input PRESET");
  auto no_header = parse_input_table("CU,3\n", "in.csv");
  ASSERT_FALSE(no_header);
  EXPECT_NE(no_header.error().message.find("in.csv:1: the first line names the columns"),
            std::string::npos);
}

}  // namespace
}  // namespace jb::rt
