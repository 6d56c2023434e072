// Basic and simple function blocks run from their .fbt by the Structured Text engine: the 4diac
// code generator's own test blocks and the IDE library's FB_R_TRIG (files this project did not
// write), in the harness, with the values worked out from the standard; and a system of such
// blocks loaded and run as a user's would be.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <random>

#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/type_registry.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"
#include "standard_options.hpp"

namespace jb::st {
namespace {

namespace fs = std::filesystem;

/// A harness around a block made from `file` (an error fails the test).
std::unique_ptr<rt::BlockHarness> from_fbt(const std::string& file) {
  rt::TypeLibrary types;
  auto tf = rt::load_type_file(file, types);
  EXPECT_TRUE(tf) << (tf ? "" : tf.error().message);
  if (!tf) return nullptr;
  EXPECT_TRUE(tf->body) << file << " has no body";
  if (!tf->body) return nullptr;
  StType t{tf->name, file, tf->interface, tf->body, tf->arrays};
  auto ok = check_type(t);
  EXPECT_TRUE(ok) << (ok ? "" : ok.error().message);
  auto block = make_block(t);
  EXPECT_TRUE(block) << (block ? "" : block.error().message);
  if (!block) return nullptr;
  (*block)->set_identity("T", tf->name);
  return std::make_unique<rt::BlockHarness>(std::move(*block));
}

const char* kGen = "iec61499/SystemTests/testfbforcodegenerator/";

TEST(StBlocks, FbRTrigFromTheIdesLibrary) {
  JB_REQUIRE_EXTERNAL("iec61499/FB_R_TRIG.fbt");
  auto h = from_fbt(test::external("iec61499/FB_R_TRIG.fbt"));
  ASSERT_TRUE(h);
  // Q is TRUE on the first REQ with CLK TRUE after CLK was FALSE, and only then.
  for (auto [clk, q] :
       {std::pair{false, false}, {true, true}, {true, false}, {false, false}, {true, true}}) {
    h->set("CLK", clk ? "TRUE" : "FALSE");
    auto out = h->fire("REQ");
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].event, "CNF");
    EXPECT_EQ(out[0]["Q"].as<bool>(), q) << clk;
  }
}

TEST(StBlocks, ASimpleFbIncrementsAndWrapsAsItsType) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "SimpleFBs/SimpleTestINC.fbt");
  auto h = from_fbt(test::external(std::string(kGen) + "SimpleFBs/SimpleTestINC.fbt"));
  ASSERT_TRUE(h);
  h->set("I", "5");
  EXPECT_EQ(h->fire("REQ")[0]["O"].as<std::int16_t>(), 6);
  h->set("I", "32767");
  EXPECT_EQ(h->fire("REQ")[0]["O"].as<std::int16_t>(), -32768);
}

TEST(StBlocks, TheCodeGeneratorsLoops) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "BasicFBs/LoopFOR.fbt");
  const std::string dir = test::external(std::string(kGen) + "BasicFBs/");
  // FOR i := 0 TO 4: O += 0 + 1 + 2 + 3 + 4; O is an output: the next event adds to it.
  auto f = from_fbt(dir + "LoopFOR.fbt");
  ASSERT_TRUE(f);
  f->set("Iterations", "4");
  auto out = f->fire("EI");
  ASSERT_EQ(out.size(), 1u);  // START -EI-> State (FOR, EO) -1-> START: one EO
  EXPECT_EQ(out[0].event, "EO");
  EXPECT_EQ(out[0]["O"].as<std::int16_t>(), 10);
  EXPECT_EQ(f->fire("EI")[0]["O"].as<std::int16_t>(), 20);
  // WHILE i < 4 (i an internal variable that keeps its value): 0 + 1 + 2 + 3, then nothing.
  auto w = from_fbt(dir + "LoopWHILE.fbt");
  ASSERT_TRUE(w);
  w->set("Iterations", "4");
  EXPECT_EQ(w->fire("EI")[0]["O"].as<std::int16_t>(), 6);
  EXPECT_EQ(w->fire("EI")[0]["O"].as<std::int16_t>(), 6);
  // REPEAT ... UNTIL 4 < i: runs once more than WHILE, and once on every later event.
  auto r = from_fbt(dir + "LoopREPEAT.fbt");
  ASSERT_TRUE(r);
  r->set("Iterations", "4");
  EXPECT_EQ(r->fire("EI")[0]["O"].as<std::int16_t>(), 10);  // 0..4
  EXPECT_EQ(r->fire("EI")[0]["O"].as<std::int16_t>(), 15);  // + 5
}

TEST(StBlocks, TheCodeGeneratorsConditions) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "BasicFBs/ConditionIF_ELSE.fbt");
  const std::string dir = test::external(std::string(kGen) + "BasicFBs/");
  auto h = from_fbt(dir + "ConditionIF_ELSE.fbt");
  ASSERT_TRUE(h);
  // Its events carry no WITH: a, b and c are never sampled (IEC 61499-1: an input is read at an
  // event WITH it) and stay 0, whatever their connections hold.
  h->set("a", "5");
  h->set("b", "2");
  auto o = h->fire("IF_ELSEIF");  // 0 > 0 and 0 > 0 both false: ELSE
  ASSERT_EQ(o.size(), 1u);
  EXPECT_FALSE(o[0]["B_IF"].as<bool>());
  EXPECT_FALSE(o[0]["B_IF_ELSEIF"].as<bool>());
  EXPECT_TRUE(o[0]["B_IF_ELSE"].as<bool>());
  o = h->fire("IF_ELSE");  // SetToFalse first, then no branch holds
  EXPECT_FALSE(o[0]["B_IF"].as<bool>());
  EXPECT_FALSE(o[0]["B_IF_ELSEIF"].as<bool>());
  EXPECT_FALSE(o[0]["B_IF_ELSE"].as<bool>());
  auto c = from_fbt(dir + "ConditionSWITCH_CASE.fbt");
  ASSERT_TRUE(c);
  c->set("InputInt", "10");
  o = c->fire("EI");
  EXPECT_TRUE(o[0]["EQ10"].as<bool>());
  EXPECT_FALSE(o[0]["EQ5"].as<bool>());
  EXPECT_FALSE(o[0]["ELSEO"].as<bool>());
  c->set("InputInt", "7");
  EXPECT_TRUE(c->fire("EI")[0]["ELSEO"].as<bool>());
}

TEST(StBlocks, TheCodeGeneratorsTypesAndOperators) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "BasicFBs/DataTypesInteger.fbt");
  const std::string dir = test::external(std::string(kGen) + "BasicFBs/");
  auto h = from_fbt(dir + "DataTypesInteger.fbt");
  ASSERT_TRUE(h);
  auto o = h->fire("Min");
  EXPECT_EQ(o[0]["SINT1"].as<std::int8_t>(), -128);
  EXPECT_EQ(o[0]["LINT1"].as<std::int64_t>(), INT64_MIN);
  o = h->fire("Max");
  EXPECT_EQ(o[0]["UDINT1"].as<std::uint32_t>(), 4294967295u);
  EXPECT_EQ(o[0]["LINT1"].as<std::int64_t>(), INT64_MAX);
  auto iv = from_fbt(dir + "InternalVariables.fbt");
  ASSERT_TRUE(iv);
  EXPECT_EQ(iv->fire("A_PLUS")[0]["A_O"].as<std::int16_t>(), 0);
  EXPECT_EQ(iv->fire("A_PLUS")[0]["A_O"].as<std::int16_t>(), 1);
  EXPECT_EQ(iv->fire("B_MINUS")[0]["B_O"].as<std::int16_t>(), 0);
  EXPECT_EQ(iv->fire("B_MINUS")[0]["B_O"].as<std::int16_t>(), -1);
  auto bits = from_fbt(dir + "OperatorBitwise.fbt");
  ASSERT_TRUE(bits);
  bits->set("A", "BYTE#16#F0");
  bits->set("B", "BYTE#16#3C");
  bits->set("C", "BYTE#16#FF");
  EXPECT_EQ(bits->fire("AND_")[0]["OUT"].as<rt::Byte>().bits, 0x30);
  EXPECT_EQ(bits->fire("XOR_")[0]["OUT"].as<rt::Byte>().bits, 0xCC);
  EXPECT_EQ(bits->fire("NOT_")[0]["OUT"].as<rt::Byte>().bits, 0x0F);
  auto rel = from_fbt(dir + "OperatorRelational.fbt");
  ASSERT_TRUE(rel);
  rel->set("A", "-3");
  rel->set("B", "2");
  EXPECT_TRUE(rel->fire("LESS")[0]["OUT"].as<bool>());
  EXPECT_FALSE(rel->fire("GRTEQ")[0]["OUT"].as<bool>());
  EXPECT_TRUE(rel->fire("NOTEQ")[0]["OUT"].as<bool>());
  auto fl = from_fbt(dir + "DataTypesFloatingPoints.fbt");
  ASSERT_TRUE(fl);
  o = fl->fire("Internal");
  EXPECT_EQ(o[0]["REAL_O"].as<float>(), 3.14159265359f);
  EXPECT_EQ(o[0]["LREAL_O"].as<double>(), 2.7182818);
}

TEST(StBlocks, TheCodeGeneratorsStringsAndTimes) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "BasicFBs/DataTypesString.fbt");
  const std::string dir = test::external(std::string(kGen) + "BasicFBs/");
  // The names differ in case between the interface (String_I) and the code (STRING_I): IEC
  // identifiers are case-insensitive.
  auto h = from_fbt(dir + "DataTypesString.fbt");
  ASSERT_TRUE(h);
  h->set("String_I", "'h$'llo'");
  auto o = h->fire("Normal");
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0]["String_O"].as<std::string>(), "h'llo");
  EXPECT_EQ(h->fire("Internal")[0]["String_O"].as<std::string>(), "Setting from Interal");
  // Its TIME sibling sets TOD#06:06:66: no time of day has 66 seconds (IEC 61131-3: 0 to 59),
  // so the type is refused at load time, naming where.
  rt::TypeLibrary types;
  const std::string file = dir + "DataTypesTime.fbt";
  auto tf = rt::load_type_file(file, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto b = make_block(StType{tf->name, file, tf->interface, tf->body, tf->arrays});
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("DataTypesTime.fbt:"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("algorithm Internal: line 3, column 8: TOD#06:06:66 is not a "
                                   "TIME_OF_DAY"),
            std::string::npos)
      << b.error().message;
}

/// A random literal of `type` (a port's value as a .sys file writes it).
std::string random_literal(const rt::DataType& type, std::mt19937& rng) {
  const std::string& n = type.name();
  auto pick = [&](long long lo, long long hi) {
    return std::uniform_int_distribution<long long>(lo, hi)(rng);
  };
  if (n == "BOOL") return pick(0, 1) ? "TRUE" : "FALSE";
  if (n == "REAL" || n == "LREAL")
    return std::to_string(static_cast<double>(pick(-4000, 4000)) / 8);
  if (n == "STRING") return "'s" + std::to_string(pick(0, 99)) + "'";
  if (n == "WSTRING") return "\"w" + std::to_string(pick(0, 99)) + "\"";
  if (n == "TIME") return "T#" + std::to_string(pick(-5000, 5000)) + "ms";
  if (n == "BYTE" || n == "WORD" || n == "DWORD" || n == "LWORD") {
    char buf[32];
    std::snprintf(buf, sizeof buf, "16#%llX", static_cast<unsigned long long>(pick(0, 255)));
    return buf;
  }
  // Integers: small, so that counters meet their presets and limits now and then.
  const bool unsigned_type = n[0] == 'U';
  return std::to_string(unsigned_type ? pick(0, 4) : pick(-3, 4));
}

TEST(StBlocks, FortesOwnBasicFbsRunFromTheirFilesAsOurCppBlocksDo) {
  // Every basic or simple FB of FORTE's system tests (the event blocks, the X2X conversions)
  // that this runtime also has in C++: the same random sequence of inputs and events through
  // both, every emitted event and value compared. The .fbt is FORTE's; the C++ block ours.
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/events/E_CTU.fbt");
  int compared = 0;
  std::string names;
  std::vector<fs::path> files = {test::external("iec61499/E_CTU.fbt")};  // the IDE library's
  for (const char* folder : {"iec61499/SystemTests/events", "iec61499/SystemTests/convert"})
    for (const auto& entry : fs::directory_iterator(test::external(folder)))
      if (entry.path().extension() == ".fbt") files.push_back(entry.path());
  {
    for (const fs::path& file : files) {
      const fs::directory_entry entry(file);
      rt::TypeLibrary types;
      auto tf = rt::load_type_file(entry.path(), types);
      // Service FBs naming types of other libraries (E_LDU's VSTYLE) are not what this is about.
      if (!tf || !tf->body || !jb::blocks::standard_registry().contains(tf->name)) continue;
      SCOPED_TRACE(entry.path().filename().string());
      auto interpreted = from_fbt(entry.path().string());
      ASSERT_TRUE(interpreted);
      auto native = jb::blocks::standard_registry().create(tf->name);
      ASSERT_TRUE(native) << native.error().message;
      (*native)->set_identity("C", tf->name);
      rt::BlockHarness cpp(std::move(*native));
      std::mt19937 rng(61499);
      std::size_t emitted = 0;
      for (int step = 0; step < 400; ++step) {
        for (const auto& in : tf->interface.data_inputs) {
          const std::string v = random_literal(*in.type, rng);
          interpreted->set(in.name, v);
          cpp.set(in.name, v);
        }
        const auto& events = tf->interface.event_inputs;
        const std::string& e =
            events[std::uniform_int_distribution<std::size_t>(0, events.size() - 1)(rng)].name;
        const auto a = interpreted->fire(e);
        const auto b = cpp.fire(e);
        ASSERT_EQ(a.size(), b.size()) << "step " << step << ": " << e;
        emitted += a.size();
        for (std::size_t k = 0; k < a.size(); ++k) {
          ASSERT_EQ(a[k].event, b[k].event) << "step " << step << ": " << e;
          for (const auto& [port, value] : b[k].data) {
            ASSERT_TRUE(a[k].data.count(port)) << port;
            EXPECT_EQ(a[k][port].to_string(), value.to_string())
                << "step " << step << ": " << e << " -> " << b[k].event << ": " << port;
          }
        }
      }
      EXPECT_GT(emitted, 50u) << "too few events to compare";
      ++compared;
      names += " " + tf->name;
    }
  }
  // E_CTU (the SystemTests' copy holds only its service sequences), E_D_FF, E_PERMIT, E_REND,
  // E_RS, E_SELECT, E_SPLIT, E_SR, E_SWITCH and the fifteen X2X. (E_CTD and E_CTUD have no C++
  // twin here; they run from their files alone.)
  EXPECT_EQ(compared, 24) << names;
}

TEST(StBlocks, AnEccWithSeveralActionsEmitsInOrder) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "ECCs/NoAMultE.fbt");
  auto h = from_fbt(test::external(std::string(kGen) + "ECCs/NoAMultE.fbt"));
  ASSERT_TRUE(h);
  auto o = h->fire("EI");
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].event, "EO");
  EXPECT_EQ(o[3].event, "E3");
}

/// A .fbt written here, for what the generator's files do not show.
fs::path write_fbt(const std::string& name, const std::string& body, const std::string& iface) {
  const fs::path dir = fs::temp_directory_path() / ("jb_st_blocks_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".fbt");
  std::ofstream(file) << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<FBType Name=\"" << name
                      << "\">\n<InterfaceList>" << iface << "</InterfaceList>\n"
                      << body << "\n</FBType>\n";
  return file;
}

const char* kCounterIface =
    "<EventInputs><Event Name=\"REQ\"><With Var=\"N\"/></Event></EventInputs>"
    "<EventOutputs><Event Name=\"CNF\"><With Var=\"Q\"/></Event></EventOutputs>"
    "<InputVars><VarDeclaration Name=\"N\" Type=\"INT\"/></InputVars>"
    "<OutputVars><VarDeclaration Name=\"Q\" Type=\"INT\"/></OutputVars>";

/// A harness around the block of `file`, its data types found on `path` (.dtp files).
std::unique_ptr<rt::BlockHarness> from_fbt_on(const fs::path& file, std::vector<fs::path> path) {
  rt::TypeLoader loader(std::move(path));
  static rt::TypeLibrary types;  // the data types outlive the block
  auto tf = loader.load_file(file, types);
  EXPECT_TRUE(tf) << (tf ? "" : tf.error().message);
  if (!tf) return nullptr;
  auto t = loader.st_type(*tf, file, types);
  EXPECT_TRUE(t) << (t ? "" : t.error().message);
  if (!t) return nullptr;
  auto block = make_block(**t);
  EXPECT_TRUE(block) << (block ? "" : block.error().message);
  if (!block) return nullptr;
  (*block)->set_identity("T", tf->name);
  return std::make_unique<rt::BlockHarness>(std::move(*block));
}

const char* kArrayIface =
    "<EventInputs><Event Name=\"REQ\"><With Var=\"X\"/></Event>"
    "<Event Name=\"AT\"><With Var=\"N\"/></Event></EventInputs>"
    "<EventOutputs><Event Name=\"CNF\"><With Var=\"SUM\"/><With Var=\"MAXV\"/>"
    "<With Var=\"OLDEST\"/></Event><Event Name=\"ATO\"><With Var=\"SUM\"/></Event>"
    "</EventOutputs>"
    "<InputVars><VarDeclaration Name=\"X\" Type=\"INT\" ArraySize=\"5\"/>"
    "<VarDeclaration Name=\"N\" Type=\"DINT\"/></InputVars>"
    "<OutputVars><VarDeclaration Name=\"SUM\" Type=\"INT\"/>"
    "<VarDeclaration Name=\"MAXV\" Type=\"INT\"/><VarDeclaration Name=\"OLDEST\" Type=\"INT\"/>"
    "</OutputVars>";

TEST(StBlocks, ArraysWithTheirBoundsIndexedByConstantsAndByComputedIndices) {
  // X: ARRAY [0..4] OF INT (ArraySize "5"); hist: ARRAY [1..3] OF INT (ArraySize "1..3") with
  // its initial values, kept from event to event: a shift register of the sums.
  const fs::path f = write_fbt(
      "Stats",
      "<SimpleFB><InternalVars><VarDeclaration Name=\"hist\" Type=\"INT\" ArraySize=\"1..3\" "
      "InitialValue=\"[10, 20, 30]\"/></InternalVars>"
      "<Algorithm Name=\"REQ\"><ST><![CDATA[ALGORITHM REQ\n"
      "VAR_TEMP k : DINT; END_VAR\n"
      "SUM := 0; MAXV := X[0];\n"
      "FOR k := 0 TO 4 DO\n"
      "  SUM := SUM + X[k];\n"
      "  IF X[k] > MAXV THEN MAXV := X[k]; END_IF;\n"
      "END_FOR;\n"
      "OLDEST := hist[1];\n"
      "FOR k := 1 TO 2 DO hist[k] := hist[k + 1]; END_FOR;\n"
      "hist[3] := SUM;\n"
      "END_ALGORITHM]]></ST></Algorithm>"
      "<Algorithm Name=\"AT\"><ST Text=\"SUM := X[N];\"/></Algorithm></SimpleFB>",
      kArrayIface);
  auto h = from_fbt(f.string());
  ASSERT_TRUE(h);
  h->set("X", "[3, -7, 12, 0, 5]");
  auto out = h->fire("REQ");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["SUM"].as<std::int16_t>(), 13);
  EXPECT_EQ(out[0]["MAXV"].as<std::int16_t>(), 12);
  EXPECT_EQ(out[0]["OLDEST"].as<std::int16_t>(), 10);  // hist was [10, 20, 30]: now [20, 30, 13]
  h->set("X", "[32767, 1, 0, 0, 0]");                  // the sum wraps as INT does
  out = h->fire("REQ");
  EXPECT_EQ(out[0]["SUM"].as<std::int16_t>(), -32768);
  EXPECT_EQ(out[0]["OLDEST"].as<std::int16_t>(), 20);
  EXPECT_EQ(h->fire("REQ")[0]["OLDEST"].as<std::int16_t>(), 30);
  EXPECT_EQ(h->fire("REQ")[0]["OLDEST"].as<std::int16_t>(), 13);
  // A computed index inside the bounds, at both ends; past either, a fault that names the
  // index, the bounds and the line, and stops the block with its outputs as they were.
  for (auto [n, v] : {std::pair{0, 32767}, {4, 0}, {1, 1}}) {
    h->set("N", std::to_string(n));
    auto at = h->fire("AT");
    ASSERT_EQ(at.size(), 1u) << n;
    EXPECT_EQ(at[0]["SUM"].as<std::int16_t>(), v) << n;
  }
  h->set("N", "-1");
  EXPECT_TRUE(h->fire("AT").empty());
  ASSERT_NE(st_fault(h->block()), nullptr);
  EXPECT_NE(st_fault(h->block())->find("index -1 is outside the array's bounds [0..4]"),
            std::string::npos)
      << *st_fault(h->block());
  EXPECT_NE(st_fault(h->block())->find("algorithm AT, line 1"), std::string::npos);
  EXPECT_TRUE(h->fire("REQ").empty());  // stopped
  // A constant index outside the bounds is an error at load time, with the line and column.
  const fs::path bad =
      write_fbt("StatsBad",
                "<SimpleFB><Algorithm Name=\"REQ\"><ST><![CDATA[ALGORITHM REQ\nSUM := 0;\n"
                "SUM := X[5];\nEND_ALGORITHM]]></ST></Algorithm>"
                "<Algorithm Name=\"AT\"><ST Text=\"SUM := X[N];\"/></Algorithm></SimpleFB>",
                kArrayIface);
  rt::TypeLibrary types;
  auto tf = rt::load_type_file(bad, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto made = make_block(StType{tf->name, bad.string(), tf->interface, tf->body, tf->arrays});
  ASSERT_FALSE(made);
  EXPECT_NE(made.error().message.find("algorithm REQ: line 3, column 10: index 5 is outside "
                                      "'X''s bounds [0..4]"),
            std::string::npos)
      << made.error().message;
  // An array is no value of its own in an expression, and a REAL is no index.
  for (const char* text : {"SUM := X;", "SUM := X[1.5];", "SUM := N[0];",
                           "SUM := X[18446744073709551615];", "SUM := X[-9223372036854775808];"}) {
    const fs::path g =
        write_fbt("StatsWrong",
                  std::string("<SimpleFB><Algorithm Name=\"REQ\"><ST Text=\"") + text +
                      "\"/></Algorithm><Algorithm Name=\"AT\"><ST Text=\"SUM := 0;\"/></Algorithm>"
                      "</SimpleFB>",
                  kArrayIface);
    auto gt = rt::load_type_file(g, types);
    ASSERT_TRUE(gt);
    EXPECT_FALSE(make_block(StType{gt->name, g.string(), gt->interface, gt->body, gt->arrays}))
        << text;
  }
}

TEST(StBlocks, PortsOfSeveralDimensions) {
  // ArraySize "[0..1, 1..3]" is ARRAY [0..1, 1..3]: M[i, j] and M[i][j] are one element; an
  // output "3, 2" is its transpose.
  const fs::path f = write_fbt(
      "Grid",
      "<SimpleFB><Algorithm Name=\"REQ\"><ST><![CDATA[ALGORITHM REQ\n"
      "VAR_TEMP i : INT; j : INT; END_VAR\n"
      "SUM := 0;\n"
      "FOR i := 0 TO 1 DO FOR j := 1 TO 3 DO\n"
      "  SUM := SUM + M[i, j] * (i + 1); T[j - 1, i] := M[i][j];\n"
      "END_FOR; END_FOR;\n"
      "END_ALGORITHM]]></ST></Algorithm></SimpleFB>",
      "<EventInputs><Event Name=\"REQ\"><With Var=\"M\"/></Event></EventInputs>"
      "<EventOutputs><Event Name=\"CNF\"><With Var=\"SUM\"/><With Var=\"T\"/></Event>"
      "</EventOutputs><InputVars><VarDeclaration Name=\"M\" Type=\"INT\" "
      "ArraySize=\"[0..1, 1..3]\"/></InputVars><OutputVars><VarDeclaration Name=\"SUM\" "
      "Type=\"DINT\"/><VarDeclaration Name=\"T\" Type=\"INT\" ArraySize=\"3, 2\"/></OutputVars>");
  auto h = from_fbt_on(f, {f.parent_path()});
  ASSERT_TRUE(h);
  h->set("M", "[[1, 2, 3], [4, 5, 6]]");
  auto out = h->fire("REQ");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["SUM"].as<std::int32_t>(), 1 + 2 + 3 + 2 * (4 + 5 + 6));
  EXPECT_EQ(out[0]["T"].to_string(), "[[1, 4], [2, 5], [3, 6]]");
  // An index past an inner bound is refused at load time where it is a constant.
  const fs::path g = write_fbt(
      "GridPast",
      "<SimpleFB><Algorithm Name=\"REQ\"><ST Text=\"SUM := M[0, 4];\"/></Algorithm></SimpleFB>",
      "<EventInputs><Event Name=\"REQ\"><With Var=\"M\"/></Event></EventInputs>"
      "<EventOutputs><Event Name=\"CNF\"><With Var=\"SUM\"/></Event></EventOutputs>"
      "<InputVars><VarDeclaration Name=\"M\" Type=\"INT\" ArraySize=\"[0..1, 1..3]\"/>"
      "</InputVars><OutputVars><VarDeclaration Name=\"SUM\" Type=\"DINT\"/></OutputVars>");
  rt::TypeLibrary types;
  rt::TypeLoader loader({g.parent_path()});
  auto tf = loader.load_file(g, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto t = loader.st_type(*tf, g, types);
  ASSERT_TRUE(t) << t.error().message;
  auto block = make_block(**t);
  ASSERT_FALSE(block);
  EXPECT_NE(block.error().message.find("outside"), std::string::npos) << block.error().message;
}

TEST(StBlocks, StructsFromTheirDtpFieldsAndWholeAssignments) {
  // A struct of this project's (a .dtp beside the block): fields read and assigned, a whole
  // struct copied, an array of structs indexed at run time.
  const fs::path f = write_fbt(
      "Scale",
      "<SimpleFB><InternalVars><VarDeclaration Name=\"last\" Type=\"Point\" ArraySize=\"2\"/>"
      "</InternalVars><Algorithm Name=\"REQ\"><ST><![CDATA[ALGORITHM REQ\n"
      "Q := P;\n"
      "Q.X := P.X * 2.0;\n"
      "Q.TAG := CONCAT(P.TAG, '!');\n"
      "last[I MOD 2] := Q;\n"
      "last[I MOD 2].Y := last[I MOD 2].Y + 1.0;\n"
      "YS := last[0].Y + last[1].Y;\n"
      "END_ALGORITHM]]></ST></Algorithm></SimpleFB>",
      "<EventInputs><Event Name=\"REQ\"><With Var=\"P\"/><With Var=\"I\"/></Event></EventInputs>"
      "<EventOutputs><Event Name=\"CNF\"><With Var=\"Q\"/><With Var=\"YS\"/></Event>"
      "</EventOutputs><InputVars><VarDeclaration Name=\"P\" Type=\"Point\"/>"
      "<VarDeclaration Name=\"I\" Type=\"INT\"/></InputVars>"
      "<OutputVars><VarDeclaration Name=\"Q\" Type=\"Point\"/>"
      "<VarDeclaration Name=\"YS\" Type=\"LREAL\"/></OutputVars>");
  std::ofstream(f.parent_path() / "Point.dtp")
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<DataType Name=\"Point\"><StructuredType>"
         "<VarDeclaration Name=\"X\" Type=\"LREAL\"/><VarDeclaration Name=\"Y\" Type=\"LREAL\"/>"
         "<VarDeclaration Name=\"TAG\" Type=\"STRING\"/></StructuredType></DataType>\n";
  auto h = from_fbt_on(f, {f.parent_path()});
  ASSERT_TRUE(h);
  h->set("P", "(X := 1.5, Y := 4.0, TAG := 'p')");
  h->set("I", "0");
  auto out = h->fire("REQ");
  ASSERT_EQ(out.size(), 1u);
  const std::string q = out[0]["Q"].to_string();
  EXPECT_NE(q.find("X := 3.0"), std::string::npos) << q;
  EXPECT_NE(q.find("Y := 4.0"), std::string::npos) << q;
  EXPECT_NE(q.find("TAG := 'p!'"), std::string::npos) << q;
  EXPECT_EQ(out[0]["YS"].as<double>(), 5.0);  // last[0].Y = 4 + 1, last[1].Y = 0
  h->set("I", "1");
  EXPECT_EQ(h->fire("REQ")[0]["YS"].as<double>(), 10.0);
  // A field the type does not have, named in the error.
  const fs::path g = write_fbt(
      "ScaleBad",
      "<SimpleFB><Algorithm Name=\"REQ\"><ST Text=\"Q.Z := 1.0;\"/></Algorithm></SimpleFB>",
      "<EventInputs><Event Name=\"REQ\"/></EventInputs><EventOutputs><Event Name=\"CNF\"/>"
      "</EventOutputs><OutputVars><VarDeclaration Name=\"Q\" Type=\"Point\"/></OutputVars>");
  rt::TypeLoader loader({g.parent_path()});
  rt::TypeLibrary types;
  auto tf = loader.load_file(g, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto made = make_block(StType{tf->name, g.string(), tf->interface, tf->body, tf->arrays});
  ASSERT_FALSE(made);
  EXPECT_NE(made.error().message.find("'Point' has no field 'Z'"), std::string::npos)
      << made.error().message;
}

TEST(StBlocks, The4diacComplianceTestsStructType) {
  // structtype.dtp of eclipse-4diac/4diac-examples' compliance tests: BOOL, INT, UINT, WORD.
  JB_REQUIRE_EXTERNAL("iec61499/structtype.dtp");
  const fs::path f = write_fbt(
      "UsesStructtype",
      "<SimpleFB><Algorithm Name=\"REQ\"><ST><![CDATA[ALGORITHM REQ\n"
      "O := S;\n"
      "O.VAR1 := NOT S.VAR1;\n"
      "O.VAR2 := S.VAR2 - 1;\n"
      "O.VAR3 := S.VAR3 + 1;\n"
      "O.VAR4 := S.VAR4 XOR 16#FFFF;\n"
      "LOW := S.VAR4.%B0;\n"
      "END_ALGORITHM]]></ST></Algorithm></SimpleFB>",
      "<EventInputs><Event Name=\"REQ\"><With Var=\"S\"/></Event></EventInputs>"
      "<EventOutputs><Event Name=\"CNF\"><With Var=\"O\"/><With Var=\"LOW\"/></Event>"
      "</EventOutputs><InputVars><VarDeclaration Name=\"S\" Type=\"structtype\"/></InputVars>"
      "<OutputVars><VarDeclaration Name=\"O\" Type=\"structtype\"/>"
      "<VarDeclaration Name=\"LOW\" Type=\"BYTE\"/></OutputVars>");
  auto h = from_fbt_on(f, {f.parent_path(), test::external("iec61499")});
  ASSERT_TRUE(h);
  // The file's initial values (true, INT#-5, UINT#17, 16#AFFE) are where S starts.
  auto first = h->fire("REQ");
  ASSERT_EQ(first.size(), 1u);
  const std::string o1 = first[0]["O"].to_string();
  EXPECT_EQ(o1, "(VAR1 := FALSE, VAR2 := -6, VAR3 := 18, VAR4 := 16#5001)");
  h->set("S", "(VAR1 := TRUE, VAR2 := -32768, VAR3 := 65535, VAR4 := 16#AFFE)");
  auto out = h->fire("REQ");
  ASSERT_EQ(out.size(), 1u);
  const std::string o = out[0]["O"].to_string();
  // INT and UINT wrap; 16#AFFE XOR 16#FFFF = 16#5001; its low byte 16#FE.
  EXPECT_NE(o.find("VAR1 := FALSE"), std::string::npos) << o;
  EXPECT_NE(o.find("VAR2 := 32767"), std::string::npos) << o;
  EXPECT_NE(o.find("VAR3 := 0"), std::string::npos) << o;
  EXPECT_NE(o.find("VAR4 := 16#5001"), std::string::npos) << o;
  EXPECT_EQ(out[0]["LOW"].to_string(), "16#FE");
}

TEST(StBlocks, AFileRunsInsteadOfTheCppBlockOfItsNameOnlyWhenAskedTo) {
  // A user's own E_CTU beside the system (it counts by two): by default the C++ E_CTU wins;
  // with prefer_type_files (jb run --prefer-type-files) the file runs.
  const fs::path f = write_fbt(
      "E_CTU",
      "<SimpleFB><Algorithm Name=\"CU\"><ST Text=\"CV := CV + 2; Q := CV >= PV;\"/></Algorithm>"
      "<Algorithm Name=\"R\"><ST Text=\"CV := 0; Q := FALSE;\"/></Algorithm></SimpleFB>",
      "<EventInputs><Event Name=\"CU\"><With Var=\"PV\"/></Event><Event Name=\"R\"/>"
      "</EventInputs><EventOutputs><Event Name=\"CUO\"><With Var=\"Q\"/><With Var=\"CV\"/>"
      "</Event><Event Name=\"RO\"><With Var=\"Q\"/><With Var=\"CV\"/></Event></EventOutputs>"
      "<InputVars><VarDeclaration Name=\"PV\" Type=\"UINT\"/></InputVars><OutputVars>"
      "<VarDeclaration Name=\"Q\" Type=\"BOOL\"/><VarDeclaration Name=\"CV\" Type=\"UINT\"/>"
      "</OutputVars>");
  const fs::path sys = f.parent_path() / "own_ctu.sys";
  std::ofstream(sys) << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
                        "<FB Name=\"C\" Type=\"E_CTU\"/></SubAppNetwork></Application>"
                        "<Device Name=\"PC\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
                        "<Mapping From=\"App.C\" To=\"PC.R.C\"/></System>";
  for (bool prefer : {false, true}) {
    rt::SystemOptions o = jb::test::standard_options();
    o.manual_clock = true;
    o.prefer_type_files = prefer;
    auto s = rt::System::load(sys, o);
    ASSERT_TRUE(s) << s.error().message;
    (*s)->start_manual();
    rt::Block* c = (*s)->find("App.C");
    ASSERT_TRUE(c);
    EXPECT_EQ(st_fault(*c) != nullptr, prefer) << "runs from the file: " << prefer;
    c->resource()->enqueue(rt::EventTarget{c, 0});  // CU
    (*s)->run_until_idle();
    const int cv = c->interface().find_data_output("CV");
    EXPECT_EQ(*static_cast<const std::uint16_t*>(c->data_output_storage(cv)), prefer ? 2 : 1);
  }
  // A file of that name that cannot run (an algorithm in LD) leaves the C++ block, warned of.
  const fs::path other = f.parent_path() / "ld";
  fs::create_directories(other);
  std::ofstream(other / "E_CTU.fbt")
      << "<FBType Name=\"E_CTU\"><InterfaceList><EventInputs><Event Name=\"CU\"/>"
         "</EventInputs></InterfaceList><SimpleFB><Algorithm Name=\"CU\"><Other Language=\"LD\" "
         "Text=\"\"/></Algorithm></SimpleFB></FBType>";
  std::ofstream(other / "own_ctu.sys") << std::ifstream(sys).rdbuf();
  rt::SystemOptions o = jb::test::standard_options();
  o.manual_clock = true;
  o.prefer_type_files = true;
  auto s = rt::System::load(other / "own_ctu.sys", o);
  ASSERT_TRUE(s) << s.error().message;
  rt::Block* c = (*s)->find("App.C");
  ASSERT_TRUE(c);
  EXPECT_EQ(st_fault(*c), nullptr);  // the C++ E_CTU
}

TEST(StBlocks, ATypeErrorNamesTheFileTheAlgorithmAndTheLine) {
  const fs::path f = write_fbt("BadType",
                               "<SimpleFB><Algorithm Name=\"REQ\"><ST><![CDATA[ALGORITHM REQ\n"
                               "Q := N;\nQ := 2.5;\nEND_ALGORITHM]]></ST></Algorithm></SimpleFB>",
                               kCounterIface);
  rt::TypeLibrary types;
  auto tf = rt::load_type_file(f, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto b = make_block(StType{tf->name, f.string(), tf->interface, tf->body, tf->arrays});
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("BadType.fbt:"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("algorithm REQ: line 3, column 6: 'Q' is INT: a real "
                                   "literal needs a conversion"),
            std::string::npos)
      << b.error().message;
}

TEST(StBlocks, ALoopOfAlwaysTrueTransitionsIsRefusedAtLoadTime) {
  const fs::path f =
      write_fbt("Spinner",
                "<BasicFB><ECC><ECState Name=\"START\"/><ECState Name=\"A\"/><ECState Name=\"B\"/>"
                "<ECTransition Source=\"START\" Destination=\"A\" Condition=\"REQ\"/>"
                "<ECTransition Source=\"A\" Destination=\"B\" Condition=\"1\"/>"
                "<ECTransition Source=\"B\" Destination=\"A\" Condition=\"1\"/></ECC></BasicFB>",
                kCounterIface);
  rt::TypeLibrary types;
  auto tf = rt::load_type_file(f, types);
  ASSERT_TRUE(tf) << tf.error().message;
  auto r = check_type(StType{tf->name, f.string(), tf->interface, tf->body, tf->arrays});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("A -> B -> A are always true"), std::string::npos)
      << r.error().message;
}

TEST(StBlocks, AFaultStopsTheBlockAndNothingElse) {
  const fs::path f =
      write_fbt("Divider",
                "<SimpleFB><Algorithm Name=\"REQ\"><ST Text=\"Q := 100 / N;\"/></Algorithm>"
                "</SimpleFB>",
                kCounterIface);
  auto h = from_fbt(f.string());
  ASSERT_TRUE(h);
  h->set("N", "4");
  EXPECT_EQ(h->fire("REQ")[0]["Q"].as<std::int16_t>(), 25);
  h->set("N", "0");
  EXPECT_TRUE(h->fire("REQ").empty());  // the fault: nothing emitted
  ASSERT_NE(st_fault(h->block()), nullptr);
  EXPECT_EQ(*st_fault(h->block()), "algorithm REQ, line 1: division by zero");
  h->set("N", "5");
  EXPECT_TRUE(h->fire("REQ").empty());  // stopped for good
}

TEST(StBlocks, ASystemOfUserDrawnBlocksRunsFromItsFiles) {
  // A debounced counter: a basic FB that counts a rising input only after it was seen high on
  // two REQs in a row, and a simple FB that doubles the count; a system with both, loaded from
  // the files alone.
  const fs::path deb = write_fbt(
      "Debounce",
      "<BasicFB><InternalVars><VarDeclaration Name=\"seen\" Type=\"USINT\" InitialValue=\"0\"/>"
      "</InternalVars><ECC><ECState Name=\"START\"/>"
      "<ECState Name=\"Check\"><ECAction Algorithm=\"check\"/></ECState>"
      "<ECState Name=\"Count\"><ECAction Algorithm=\"count\" Output=\"CNF\"/></ECState>"
      "<ECTransition Source=\"START\" Destination=\"Check\" Condition=\"REQ\"/>"
      "<ECTransition Source=\"Check\" Destination=\"Count\" Condition=\"seen = 2\"/>"
      "<ECTransition Source=\"Check\" Destination=\"START\" Condition=\"1\"/>"
      "<ECTransition Source=\"Count\" Destination=\"START\" Condition=\"1\"/></ECC>"
      "<Algorithm Name=\"check\"><ST Text=\"IF N &gt; 0 THEN seen := MIN(seen + 1, 3); ELSE "
      "seen := 0; END_IF;\"/></Algorithm>"
      "<Algorithm Name=\"count\"><ST Text=\"Q := Q + 1;\"/></Algorithm></BasicFB>",
      kCounterIface);
  write_fbt("Double",
            "<SimpleFB><Algorithm Name=\"REQ\"><ST Text=\"Q := N * 2;\"/></Algorithm></SimpleFB>",
            kCounterIface);
  const fs::path sys = deb.parent_path() / "debounced.sys";
  std::ofstream(sys)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"D\" Type=\"Debounce\"/><FB Name=\"X\" Type=\"Double\"/>"
         "<EventConnections><Connection Source=\"D.CNF\" Destination=\"X.REQ\"/>"
         "</EventConnections><DataConnections><Connection Source=\"D.Q\" Destination=\"X.N\"/>"
         "</DataConnections></SubAppNetwork></Application>"
         "<Device Name=\"PC\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
         "<Mapping From=\"App.D\" To=\"PC.R.D\"/><Mapping From=\"App.X\" To=\"PC.R.X\"/>"
         "</System>";
  rt::SystemOptions o = jb::test::standard_options();
  o.manual_clock = true;
  auto s = rt::System::load(sys, o);
  ASSERT_TRUE(s) << s.error().message;
  (*s)->start_manual();
  rt::Block* d = (*s)->find("App.D");
  rt::Block* x = (*s)->find("App.X");
  ASSERT_TRUE(d && x);
  auto fire = [&](std::int16_t n) {
    *static_cast<std::int16_t*>(d->data_input_storage(0)) = n;
    d->resource()->enqueue(rt::EventTarget{d, 0});
    (*s)->run_until_idle();
  };
  // High, high: counted once (Q = 1, doubled: 2); high again: the count stays (seen saturates
  // at 3, not 2); low, high, high: counted again.
  for (std::int16_t n : {1, 1}) fire(n);
  EXPECT_EQ(*static_cast<const std::int16_t*>(x->data_output_storage(0)), 2);
  fire(1);
  EXPECT_EQ(*static_cast<const std::int16_t*>(d->data_output_storage(0)), 1);
  for (std::int16_t n : {0, 1, 1}) fire(n);
  EXPECT_EQ(*static_cast<const std::int16_t*>(d->data_output_storage(0)), 2);
  EXPECT_EQ(*static_cast<const std::int16_t*>(x->data_output_storage(0)), 4);
}

TEST(StBlocks, TheCodeGeneratorsAdapterBlocksRunThroughTheirPlugsAndSockets) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "Adapters/NewAdapter.fbt");
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/events/ATimeOut.adp");
  const fs::path dir = test::external(std::string(kGen) + "Adapters/");
  const fs::path events = test::external("iec61499/SystemTests/events/");
  // A plug has the adapter's directions: NewAdapter's TestAdapter.EO goes out with
  // TestAdapter.D0 := I + 1; its TestAdapter.EI comes in with TestAdapter.DI, which OUT copies to
  // O. The file WITHs no input to EI: I is never sampled and stays 0.
  auto plug = from_fbt_on(dir / "NewAdapter.fbt", {dir});
  ASSERT_TRUE(plug);
  plug->set("I", "5");
  auto out = plug->fire("EI");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].event, "TestAdapter.EO");
  EXPECT_EQ(out[0]["TestAdapter.D0"].as<std::int16_t>(), 1);
  plug->set("TestAdapter.DI", "41");
  out = plug->fire("TestAdapter.EI");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].event, "EO");
  EXPECT_EQ(out[0]["O"].as<std::int16_t>(), 41);
  // A socket mirrors them: NewAdapter2 takes TestAdapter.EO in and sends TestAdapter.EI out.
  auto socket = from_fbt_on(dir / "NewAdapter2.fbt", {dir});
  ASSERT_TRUE(socket);
  socket->set("TestAdapter.D0", "-7");
  out = socket->fire("TestAdapter.EO");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["O"].as<std::int16_t>(), -7);
  out = socket->fire("EI");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].event, "TestAdapter.EI");
  EXPECT_EQ(out[0]["TestAdapter.DI"].as<std::int16_t>(), -7);  // OUT: DI := D0
  // An adapter's event as a transition's condition (ATimeOut from the events library): from
  // State only TimeOut leads on, to EO.
  auto timeout = from_fbt_on(dir / "AdapterTransition.fbt", {dir, events});
  ASSERT_TRUE(timeout);
  EXPECT_TRUE(timeout->fire("ATimeOut.TimeOut").empty());  // START waits for EI
  out = timeout->fire("EI");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].event, "ATimeOut.START");
  EXPECT_TRUE(timeout->fire("EI").empty());  // State waits for TimeOut
  out = timeout->fire("ATimeOut.TimeOut");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].event, "EO");
  // An adapter's data in algorithms: DT := T#10ms goes out with START; read back, into O.
  auto existing = from_fbt_on(dir / "ExistingAdapter.fbt", {dir, events});
  ASSERT_TRUE(existing);
  out = existing->fire("EI");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].event, "ATimeOut.START");
  EXPECT_EQ(out[0]["ATimeOut.DT"].to_string(), "T#10ms");
  out = existing->fire("ATimeOut.TimeOut");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["O"].to_string(), "T#10ms");
  // ExistingAdapter2 assigns the socket's TIME DT to its INT O (and its guard names an adapter
  // it does not have, [TestAdapter.CNF]): refused, with the file, the line and the reason.
  rt::TypeLoader loader({dir, events});
  rt::TypeLibrary types;
  auto tf = loader.load_file(dir / "ExistingAdapter2.fbt", types);
  ASSERT_TRUE(tf) << tf.error().message;
  std::string why;
  if (auto t = loader.st_type(*tf, dir / "ExistingAdapter2.fbt", types); !t)
    why = t.error().message;
  else if (auto b = make_block(**t); !b)
    why = b.error().message;
  EXPECT_NE(why.find("ExistingAdapter2.fbt:"), std::string::npos) << why;
  EXPECT_NE(why.find("'O' is INT, the value is TIME"), std::string::npos) << why;
}

TEST(StBlocks, APlugAndASocketDrawnInTheIdeTalkOverAnAdapterConnection) {
  JB_REQUIRE_EXTERNAL(std::string(kGen) + "Adapters/NewAdapter.fbt");
  const fs::path dir = test::external(std::string(kGen) + "Adapters/");
  const fs::path sys = write_fbt("Unused", "", "").parent_path() / "adapters.sys";
  std::ofstream(sys)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"P\" Type=\"NewAdapter\"/><FB Name=\"Q\" Type=\"NewAdapter2\"/>"
         "<FB Name=\"M\" Type=\"TestSocketAndPlug\"/>"
         "<FB Name=\"E\" Type=\"TestSocketAndPlug_Socket\"/>"
         "<AdapterConnections><Connection Source=\"P.TestAdapter\" "
         "Destination=\"Q.TestAdapter\"/><Connection Source=\"M.AdpPlug\" "
         "Destination=\"E.TestAdapter\"/></AdapterConnections></SubAppNetwork></Application>"
         "<Device Name=\"PC\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
         "<Mapping From=\"App.P\" To=\"PC.R.P\"/><Mapping From=\"App.Q\" To=\"PC.R.Q\"/>"
         "<Mapping From=\"App.M\" To=\"PC.R.M\"/><Mapping From=\"App.E\" To=\"PC.R.E\"/>"
         "</System>";
  rt::SystemOptions o = jb::test::standard_options();
  o.manual_clock = true;
  o.type_path = {dir};
  auto s = rt::System::load(sys, o);
  ASSERT_TRUE(s) << s.error().message;
  (*s)->start_manual();
  rt::Block* p = (*s)->find("App.P");
  rt::Block* q = (*s)->find("App.Q");
  ASSERT_TRUE(p && q);
  auto o_of = [](rt::Block* b) {
    return *static_cast<const std::int16_t*>(
        b->data_output_storage(b->interface().find_data_output("O")));
  };
  auto fire = [&](rt::Block* b, const char* event) {
    b->resource()->enqueue(
        rt::EventTarget{b, static_cast<std::uint32_t>(b->interface().find_event_input(event))});
    (*s)->run_until_idle();
  };
  for (std::int16_t i : {5, 9, -1}) {
    // (I is set in the block itself: no event samples it.) P.EI: D0 := I + 1 crosses to Q with
    // TestAdapter.EO; Q: O := D0, DI := D0. Q.EI: DI crosses
    // back with TestAdapter.EI; P: O := DI.
    *static_cast<std::int16_t*>(p->data_input_storage(p->interface().find_data_input("I"))) = i;
    fire(p, "EI");
    EXPECT_EQ(o_of(q), i + 1);
    fire(q, "EI");
    EXPECT_EQ(o_of(p), i + 1);
  }
  // A block with a plug and a socket: E.EI sends DI to M's plug (TestAdapter.EI), M sends it back
  // (AdpPlug.D0 := AdpPlug.DI, AdpPlug.EO), and E puts it out as D0.
  rt::Block* m = (*s)->find("App.M");
  rt::Block* e = (*s)->find("App.E");
  ASSERT_TRUE(m && e);
  for (std::int16_t di : {12, -300}) {
    *static_cast<std::int16_t*>(e->data_input_storage(e->interface().find_data_input("DI"))) = di;
    fire(e, "EI");
    EXPECT_EQ(*static_cast<const std::int16_t*>(
                  e->data_output_storage(e->interface().find_data_output("D0"))),
              di);
  }
}

}  // namespace
}  // namespace jb::st
