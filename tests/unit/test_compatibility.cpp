// What 4diac's files and FORTE's conventions ask of the runtime beyond the function library
// (docs/compatibility.md): communication IDs by their protocol, guard-only transitions, the
// IDE's error markers.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;

Value wstring(const char* text) {
  std::string err;
  Value v = Value::parse(*find_builtin_type("WSTRING"), std::string("\"") + text + "\"", err);
  EXPECT_TRUE(err.empty()) << err;
  return v;
}

TEST(Compatibility, AnIdOfAProtocolThisRuntimeDoesNotSpeakFailsInit) {
  EXPECT_EQ(unsupported_protocol("opc_ua[READ,1:/Objects/x]"), "opc_ua");
  EXPECT_EQ(unsupported_protocol("fbdk[].ip[225.0.0.1:61499]"), "");  // FORTE's IP layer: spoken
  EXPECT_EQ(unsupported_protocol("raw[].ip[127.0.0.1:61499]"), "");
  EXPECT_EQ(unsupported_protocol("fbdk[].opc[x]"), "fbdk");  // no other layer below fbdk[]
  EXPECT_EQ(unsupported_protocol("MQTT[tcp://localhost:1883, id, topic]"), "mqtt");
  EXPECT_EQ(unsupported_protocol("loc[Channel1]"), "");
  EXPECT_EQ(unsupported_protocol("225.0.0.1:61499"), "");  // FORTE's fbdk; here the bus
  EXPECT_EQ(unsupported_protocol("plain"), "");
  for (const char* type : {"PUBLISH_1", "SUBSCRIBE_1", "CLIENT_1", "SERVER_1"}) {
    auto h = BlockHarness::create(type, jb::blocks::standard_registry()).value();
    h->set("QI", Value::of(true));
    h->set("ID", wstring("http[localhost:8080/x]"));
    const auto out = h->fire("INIT");
    ASSERT_EQ(out.size(), 1u) << type;
    EXPECT_EQ(out[0].event, "INITO");
    EXPECT_FALSE(out[0]["QO"].as<bool>()) << type;
    EXPECT_NE(out[0]["STATUS"].as<std::string>().find("protocol 'http'"), std::string::npos)
        << out[0]["STATUS"].as<std::string>();
    // loc[] is this runtime's own bus.
    h->set("ID", wstring("loc[compat_test]"));
    EXPECT_TRUE(h->fire("INIT")[0]["QO"].as<bool>()) << type;
  }
}

TEST(Compatibility, AnIdOfFortesIpLayerThatCannotBeUsedSaysWhy) {
  const std::vector<std::pair<const char*, const char*>> cases = {
      {"fbdk[].ip[239.1.1.1]", "needs ADDR:PORT"},
      {"fbdk[].ip[127.0.0.1:99999]", "is not a port"},
      {"fbdk[].tcp[127.0.0.1:5000]", "fbdk[].ip[ADDR:PORT]"},
      {"raw[].ip[no.such.host:5000]", "is not an IPv4 address"}};
  for (const auto& [id, why] : cases) {
    auto h = BlockHarness::create("PUBLISH_1", jb::blocks::standard_registry()).value();
    h->set("QI", Value::of(true));
    h->set("ID", wstring(id));
    const auto out = h->fire("INIT");
    ASSERT_EQ(out.size(), 1u) << id;
    EXPECT_FALSE(out[0]["QO"].as<bool>()) << id;
    EXPECT_NE(out[0]["STATUS"].as<std::string>().find(why), std::string::npos)
        << id << ": " << out[0]["STATUS"].as<std::string>();
  }
}

/// A bus that carries messages of at most 32 bytes (Fast DDS's carries 8 192) and counts what
/// it was given to send.
struct SmallBus final : LocalCommBus {
  std::size_t max_message() const override { return 32; }
  void publish(const std::string& id, std::span<const std::byte> m) override {
    ++published;
    LocalCommBus::publish(id, m);
  }
  int published = 0;
};

TEST(Compatibility, AMessageOverTheBusesLimitIsRefusedWithAStatusNeverDroppedInSilence) {
  SmallBus bus;
  auto h = BlockHarness::create("PUBLISH_1", jb::blocks::standard_registry()).value();
  h->services().use_comm_bus(&bus);
  h->set("QI", Value::of(true));
  h->set("ID", wstring("small_bus"));
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  // "abc": [len 6]["STRING"][wire value] fits 32 bytes; 40 characters do not.
  h->set("SD_1", Value::of(std::string("abc")));
  auto ok = h->fire("REQ");
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_TRUE(ok[0]["QO"].as<bool>()) << ok[0]["STATUS"].as<std::string>();
  EXPECT_EQ(bus.published, 1);
  h->set("SD_1", Value::of(std::string(40, 'x')));
  auto refused = h->fire("REQ");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].event, "CNF");
  EXPECT_FALSE(refused[0]["QO"].as<bool>());
  const std::string status = refused[0]["STATUS"].as<std::string>();
  EXPECT_NE(status.find("over the bus's 32"), std::string::npos) << status;
  EXPECT_EQ(bus.published, 1);  // nothing given to the bus
}

TEST(Compatibility, APublishOfAnInputOfNoTypeIsRefusedWithAStatus) {
  // SD_1 is ANY, never connected nor set: nothing to encode. Then given a STRING after INIT, the
  // buffer sized at INIT for no type is sized again and the message goes.
  SmallBus bus;
  auto h = BlockHarness::create("PUBLISH_1", jb::blocks::standard_registry()).value();
  h->services().use_comm_bus(&bus);
  h->set("QI", Value::of(true));
  h->set("ID", wstring("untyped"));
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  auto refused = h->fire("REQ");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_FALSE(refused[0]["QO"].as<bool>());
  EXPECT_NE(refused[0]["STATUS"].as<std::string>().find("SD_1 has no type"), std::string::npos)
      << refused[0]["STATUS"].as<std::string>();
  EXPECT_EQ(bus.published, 0);
  h->set("SD_1", Value::of(std::string("abc")));
  auto sent = h->fire("REQ");
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_TRUE(sent[0]["QO"].as<bool>()) << sent[0]["STATUS"].as<std::string>();
  EXPECT_EQ(bus.published, 1);
}

TEST(Compatibility, APublishAskedToSendAfterItsResourceStoppedSaysSoInsteadOfCrashing) {
  // E_RESTART's STOP comes after every block's on_stop: a REQ then must not reach the bus's
  // publication, gone with the stop.
  SmallBus bus;
  auto h = BlockHarness::create("PUBLISH_1", jb::blocks::standard_registry()).value();
  h->services().use_comm_bus(&bus);
  h->set("QI", Value::of(true));
  h->set("ID", wstring("stopping"));
  h->set("SD_1", Value::of(2.5));
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  ASSERT_TRUE(h->fire("REQ")[0]["QO"].as<bool>());
  h->block().on_stop();
  auto after = h->fire("REQ");
  ASSERT_EQ(after.size(), 1u);
  EXPECT_FALSE(after[0]["QO"].as<bool>());
  EXPECT_EQ(after[0]["STATUS"].as<std::string>(), "not initialised");
  EXPECT_EQ(bus.published, 1);
}

TEST(Compatibility, AClientOfAnInputOfNoTypeIsRefusedWithAStatus) {
  // CLIENT_1_1: its RD_1 has no type either; the harness wires it, and CNF carries it (an
  // output of no type has no value to copy: it is left out of the wiring).
  SmallBus bus;
  auto h = BlockHarness::create("CLIENT_1_1", jb::blocks::standard_registry()).value();
  h->services().use_comm_bus(&bus);
  h->set("QI", Value::of(true));
  h->set("ID", wstring("untyped_client"));
  h->fire("INIT");
  auto refused = h->fire("REQ");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_FALSE(refused[0]["QO"].as<bool>());
  EXPECT_NE(refused[0]["STATUS"].as<std::string>().find("SD_1 has no type"), std::string::npos)
      << refused[0]["STATUS"].as<std::string>();
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("jb_compat_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(Compatibility, AGuardOnlyTransitionAndADanglingConnection) {
  TempDir dir;
  // A basic FB with a transition that has only a guard, as the IDE writes it ("[K = 1]"): REQ
  // takes START to S1 (K := K + 1), and then the eventless "[K = 1]" goes on to S2 (K := K + 10).
  std::ofstream(dir.path / "GUARDED.fbt") << R"(<?xml version="1.0" encoding="UTF-8"?>
<FBType Name="GUARDED"><InterfaceList>
<EventInputs><Event Name="REQ"/></EventInputs><EventOutputs><Event Name="CNF"><With Var="K"/></Event></EventOutputs>
<OutputVars><VarDeclaration Name="K" Type="INT"/></OutputVars></InterfaceList>
<BasicFB><ECC>
<ECState Name="START"/><ECState Name="S1"><ECAction Algorithm="ONE"/></ECState>
<ECState Name="S2"><ECAction Algorithm="TEN" Output="CNF"/></ECState>
<ECTransition Source="START" Destination="S1" Condition="REQ"/>
<ECTransition Source="S1" Destination="S2" Condition="[K = 1]"/>
<ECTransition Source="S2" Destination="START" Condition="1"/>
</ECC>
<Algorithm Name="ONE"><ST><![CDATA[K := K + 1;]]></ST></Algorithm>
<Algorithm Name="TEN"><ST><![CDATA[K := K + 10;]]></ST></Algorithm>
</BasicFB></FBType>)";
  // The application also holds a connection with no source: the IDE's marker of a deleted end.
  std::ofstream(dir.path / "t.sys") << R"(<?xml version="1.0"?>
<System Name="T"><Application Name="A"><SubAppNetwork>
<FB Name="S" Type="E_RESTART"/>
<FB Name="G" Type="GUARDED"/>
<EventConnections><Connection Source="S.COLD" Destination="G.REQ"/>
<Connection Source="" Destination="G.REQ"/></EventConnections>
</SubAppNetwork></Application>
<Device Name="D" Type="FORTE_PC"><Resource Name="R" Type="EMB_RES"><FBNetwork/></Resource></Device>
<Mapping From="A.S" To="D.R.S"/><Mapping From="A.G" To="D.R.G"/>
</System>)";
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  auto sys = System::load(dir.path / "t.sys", opt);
  ASSERT_TRUE(sys) << sys.error().message;
  Block* g = (*sys)->find("A.G");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->incoming_event_connections(), 1);  // S.COLD only
  (*sys)->start_manual();
  (*sys)->run_until_idle();
  EXPECT_EQ(*static_cast<const std::int16_t*>(g->data_output_storage(0)), 11);
  (*sys)->stop();
}

TEST(Compatibility, BothMappingFormsAndAPartlyMappedApplication) {
  TempDir dir;
  // X mapped as the IDE 2.x writes it (Device.Resource.FB, and again in the resource's
  // network), Y as 3.x does (Device.Resource: the resource's network names it A.Y), Z not at
  // all: X and Y run, Z and its connection are not deployed.
  std::ofstream(dir.path / "t.sys") << R"(<?xml version="1.0"?>
<System Name="T"><Application Name="A"><SubAppNetwork>
<FB Name="X" Type="E_CTU"><Parameter Name="PV" Value="1"/></FB>
<FB Name="Y" Type="E_CTU"/>
<FB Name="Z" Type="E_CTU"/>
<EventConnections><Connection Source="X.CUO" Destination="Z.CU"/></EventConnections>
</SubAppNetwork></Application>
<Device Name="D" Type="FORTE_PC"><Resource Name="R" Type="EMB_RES"><FBNetwork>
<FB Name="START" Type="E_RESTART"/><FB Name="X" Type="E_CTU"/>
<EventConnections><Connection Source="START.COLD" Destination="X.CU"/>
<Connection Source="START.COLD" Destination="A.Y.CU"/></EventConnections>
</FBNetwork></Resource></Device>
<Mapping From="A.X" To="D.R.X"/><Mapping From="A.Y" To="D.R"/>
</System>)";
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  auto sys = System::load(dir.path / "t.sys", opt);
  ASSERT_TRUE(sys) << sys.error().message;
  EXPECT_EQ((*sys)->find("A.Z"), nullptr);
  (*sys)->start_manual();
  (*sys)->run_until_idle();
  for (const char* b : {"A.X", "A.Y"}) {
    Block* blk = (*sys)->find(b);
    ASSERT_NE(blk, nullptr) << b;
    const int cv = blk->interface().find_data_output("CV");
    EXPECT_EQ(*static_cast<const std::uint16_t*>(blk->data_output_storage(cv)), 1) << b;
  }
  (*sys)->stop();
}

TEST(Compatibility, TheUtilsLibrarysArrayAndSelectionBlocks) {
  // SET_AT_INDEX: element 1 (from 0) of an ARRAY [1..3] OF INT replaced; past the end, QO FALSE.
  const auto array = std::shared_ptr<DataType>(
      DataType::make_array("ARRAY [1..3] OF INT", find_builtin_type("INT"), 1, 3));
  std::string err;
  Value a = Value::parse(*array, "[10, 20, 30]", err);
  ASSERT_TRUE(err.empty()) << err;
  auto set = BlockHarness::create("SET_AT_INDEX", jb::blocks::standard_registry()).value();
  set->set("IN_ARRAY", a);
  set->set("INDEX", Value::of(std::uint16_t{1}));
  set->set("VALUE", Value::of(std::int16_t{-5}));
  auto out = set->fire("REQ");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0]["QO"].as<bool>());
  EXPECT_EQ(array->format(out[0]["OUT_ARRAY"].data()), "[10, -5, 30]");
  set->set("INDEX", Value::of(std::uint16_t{3}));
  EXPECT_FALSE(set->fire("REQ")[0]["QO"].as<bool>());
  // F_SEL_E_3: the event names the input.
  auto sel = BlockHarness::create("F_SEL_E_3", jb::blocks::standard_registry()).value();
  for (int k = 0; k < 3; ++k)
    sel->set("IN" + std::to_string(k), Value::of(static_cast<std::int32_t>(100 + k)));
  EXPECT_EQ(sel->fire("REQ2")[0]["OUT"].as<std::int32_t>(), 102);
  EXPECT_EQ(sel->fire("REQ0")[0]["OUT"].as<std::int32_t>(), 100);
  // F_MUX_2_2: EI2 copies the second group; QO and STATUS say it matched.
  auto mux = BlockHarness::create("F_MUX_2_2", jb::blocks::standard_registry()).value();
  mux->set("IN_1_1", Value::of(1.0));
  mux->set("IN_1_2", Value::of(true));
  mux->set("IN_2_1", Value::of(2.0));
  mux->set("IN_2_2", Value::of(false));
  const auto m = mux->fire("EI2");
  EXPECT_EQ(m[0]["OUT_1"].as<double>(), 2.0);
  EXPECT_FALSE(m[0]["OUT_2"].as<bool>());
  EXPECT_TRUE(m[0]["QO"].as<bool>());
  EXPECT_EQ(m[0]["STATUS"].as<std::string>(), "OK");
}

TEST(Compatibility, PublAndSublMeetInTheProcessByTheirId) {
  TempDir dir;
  std::ofstream(dir.path / "t.sys") << R"(<?xml version="1.0"?>
<System Name="T"><Application Name="A"><SubAppNetwork>
<FB Name="S" Type="E_RESTART"/>
<FB Name="P" Type="PUBL_1"><Parameter Name="ID" Value="&quot;compat_publ&quot;"/><Parameter Name="SD_1" Value="DINT#42"/></FB>
<FB Name="U" Type="SUBL_1"><Parameter Name="ID" Value="&quot;compat_publ&quot;"/></FB>
<FB Name="D" Type="DINT2DINT"/>
<EventConnections><Connection Source="S.COLD" Destination="U.INIT"/>
<Connection Source="U.INITO" Destination="P.INIT"/><Connection Source="P.INITO" Destination="P.REQ"/>
<Connection Source="U.IND" Destination="D.REQ"/></EventConnections>
<DataConnections><Connection Source="U.RD_1" Destination="D.IN"/></DataConnections>
</SubAppNetwork></Application>
<Device Name="D" Type="FORTE_PC"><Resource Name="R" Type="EMB_RES"><FBNetwork/></Resource></Device>
<Mapping From="A.S" To="D.R"/><Mapping From="A.P" To="D.R"/><Mapping From="A.U" To="D.R"/><Mapping From="A.D" To="D.R"/>
</System>)";
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  auto sys = System::load(dir.path / "t.sys", opt);
  ASSERT_TRUE(sys) << sys.error().message;
  (*sys)->start_manual();
  (*sys)->run_until_idle();
  Block* d = (*sys)->find("A.D");
  EXPECT_EQ(*static_cast<const std::int32_t*>(d->data_output_storage(0)), 42);
  (*sys)->stop();
}

}  // namespace
}  // namespace jb::rt
