// The IEC 61131-3 function library as blocks (blocks/iec61131/function_library.cpp): every
// block's interface against the 4diac IDE's library files of both generations, and each family's
// behaviour with values worked out by hand from IEC 61131-3 and, where the standard leaves the
// choice, from FORTE's source (src/core/iec61131_functions.h,
// src/core/datatypes/convert/BcdConvertFunctions.h).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/type_registry.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "scratch_project.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;

using test::interface_text;

TEST(FunctionLibrary, EveryBuiltInFunctionHasTheInterfaceOfBothLibraries) {
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-3.0");
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-2.x");
  const fs::path root = test::external_root() / "iec61499";
  std::set<std::string> compared;
  int files = 0;
  for (const char* dir : {"typelibrary-3.0/iec61131-3-1.0.0", "typelibrary-2.x/iec61131-3",
                          "typelibrary-3.0/utils-1.0.0", "typelibrary-2.x/utils"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      if (entry.path().extension() != ".fbt") continue;
      const std::string name = entry.path().stem().string();
      if (!jb::blocks::standard_registry().fits(name)) continue;
      // In utils, the library's one function (the rest are event and service blocks).
      if (entry.path().string().find("utils") != std::string::npos &&
          name.rfind("APPEND_STRING_", 0) != 0)
        continue;
      TypeLibrary types = jb::test::standard_types();
      auto tf = load_type_file(entry.path(), types);
      ASSERT_TRUE(tf) << tf.error().message;
      auto made = jb::blocks::standard_registry().create(name);
      ASSERT_TRUE(made) << name;
      // Names, order, types and WITH, port for port: 3.0's exactly. A 2.x file that differs
      // (its counters' WITH lists) is an interface with no body, behind which the loader runs
      // the built-in's ST, so that the file's own interface is the block's.
      if (interface_text((*made)->interface()) != interface_text(tf->interface)) {
        EXPECT_NE(std::string(dir).find("2.x"), std::string::npos)
            << entry.path() << ": " << interface_text((*made)->interface()) << " vs "
            << interface_text(tf->interface);
        EXPECT_FALSE(tf->body) << entry.path();
        EXPECT_NE(jb::blocks::standard_registry().st_type(name), nullptr) << entry.path();
      }
      compared.insert(name);
      ++files;
    }
  }
  // The generic functions the issue names, in both libraries' spellings.
  for (const char* n : {"F_ADD",
                        "F_SUB",
                        "F_MUL",
                        "F_DIV",
                        "F_MOD",
                        "F_EXPT",
                        "F_MOVE",
                        "F_ABS",
                        "F_SQRT",
                        "F_GT",
                        "F_GE",
                        "F_LT",
                        "F_LE",
                        "F_NE",
                        "F_SEL",
                        "F_MAX",
                        "F_MIN",
                        "F_LIMIT",
                        "F_MUX_2",
                        "F_MUX_4",
                        "F_SHL",
                        "F_ROR",
                        "AND_2",
                        "OR_16",
                        "XOR_10",
                        "F_AND_3",
                        "F_ADD_3",
                        "ADD_4",
                        "F_CONCAT",
                        "F_LEN",
                        "F_LEFT",
                        "F_MID",
                        "F_FIND",
                        "F_REPLACE",
                        "APPEND_STRING_3",
                        "F_INT_AS_STRING",
                        "F_STRING_AS_LREAL",
                        "F_UINT_TO_BCD_WORD",
                        "F_DWORD_BCD_TO_UDINT",
                        "F_INT_TO_STRING"})
    EXPECT_TRUE(compared.count(n)) << n << " was not compared with a library file";
  EXPECT_GT(files, 500);  // the 3.0 and the 2.x files of the same names, each compared
}

TEST(FunctionLibrary, ALibraryFileWithNoBodyKeepsItsOwnInterface) {
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-2.x");
  // 2.x's FB_CTUD samples CD, PV, LD, CU, R on REQ and sends QU, CV, QD; 3.0's (the built-in's)
  // samples them in another order and sends QU, QD, CV. With 2.x on the type path, 2.x's holds.
  const fs::path lib = test::external_root() / "iec61499/typelibrary-2.x";
  const fs::path dir = fs::temp_directory_path() / ("jb_fnlib_2x_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "t.sys")
        << "<System Name=\"T\"><Application Name=\"A\"><SubAppNetwork><FB Name=\"C\" "
           "Type=\"FB_CTUD\"/></SubAppNetwork></Application><Device Name=\"D\" "
           "Type=\"FORTE_PC\"><Resource Name=\"R\" Type=\"EMB_RES\"><FBNetwork/></Resource>"
           "</Device><Mapping From=\"A.C\" To=\"D.R.C\"/></System>";
  }
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  opt.type_path = {lib};
  auto sys = System::load(dir / "t.sys", opt);
  fs::remove_all(dir);
  ASSERT_TRUE(sys) << sys.error().message;
  const BlockInterface& i = (*sys)->find("A.C")->interface();
  EXPECT_EQ(interface_text(i),
            "REQ(CD,PV,LD,CU,R,) -> CNF(QU,CV,QD,) | CU:BOOL CD:BOOL R:BOOL LD:BOOL "
            "PV:INT | QU:BOOL QD:BOOL CV:INT ");
}

Value typed(const char* type, const char* literal) {
  std::string err;
  Value v = Value::parse(*find_builtin_type(type), literal, err);
  EXPECT_TRUE(err.empty()) << type << " " << literal << ": " << err;
  return v;
}

/// OUT of `type` after REQ with the inputs given as typed values.
Value out_of(const char* type, std::initializer_list<std::pair<const char*, Value>> inputs) {
  auto h = BlockHarness::create(type, jb::blocks::standard_registry()).value();
  for (const auto& [port, v] : inputs) h->set(port, v);
  const auto events = h->fire("REQ");
  EXPECT_EQ(events.size(), 1u) << type;
  return h->output("OUT");
}

TEST(FunctionLibrary, ArithmeticWidensTheInputsAndFollowsForteOnADivisionByZero) {
  // INT + DINT is DINT: 30000 + 5000 does not wrap as an INT would.
  Value sum = out_of("F_ADD", {{"IN1", typed("INT", "30000")}, {"IN2", typed("DINT", "5000")}});
  EXPECT_EQ(sum.type()->name(), "DINT");
  EXPECT_EQ(sum.as<std::int32_t>(), 35000);
  // INT + INT stays INT and wraps (two's complement): 30000 + 5000 - 65536.
  EXPECT_EQ(out_of("F_ADD", {{"IN1", typed("INT", "30000")}, {"IN2", typed("INT", "5000")}})
                .as<std::int16_t>(),
            -30536);
  EXPECT_EQ(out_of("F_SUB", {{"IN1", typed("TIME", "T#1s")}, {"IN2", typed("TIME", "T#250ms")}})
                .as<std::int64_t>(),
            750'000'000);
  EXPECT_EQ(
      out_of("F_MUL", {{"IN1", typed("REAL", "1.5")}, {"IN2", typed("REAL", "4.0")}}).as<float>(),
      6.0f);
  // Integer division truncates towards zero; by zero FORTE gives 0, integers and reals alike.
  EXPECT_EQ(out_of("F_DIV", {{"IN1", typed("DINT", "-7")}, {"IN2", typed("DINT", "2")}})
                .as<std::int32_t>(),
            -3);
  EXPECT_EQ(out_of("F_DIV", {{"IN1", typed("DINT", "7")}, {"IN2", typed("DINT", "0")}})
                .as<std::int32_t>(),
            0);
  EXPECT_EQ(out_of("F_DIV", {{"IN1", typed("LREAL", "1.0")}, {"IN2", typed("LREAL", "0.0")}})
                .as<double>(),
            0.0);
  EXPECT_EQ(
      out_of("F_MOD", {{"IN1", typed("INT", "-7")}, {"IN2", typed("INT", "3")}}).as<std::int16_t>(),
      -1);
  EXPECT_EQ(
      out_of("F_MOD", {{"IN1", typed("INT", "7")}, {"IN2", typed("INT", "0")}}).as<std::int16_t>(),
      0);
  EXPECT_EQ(out_of("F_EXPT", {{"IN1", typed("LREAL", "2.0")}, {"IN2", typed("LREAL", "10.0")}})
                .as<double>(),
            1024.0);
  EXPECT_EQ(
      out_of("ADD_3",
             {{"IN1", typed("SINT", "1")}, {"IN2", typed("INT", "2")}, {"IN3", typed("DINT", "3")}})
          .as<std::int32_t>(),
      6);
  EXPECT_EQ(out_of("F_MOVE", {{"IN", typed("STRING", "'moved'")}}).as<std::string>(), "moved");
}

TEST(FunctionLibrary, ComparisonAndSelection) {
  EXPECT_TRUE(out_of("F_GT", {{"IN1", typed("INT", "3")}, {"IN2", typed("DINT", "2")}}).as<bool>());
  EXPECT_TRUE(out_of("F_LE", {{"IN1", typed("STRING", "'abc'")}, {"IN2", typed("STRING", "'abd'")}})
                  .as<bool>());
  EXPECT_FALSE(
      out_of("F_NE", {{"IN1", typed("LREAL", "0.5")}, {"IN2", typed("REAL", "0.5")}}).as<bool>());
  EXPECT_EQ(
      out_of("F_LIMIT",
             {{"MN", typed("INT", "0")}, {"IN", typed("INT", "15")}, {"MX", typed("INT", "10")}})
          .as<std::int16_t>(),
      10);
  EXPECT_EQ(out_of("F_MAX", {{"IN1", typed("UINT", "7")}, {"IN2", typed("UDINT", "70000")}})
                .as<std::uint32_t>(),
            70000u);
  EXPECT_EQ(
      out_of("F_SEL",
             {{"G", typed("BOOL", "TRUE")}, {"IN0", typed("INT", "1")}, {"IN1", typed("INT", "2")}})
          .as<std::int16_t>(),
      2);
  // F_MUX_3: K counts from 0; past the inputs OUT stays as it was (and CNF still goes out).
  auto m = BlockHarness::create("F_MUX_3", jb::blocks::standard_registry()).value();
  m->set("K", typed("USINT", "2"));
  m->set("IN1", typed("LREAL", "1.0"));
  m->set("IN2", typed("LREAL", "2.0"));
  m->set("IN3", typed("LREAL", "3.0"));
  m->fire("REQ");
  EXPECT_EQ(m->output("OUT").as<double>(), 3.0);
  m->set("K", typed("USINT", "3"));
  EXPECT_EQ(m->fire("REQ").size(), 1u);
  EXPECT_EQ(m->output("OUT").as<double>(), 3.0);
}

TEST(FunctionLibrary, BitwiseShiftsAndNumerical) {
  EXPECT_EQ(out_of("AND_4", {{"IN1", typed("BYTE", "16#FF")},
                             {"IN2", typed("BYTE", "16#F0")},
                             {"IN3", typed("BYTE", "16#3C")},
                             {"IN4", typed("BYTE", "16#FE")}})
                .as<Byte>()
                .bits,
            0x30);
  EXPECT_EQ(out_of("XOR_3", {{"IN1", typed("BOOL", "TRUE")},
                             {"IN2", typed("BOOL", "TRUE")},
                             {"IN3", typed("BOOL", "TRUE")}})
                .as<bool>(),
            true);
  EXPECT_EQ(
      out_of("F_SHL", {{"IN", typed("BYTE", "16#81")}, {"N", typed("INT", "1")}}).as<Byte>().bits,
      0x02);
  EXPECT_EQ(
      out_of("F_ROL", {{"IN", typed("BYTE", "16#81")}, {"N", typed("INT", "1")}}).as<Byte>().bits,
      0x03);
  EXPECT_EQ(out_of("F_ROR", {{"IN", typed("WORD", "16#0001")}, {"N", typed("UINT", "1")}})
                .as<Word>()
                .bits,
            0x8000);
  EXPECT_EQ(out_of("F_ABS", {{"IN", typed("INT", "-5")}}).as<std::int16_t>(), 5);
  EXPECT_EQ(out_of("F_SQRT", {{"IN", typed("LREAL", "2.0")}}).as<double>(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(out_of("F_LOG", {{"IN", typed("LREAL", "1000.0")}}).as<double>(), 3.0);
  EXPECT_EQ(out_of("F_SIN", {{"IN", typed("REAL", "0.0")}}).as<float>(), 0.0f);
}

TEST(FunctionLibrary, CharacterStringsCountFromOne) {
  auto s = [](const char* v) { return typed("STRING", v); };
  auto i = [](const char* v) { return typed("INT", v); };
  EXPECT_EQ(out_of("F_CONCAT", {{"IN1", s("'ab'")}, {"IN2", s("'cd'")}}).as<std::string>(), "abcd");
  EXPECT_EQ(out_of("F_LEFT", {{"IN", s("'hello'")}, {"L", i("2")}}).as<std::string>(), "he");
  EXPECT_EQ(out_of("F_RIGHT", {{"IN", s("'hello'")}, {"L", i("3")}}).as<std::string>(), "llo");
  EXPECT_EQ(out_of("F_MID", {{"IN", s("'hello'")}, {"L", i("2")}, {"P", i("2")}}).as<std::string>(),
            "el");
  EXPECT_EQ(out_of("F_INSERT", {{"IN1", s("'abc'")}, {"IN2", s("'XY'")}, {"P", i("1")}})
                .as<std::string>(),
            "aXYbc");
  EXPECT_EQ(
      out_of("F_DELETE", {{"IN", s("'abcde'")}, {"L", i("2")}, {"P", i("2")}}).as<std::string>(),
      "ade");
  EXPECT_EQ(
      out_of("F_REPLACE", {{"IN1", s("'abcde'")}, {"IN2", s("'XY'")}, {"L", i("2")}, {"P", i("2")}})
          .as<std::string>(),
      "aXYde");
  // F_LEN and F_FIND: their ANY_INT OUT takes the type of what it feeds (here nothing: LINT).
  Value len = out_of("F_LEN", {{"IN", s("'hello'")}});
  EXPECT_EQ(len.type()->name(), "LINT");
  EXPECT_EQ(len.as<std::int64_t>(), 5);
  EXPECT_EQ(out_of("F_FIND", {{"IN1", s("'hello'")}, {"IN2", s("'ll'")}}).as<std::int64_t>(), 3);
  EXPECT_EQ(
      out_of("APPEND_STRING_3",
             {{"IN_1", s("'x='")}, {"IN_2", typed("INT", "5")}, {"IN_3", typed("BOOL", "TRUE")}})
          .as<std::string>(),
      "x=5TRUE");
}

TEST(FunctionLibrary, Conversions) {
  EXPECT_EQ(out_of("F_INT_TO_REAL", {{"IN", typed("INT", "3")}}).as<float>(), 3.0f);
  EXPECT_EQ(out_of("F_REAL_TO_INT", {{"IN", typed("REAL", "2.7")}}).as<std::int16_t>(), 3);
  EXPECT_EQ(out_of("F_REAL_TO_INT", {{"IN", typed("REAL", "-2.7")}}).as<std::int16_t>(), -3);
  // Narrowing wraps, as FORTE's casts do: 70000 - 65536.
  EXPECT_EQ(out_of("F_DINT_TO_INT", {{"IN", typed("DINT", "70000")}}).as<std::int16_t>(), 4464);
  EXPECT_EQ(out_of("F_INT_AS_STRING", {{"IN", typed("INT", "-42")}}).as<std::string>(), "-42");
  EXPECT_EQ(out_of("F_STRING_AS_INT", {{"IN", typed("STRING", "'123'")}}).as<std::int16_t>(), 123);
  EXPECT_EQ(out_of("F_BYTE_BCD_TO_USINT", {{"IN", typed("BYTE", "16#42")}}).as<std::uint8_t>(), 42);
  EXPECT_EQ(out_of("F_UINT_TO_BCD_WORD", {{"IN", typed("UINT", "1234")}}).as<Word>().bits, 0x1234);
  EXPECT_EQ(
      out_of("F_DWORD_BCD_TO_UDINT", {{"IN", typed("DWORD", "16#12345678")}}).as<std::uint32_t>(),
      12345678u);
  EXPECT_EQ(out_of("F_TIME_IN_MS_TO_LINT", {{"IN", typed("TIME", "T#1.5s")}}).as<std::int64_t>(),
            1500);
}

/// A folder of this test process's own, removed with everything in it at the end.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("jb_fnlib_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

Result<std::unique_ptr<System>> load_app(const TempDir& dir, const std::string& body) {
  const fs::path file = dir.path / "t.sys";
  std::ofstream out(file);
  out << "<?xml version=\"1.0\"?>\n<System Name=\"T\">\n<Application "
         "Name=\"A\"><SubAppNetwork>\n"
      << body
      << "\n</SubAppNetwork></Application>\n<Device Name=\"D\" "
         "Type=\"FORTE_PC\"><Resource Name=\"R\" Type=\"EMB_RES\"><FBNetwork/>"
         "</Resource></Device>\n";
  // Every block mapped to the one resource.
  for (std::size_t at = body.find("<FB Name=\""); at != std::string::npos;
       at = body.find("<FB Name=\"", at + 1)) {
    const auto start = at + 10;
    const std::string fb = body.substr(start, body.find('"', start) - start);
    out << "<Mapping From=\"A." << fb << "\" To=\"D.R." << fb << "\"/>\n";
  }
  out << "</System>\n";
  out.close();
  SystemOptions opt = jb::test::standard_options();
  opt.manual_clock = true;
  return System::load(file, opt);
}

TEST(FunctionLibrary, AChainOfGenericBlocksTypesItselfFromItsTypedEnds) {
  TempDir dir;
  // INT#2 + DINT#40 is a DINT; that DINT + 1 (an untyped literal, typed like its sibling) too,
  // and so is the product of that and 2: three generic blocks in a row, typed from one end.
  auto sys = load_app(dir, R"(
<FB Name="A" Type="F_ADD"><Parameter Name="IN1" Value="INT#2"/><Parameter Name="IN2" Value="DINT#40"/></FB>
<FB Name="B" Type="F_ADD"><Parameter Name="IN2" Value="1"/></FB>
<FB Name="C" Type="F_MUL"><Parameter Name="IN2" Value="2"/></FB>
<DataConnections>
<Connection Source="A.OUT" Destination="B.IN1"/>
<Connection Source="B.OUT" Destination="C.IN1"/>
</DataConnections>
<EventConnections>
<Connection Source="A.CNF" Destination="B.REQ"/>
<Connection Source="B.CNF" Destination="C.REQ"/>
</EventConnections>)");
  ASSERT_TRUE(sys) << sys.error().message;
  Block* c = (*sys)->find("A.C");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->data_output_type(0).name(), "DINT");
  EXPECT_EQ((*sys)->find("A.B")->data_input_type(1).name(), "DINT");
}

TEST(FunctionLibrary, LiteralsThatSayTheirKindTypeTheirIntegerSiblings) {
  TempDir dir;
  // IN1 := 1 beside IN2 := 2.5 is LREAL + LREAL (not LINT + LREAL, which nothing joins); F_TRUNC
  // gives the integer type its OUT feeds (an INT here), towards zero: -2.7 is -2.
  auto sys = load_app(dir, R"(
<FB Name="Add" Type="F_ADD"><Parameter Name="IN1" Value="1"/><Parameter Name="IN2" Value="2.5"/></FB>
<FB Name="Trunc" Type="F_TRUNC"><Parameter Name="IN" Value="LREAL#-2.7"/></FB>
<FB Name="Int" Type="INT2INT"/>
<EventConnections><Connection Source="Add.CNF" Destination="Trunc.REQ"/>
<Connection Source="Trunc.CNF" Destination="Int.REQ"/></EventConnections>
<DataConnections><Connection Source="Trunc.OUT" Destination="Int.IN"/></DataConnections>)");
  ASSERT_TRUE(sys) << sys.error().message;
  EXPECT_EQ((*sys)->find("A.Add")->data_input_type(0).name(), "LREAL");
  EXPECT_EQ((*sys)->find("A.Trunc")->data_output_type(0).name(), "INT");
  Block* add = (*sys)->find("A.Add");
  (*sys)->start_manual();
  (*sys)->resources()[0]->enqueue(EventTarget{add, 0});
  (*sys)->run_until_idle();
  EXPECT_EQ(*static_cast<const double*>(add->data_output_storage(0)), 3.5);
  EXPECT_EQ(*static_cast<const std::int16_t*>((*sys)->find("A.Int")->data_output_storage(0)), -2);
  (*sys)->stop();
}

TEST(FunctionLibrary, ForteSChoicesForTimeByZeroOpenStringsAndIndependentLengths) {
  // DIVTIME by zero is IN1 (FORTE's DIVTIME); an APPEND_STRING input nothing sets appends '';
  // F_MID's L and P are integers of their own types each.
  EXPECT_EQ(out_of("F_DIVTIME", {{"IN1", typed("TIME", "T#3s")}, {"IN2", typed("INT", "0")}})
                .as<std::int64_t>(),
            3'000'000'000);
  EXPECT_EQ(out_of("F_DIVTIME", {{"IN1", typed("TIME", "T#3s")}, {"IN2", typed("INT", "2")}})
                .as<std::int64_t>(),
            1'500'000'000);
  EXPECT_EQ(out_of("APPEND_STRING_3", {{"IN_1", typed("INT", "1")}, {"IN_3", typed("INT", "3")}})
                .as<std::string>(),
            "13");
  EXPECT_EQ(out_of("F_MID", {{"IN", typed("STRING", "'hello'")},
                             {"L", typed("INT", "3")},
                             {"P", typed("UDINT", "2")}})
                .as<std::string>(),
            "ell");
}

TEST(FunctionLibrary, InputsOfNoCommonTypeAreAnErrorNamingTheBlockAndBothTypes) {
  TempDir dir;
  auto sys = load_app(dir, R"(
<FB Name="Eq" Type="F_EQ"><Parameter Name="IN1" Value="BOOL#TRUE"/><Parameter Name="IN2" Value="INT#1"/></FB>)");
  ASSERT_FALSE(sys);
  const std::string& m = sys.error().message;
  EXPECT_NE(m.find("t.sys:5: FB \"Eq\""), std::string::npos) << m;
  EXPECT_NE(m.find("'A.Eq' (F_EQ)"), std::string::npos) << m;
  EXPECT_NE(m.find("IN1 is BOOL and IN2 is INT"), std::string::npos) << m;
}

Value output_of(Block* b, const char* port) {
  const int o = b->interface().find_data_output(port);
  Value v(b->data_output_type(o));
  v.type()->copy(v.data(), b->data_output_storage(o));
  return v;
}

TEST(ImplicitConversions, AConnectionWidensAsIec61131AllowsAndRefusesANarrowing) {
  TempDir dir;
  // UINT 7 into a REAL input, INT -3 into a DINT one: each arrives exact.
  auto sys = load_app(dir, R"(
<FB Name="S" Type="E_RESTART"/>
<FB Name="U" Type="F_LREAL_TO_UINT"><Parameter Name="IN" Value="7.0"/></FB>
<FB Name="R" Type="F_REAL_TO_LREAL"/>
<FB Name="I" Type="F_LREAL_TO_INT"><Parameter Name="IN" Value="-3.0"/></FB>
<FB Name="D" Type="F_DINT_TO_LREAL"/>
<EventConnections>
<Connection Source="S.COLD" Destination="U.REQ"/>
<Connection Source="U.CNF" Destination="R.REQ"/>
<Connection Source="R.CNF" Destination="I.REQ"/>
<Connection Source="I.CNF" Destination="D.REQ"/>
</EventConnections>
<DataConnections>
<Connection Source="U.OUT" Destination="R.IN"/>
<Connection Source="I.OUT" Destination="D.IN"/>
</DataConnections>)");
  ASSERT_TRUE(sys) << sys.error().message;
  (*sys)->start_manual();
  (*sys)->run_until_idle();
  EXPECT_EQ(output_of((*sys)->find("A.R"), "OUT").as<double>(), 7.0);
  EXPECT_EQ(output_of((*sys)->find("A.D"), "OUT").as<double>(), -3.0);
  (*sys)->stop();

  // DINT into INT narrows: an error naming both ends and both types.
  auto bad = load_app(dir, R"(
<FB Name="D" Type="F_LREAL_TO_DINT"/>
<FB Name="I" Type="F_INT_TO_LREAL"/>
<DataConnections>
<Connection Source="D.OUT" Destination="I.IN"/>
</DataConnections>)");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("type mismatch: A.D.OUT is DINT, A.I.IN is INT"),
            std::string::npos)
      << bad.error().message;
}

}  // namespace
}  // namespace jb::rt
