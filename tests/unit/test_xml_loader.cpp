// The XML loader against real files written by the 4diac IDE (JB_EXTERNAL_DATA/iec61499) and the
// project's own test systems: parsing, interfaces, composites, systems, and every error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = test::external("iec61499");
const fs::path kData = fs::path(JB_TESTS_DIR) / "data";

Value output(Block* b, const char* port) {
  const int o = b->interface().find_data_output(port);
  Value v(b->data_output_type(o));
  v.type()->copy(v.data(), b->data_output_storage(o));
  return v;
}

TEST(XmlLoader, EveryTypeFileOfThe4diacIdeParses) {
  JB_REQUIRE_EXTERNAL("iec61499");
  TypeLoader loader({kShared});
  int parsed = 0;
  bool saw_e_ldu = false;
  for (const auto& entry : fs::recursive_directory_iterator(kShared)) {
    const auto ext = entry.path().extension();
    if (ext != ".fbt" && ext != ".adp" && ext != ".dtp") continue;
    TypeLibrary types;
    auto tf = loader.load_file(entry.path(), types);
    EXPECT_TRUE(tf) << entry.path() << ": " << (tf ? "" : tf.error().message);
    if (tf && entry.path().filename() == "E_LDU.fbt") {
      saw_e_ldu = true;
      // Its ports use VSTYLE, a data type no file here defines: the interface loads with a
      // stand-in type that refuses values.
      const DataType* vstyle = types.find_data_type("VSTYLE");
      ASSERT_NE(vstyle, nullptr);
      EXPECT_TRUE(vstyle->unresolved());
      EXPECT_NE(vstyle->parse("1", nullptr).find("data type 'VSTYLE' is not defined"),
                std::string::npos);
    }
    ++parsed;
  }
  EXPECT_GT(parsed, 100);
  EXPECT_TRUE(saw_e_ldu);
}

TEST(XmlLoader, BuiltInStandardBlocksHaveThe4diacInterfaces) {
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests");
  // The IDE's own .fbt files for the standard event blocks and IEC 61131-3 functions are the
  // reference for names, types and WITH associations.
  int compared = 0;
  std::vector<fs::path> files;
  for (const char* dir : {"events", "iec61131-3", "net"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kShared / "SystemTests" / dir))
      files.push_back(entry.path());
  }
  std::vector<std::string> names_compared;
  for (const fs::path& path : files) {
    if (path.extension() != ".fbt") continue;
    const std::string name = path.stem().string();
    if (!jb::blocks::standard_registry().contains(name)) continue;
    // The function library's types are test_function_library's (against both IDE libraries,
    // and behind a file of another interface, the file's).
    if (jb::blocks::standard_registry().st_type(name)) continue;
    names_compared.push_back(name);
    TypeLibrary types;
    auto tf = load_type_file(path, types);
    ASSERT_TRUE(tf) << tf.error().message;
    auto made = jb::blocks::standard_registry().create(name);
    ASSERT_TRUE(made);
    const BlockInterface& ours = (*made)->interface();
    const BlockInterface& ref = tf->interface;
    auto names = [](const auto& ports) {
      std::vector<std::string> out;
      for (const auto& p : ports) out.push_back(p.name);
      return out;
    };
    EXPECT_EQ(names(ours.event_inputs), names(ref.event_inputs)) << name;
    EXPECT_EQ(names(ours.event_outputs), names(ref.event_outputs)) << name;
    EXPECT_EQ(names(ours.data_inputs), names(ref.data_inputs)) << name;
    EXPECT_EQ(names(ours.data_outputs), names(ref.data_outputs)) << name;
    for (std::size_t i = 0; i < std::min(ours.data_inputs.size(), ref.data_inputs.size()); ++i) {
      EXPECT_EQ(ours.data_inputs[i].type->name(), ref.data_inputs[i].type->name()) << name;
    }
    for (std::size_t i = 0; i < std::min(ours.event_inputs.size(), ref.event_inputs.size()); ++i) {
      EXPECT_EQ(ours.event_inputs[i].with, ref.event_inputs[i].with)
          << name << "." << ours.event_inputs[i].name;
    }
    for (std::size_t i = 0; i < std::min(ours.event_outputs.size(), ref.event_outputs.size());
         ++i) {
      EXPECT_EQ(ours.event_outputs[i].with, ref.event_outputs[i].with)
          << name << "." << ours.event_outputs[i].name;
    }
    ++compared;
  }
  EXPECT_GE(compared, 20);
  // The generic communication blocks of every shape the IDE ships: PUBLISH_n, SUBSCRIBE_n,
  // CLIENT_n / SERVER_n (n each way), CLIENT_m_n / SERVER_m_n (m SD inputs, n RD outputs).
  for (const char* name : {"E_CTU", "PUBLISH_3", "SUBSCRIBE_21", "CLIENT_0", "CLIENT_3",
                           "CLIENT_3_2", "CLIENT_0_21", "SERVER_1", "SERVER_3_5", "SERVER_4_1"}) {
    EXPECT_NE(std::find(names_compared.begin(), names_compared.end(), name), names_compared.end())
        << name;
  }
}

TEST(XmlLoader, Composites4diacAndOwnRunWithTimers) {
  JB_REQUIRE_EXTERNAL("iec61499/E_TRAIN.fbt");
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  opt.type_path = {kShared};  // E_TRAIN.fbt
  auto sys = System::load(kData / "train.sys", opt);
  ASSERT_TRUE(sys) << sys.error().message;
  (*sys)->start_manual();
  (*sys)->devices()[0]->timers().advance(Time{100'000'000});
  (*sys)->run_until_idle();
  EXPECT_EQ(output((*sys)->find("App.Count"), "CV").as<std::uint16_t>(), 3);
  EXPECT_EQ(output((*sys)->find("App.Twice.Ctr"), "CV").as<std::uint16_t>(), 6);
}

TEST(XmlLoader, ALoadWithoutARegistryIsRefusedNamingTheFileAndWhatIsMissing) {
  // The runtime core has no block type of its own: a load that names no registry runs nothing.
  const auto sys = System::load(kData / "two_devices.sys", SystemOptions{});
  ASSERT_FALSE(sys);
  EXPECT_NE(sys.error().message.find("two_devices.sys"), std::string::npos);
  EXPECT_NE(sys.error().message.find("SystemOptions::registry is not set"), std::string::npos)
      << sys.error().message;
  const auto check = System::check_unmapped(kData / "two_devices.sys", SystemOptions{});
  ASSERT_FALSE(check);
  EXPECT_NE(check.error().message.find("SystemOptions::registry"), std::string::npos);
}

TEST(XmlLoader, SeveralResourcesAndDevicesInOneProcess) {
  auto sys = System::load(kData / "two_devices.sys", jb::test::standard_options());
  ASSERT_TRUE(sys) << sys.error().message;
  EXPECT_EQ((*sys)->resources().size(), 3u);
  (*sys)->start();
  for (int i = 0; i < 400 && output((*sys)->find("App.Hits"), "CV").as<std::uint16_t>() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  (*sys)->stop();
  EXPECT_EQ(output((*sys)->find("App.Src"), "CV").as<std::uint16_t>(), 10);
  EXPECT_EQ(output((*sys)->find("App.Hits"), "CV").as<std::uint16_t>(), 1);
  EXPECT_EQ(output((*sys)->find("App.Far"), "CV").as<std::uint16_t>(), 10);
}

TEST(XmlLoader, ClientAndServerCarryDataBothWays) {
  // CLIENT_2_1 -> SERVER_1_2 across two devices: two values there, one back, twice.
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  auto sys = System::load(kData / "client_server.sys", opt);
  ASSERT_TRUE(sys) << sys.error().message;
  (*sys)->start_manual();
  Block* server = (*sys)->find("App.Server");
  Block* client = (*sys)->find("App.Client");
  ASSERT_EQ(server->interface().data_inputs.size(), 3u);   // QI, ID, SD_1
  ASSERT_EQ(server->interface().data_outputs.size(), 4u);  // QO, STATUS, RD_1, RD_2
  EXPECT_EQ(output(server, "RD_1").as<std::uint16_t>(), 5);
  EXPECT_EQ(output(server, "RD_2").as<std::uint16_t>(), 9);
  EXPECT_EQ(output((*sys)->find("App.Answered"), "CV").as<std::uint16_t>(), 2);
  // The second reply carries the server's count after the second request.
  EXPECT_EQ(output(client, "RD_1").as<std::uint16_t>(), 2);
  EXPECT_TRUE(output(client, "QO").as<bool>());
  EXPECT_EQ(output((*sys)->find("App.Replies"), "CV").as<std::uint16_t>(), 2);
}

TEST(XmlLoader, SkillsSysNamesTheTypeItCannotRun) {
  JB_REQUIRE_EXTERNAL("iec61499/Skills.sys");
  auto sys = System::load(kShared / "Skills.sys", jb::test::standard_options());
  ASSERT_FALSE(sys);
  // Its skill types are in the skills example project beside it; one of them uses an OPC UA
  // service FB of that project's own FORTE, which this runtime does not have.
  EXPECT_NE(sys.error().message.find("SServer.sub:82: FB \"String2LocalizedText\""),
            std::string::npos)
      << sys.error().message;
  EXPECT_NE(sys.error().message.find("is a service interface FB with no C++ implementation"),
            std::string::npos);
}

/// A folder of this test process's own: ctest runs tests in parallel, each in a process, and two
/// writing one t.sys read each other's (seen in CI).
fs::path own_dir(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

/// Writes a system around an application body and loads it.
Result<std::unique_ptr<System>> load_app(const std::string& body,
                                         const std::string& mapping_extra = "") {
  const fs::path dir = own_dir("jb_xml_tests");
  fs::create_directories(dir);
  const fs::path file = dir / "t.sys";
  std::ofstream(file)
      << "<?xml version=\"1.0\"?>\n<System Name=\"T\">\n<Application Name=\"A\"><SubAppNetwork>\n"
      << body
      << "\n</SubAppNetwork></Application>\n<Device Name=\"D\" Type=\"FORTE_PC\"><Resource "
         "Name=\"R\" "
         "Type=\"EMB_RES\"><FBNetwork/></Resource></Device>\n"
      << mapping_extra << "\n</System>\n";
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  return System::load(file, opt);
}

std::string map(std::initializer_list<const char*> fbs) {
  std::string m;
  for (const char* fb : fbs)
    m += std::string("<Mapping From=\"A.") + fb + "\" To=\"D.R." + fb + "\"/>\n";
  return m;
}

TEST(XmlLoader, EveryErrorNamesFileLineAndElement) {
  struct Case {
    const char* what;
    std::string body;
    std::string mapping;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"malformed", "<FB Name=\"X\" Type=\"E_SR\">", map({"X"}), "t.sys:4: not well-formed XML"},
      {"unknown type", "<FB Name=\"X\" Type=\"NOPE\"/>", map({"X"}),
       "t.sys:4: FB \"X\": block 'A.X': unknown block type 'NOPE'"},
      {"unknown port",
       "<FB Name=\"X\" Type=\"E_SR\"/><FB Name=\"Y\" "
       "Type=\"E_SR\"/>\n<EventConnections><Connection Source=\"X.EO\" "
       "Destination=\"Y.SET\"/></EventConnections>",
       map({"X", "Y"}),
       "t.sys:5: Connection \"X.EO\" -> \"Y.SET\": no event port 'SET' on A.Y (E_SR)"},
      {"event to data",
       "<FB Name=\"X\" Type=\"E_SR\"/><FB Name=\"Y\" "
       "Type=\"E_PERMIT\"/>\n<EventConnections><Connection Source=\"X.EO\" "
       "Destination=\"Y.PERMIT\"/></EventConnections>",
       map({"X", "Y"}),
       "t.sys:5: Connection \"X.EO\" -> \"Y.PERMIT\": event connection to data port A.Y.PERMIT"},
      {"type mismatch",
       "<FB Name=\"X\" Type=\"E_CTU\"/><FB Name=\"Y\" "
       "Type=\"E_PERMIT\"/>\n<DataConnections><Connection Source=\"X.CV\" "
       "Destination=\"Y.PERMIT\"/></DataConnections>",
       map({"X", "Y"}),
       "t.sys:5: Connection \"X.CV\" -> \"Y.PERMIT\": type mismatch: A.X.CV is UINT, A.Y.PERMIT is "
       "BOOL"},
      {"fan-in",
       "<FB Name=\"X\" Type=\"E_SR\"/><FB Name=\"Z\" Type=\"E_SR\"/><FB Name=\"Y\" "
       "Type=\"E_PERMIT\"/>\n<DataConnections><Connection Source=\"X.Q\" "
       "Destination=\"Y.PERMIT\"/>\n<Connection Source=\"Z.Q\" "
       "Destination=\"Y.PERMIT\"/></DataConnections>",
       map({"X", "Y", "Z"}),
       "t.sys:6: Connection \"Z.Q\" -> \"Y.PERMIT\": data input A.Y.PERMIT already has a "
       "connection"},
      {"duplicate", "<FB Name=\"X\" Type=\"E_SR\"/>\n<FB Name=\"X\" Type=\"E_RS\"/>", map({"X"}),
       "t.sys:5: FB \"X\": a block named 'A.X' already exists"},
      {"bad literal",
       "<FB Name=\"X\" Type=\"E_CTU\">\n<Parameter Name=\"PV\" Value=\"lots\"/></FB>", map({"X"}),
       "t.sys:5: Parameter \"X.PV\": parameter A.X.PV: 'lots' is not a valid UINT literal"},
      {"missing attribute", "<FB Name=\"X\"/>", map({"X"}),
       "t.sys:4: FB \"X\": missing attribute Type"},
  };
  for (const auto& c : cases) {
    auto sys = load_app(c.body, c.mapping);
    ASSERT_FALSE(sys) << c.what;
    EXPECT_NE(sys.error().message.find(c.expected), std::string::npos)
        << c.what << ":\n  got " << sys.error().message;
  }
}

TEST(XmlLoader, MalformedInputIsAnErrorNeverACrash) {
  // Every number that sizes something is bounded and parsed strictly; a type that contains
  // itself, or expands without end, is refused. Each of these crashed, hung or exhausted memory
  // before (an uncaught std::out_of_range from stoi; 10^8 ports; endless recursion).
  const fs::path dir = own_dir("jb_xml_tests");
  fs::create_directories(dir);
  std::ofstream(dir / "SELF.fbt") << "<FBType Name=\"SELF\"><InterfaceList/><FBNetwork>\n"
                                     "<FB Name=\"x\" Type=\"SELF\"/></FBNetwork></FBType>";
  std::ofstream(dir / "PING.fbt") << "<FBType Name=\"PING\"><InterfaceList/><FBNetwork>\n"
                                     "<FB Name=\"x\" Type=\"PONG\"/></FBNetwork></FBType>";
  std::ofstream(dir / "PONG.fbt") << "<FBType Name=\"PONG\"><InterfaceList/><FBNetwork>\n"
                                     "<FB Name=\"x\" Type=\"PING\"/></FBNetwork></FBType>";
  // WIDE5 holds 16 WIDE4, ... WIDE1 holds 16 E_SR: 16^5 = 1 048 576 blocks, past kMaxBlocks.
  for (int level = 1; level <= 5; ++level) {
    const std::string inner = level == 1 ? "E_SR" : "WIDE" + std::to_string(level - 1);
    std::ofstream f(dir / ("WIDE" + std::to_string(level) + ".fbt"));
    f << "<FBType Name=\"WIDE" << level << "\"><InterfaceList/><FBNetwork>\n";
    for (int i = 0; i < 16; ++i) f << "<FB Name=\"b" << i << "\" Type=\"" << inner << "\"/>";
    f << "</FBNetwork></FBType>";
  }
  std::ofstream(dir / "LOOP_T.dtp")
      << "<DataType Name=\"LOOP_T\"><StructuredType>\n<VarDeclaration Name=\"next\" "
         "Type=\"LOOP_T\"/></StructuredType></DataType>";
  auto array_type = [&](const std::string& name, const std::string& size) {
    std::ofstream(dir / (name + ".fbt"))
        << "<FBType Name=\"" << name << "\"><InterfaceList><InputVars>\n<VarDeclaration "
        << "Name=\"A\" Type=\"LREAL\" ArraySize=\"" << size << "\"/></InputVars>"
        << "</InterfaceList><FBNetwork/></FBType>";
  };
  array_type("HUGE_ARRAY", "2000000000");
  array_type("BIG_VALUE", "1000000");  // 8 MB in one value
  array_type("BAD_ARRAY", "12abc");
  array_type("BACKWARDS", "5..2");
  array_type("OVERFLOW", "99999999999999999999999");
  std::ofstream(dir / "BAD_INIT_T.dtp")
      << "<DataType Name=\"BAD_INIT_T\"><StructuredType>\n<VarDeclaration Name=\"n\" "
         "Type=\"INT\" InitialValue=\"40000\"/></StructuredType></DataType>";
  std::ofstream(dir / "USES_BAD_INIT.fbt")
      << "<FBType Name=\"USES_BAD_INIT\"><InterfaceList><InputVars>\n<VarDeclaration Name=\"L\" "
         "Type=\"BAD_INIT_T\"/></InputVars></InterfaceList><FBNetwork/></FBType>";
  std::ofstream(dir / "USES_LOOP.fbt")
      << "<FBType Name=\"USES_LOOP\"><InterfaceList><InputVars>\n<VarDeclaration Name=\"L\" "
         "Type=\"LOOP_T\"/></InputVars></InterfaceList><FBNetwork/></FBType>";

  struct Case {
    std::string type;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"PUBLISH_99999999999", "'PUBLISH_99999999999' asks for more than 256 ports"},
      {"PUBLISH_100000000", "'PUBLISH_100000000' asks for more than 256 ports"},
      {"CSV_WRITER_99999999999", "asks for more than 256 ports"},
      {"SUBSCRIBE_1_2", "'SUBSCRIBE_1_2' does not fit SUBSCRIBE_n"},
      {"CLIENT_1_2_3", "'CLIENT_1_2_3' does not fit CLIENT_n or CLIENT_m_n"},
      {"SELF", "composite type 'SELF' contains itself (SELF -> SELF)"},
      {"PING", "composite type 'PING' contains itself (PING -> PONG -> PING)"},
      {"WIDE5", "the network expands to more than 262144 blocks"},
      {"HUGE_ARRAY", "HUGE_ARRAY.fbt:2: VarDeclaration \"A\": ArraySize '2000000000': more than"},
      {"BIG_VALUE", "ArraySize '1000000': 1000000 x LREAL is more than 1048576 bytes"},
      {"BAD_ARRAY", "ArraySize '12abc': is not a positive number"},
      {"BACKWARDS", "ArraySize '5..2': the upper bound is below the lower bound"},
      {"OVERFLOW", "ArraySize '99999999999999999999999': is not a positive number"},
      {"USES_LOOP", "LOOP_T.dtp:2: VarDeclaration \"next\": data type 'LOOP_T' contains itself"},
      {"USES_BAD_INIT",
       "BAD_INIT_T.dtp:2: VarDeclaration \"n\": field n: '40000' is not a valid INT literal"},
  };
  for (const auto& c : cases) {
    const fs::path file = dir / "t.sys";
    std::ofstream(file) << "<System Name=\"T\"><Application Name=\"A\"><SubAppNetwork>\n<FB "
                           "Name=\"X\" Type=\""
                        << c.type
                        << "\"/></SubAppNetwork></Application><Device Name=\"D\"><Resource "
                           "Name=\"R\"/></Device><Mapping From=\"A.X\" To=\"D.R.X\"/></System>";
    auto sys = System::load(file, jb::test::standard_options());
    ASSERT_FALSE(sys) << c.type;
    EXPECT_NE(sys.error().message.find(c.expected), std::string::npos)
        << c.type << ":\n  got " << sys.error().message;
  }
  // The IDE's other ArraySize forms load.
  array_type("RANGED", "[1..3]");
  TypeLibrary types;
  auto ranged = TypeLoader({dir}).load_file(dir / "RANGED.fbt", types);
  ASSERT_TRUE(ranged) << ranged.error().message;
  EXPECT_EQ(ranged->interface.data_inputs[0].type->length(), 3);
  EXPECT_EQ(ranged->interface.data_inputs[0].type->lower_bound(), 1);
  // Several dimensions: an array of arrays, the last one innermost, in either form.
  for (const char* size : {"[0..1, 1..3]", "0..1,1..3"}) {
    array_type("GRID", size);
    TypeLibrary grid_types;
    auto grid = TypeLoader({dir}).load_file(dir / "GRID.fbt", grid_types);
    ASSERT_TRUE(grid) << grid.error().message;
    const DataType* t = grid->interface.data_inputs[0].type;
    EXPECT_EQ(t->name(), "ARRAY [0..1] OF ARRAY [1..3] OF LREAL") << size;
    ASSERT_NE(t->element(), nullptr);
    EXPECT_EQ(t->element()->lower_bound(), 1);
    EXPECT_EQ(t->element()->length(), 3);
  }
  array_type("GRID_DEEP", "1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1");  // 17 dimensions
  TypeLibrary deep_types;
  auto deep = TypeLoader({dir}).load_file(dir / "GRID_DEEP.fbt", deep_types);
  ASSERT_FALSE(deep);
  EXPECT_NE(deep.error().message.find("more than 16 dimensions"), std::string::npos)
      << deep.error().message;
  array_type("GRID_BAD", "2, 0..x");
  TypeLibrary bad_types;
  auto bad = TypeLoader({dir}).load_file(dir / "GRID_BAD.fbt", bad_types);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find(
                "GRID_BAD.fbt:2: VarDeclaration \"A\": ArraySize '2, 0..x': expected a count"),
            std::string::npos)
      << bad.error().message;
}

TEST(XmlLoader, TypeFileErrors) {
  const fs::path dir = own_dir("jb_xml_types");
  fs::create_directories(dir);
  std::ofstream(dir / "BAD_WITH.fbt")
      << "<FBType Name=\"BAD_WITH\"><InterfaceList><EventInputs>\n<Event Name=\"E\"><With "
         "Var=\"NOPE\"/></Event>"
         "</EventInputs></InterfaceList><FBNetwork/></FBType>";
  std::ofstream(dir / "BAD_TYPE.fbt")
      << "<FBType Name=\"BAD_TYPE\"><InterfaceList><InputVars>\n<VarDeclaration Name=\"X\" "
         "Type=\"FLOAT99\"/>"
         "</InputVars></InterfaceList><FBNetwork/></FBType>";
  TypeLibrary types;
  // A WITH naming no data port is dropped with a warning, as the IDE takes its own io/IE.fbt.
  auto a = load_type_file(dir / "BAD_WITH.fbt", types);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_EQ(a->interface.event_inputs.size(), 1u);
  EXPECT_TRUE(a->interface.event_inputs[0].with.empty());
  auto b = load_type_file(dir / "BAD_TYPE.fbt", types);
  ASSERT_FALSE(b);
  EXPECT_NE(
      b.error().message.find("BAD_TYPE.fbt:2: VarDeclaration \"X\": unknown data type 'FLOAT99'"),
      std::string::npos)
      << b.error().message;
  EXPECT_NE(load_type_file(dir / "missing.fbt", types).error().message.find("cannot open the file"),
            std::string::npos);
}

}  // namespace
}  // namespace jb::rt
