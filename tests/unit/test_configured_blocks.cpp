// Blocks configured by their type name (STRUCT_MUX_1<S>, STRUCT_DEMUX_1<S>, ARRAY2VALUES_n_T,
// VALUES2ARRAY_n_T, ARRAY2ARRAY_n_T: FORTE's generic blocks) and the instance-path blocks:
// their interfaces against the IDE libraries' files, their behaviour in systems written as the
// IDE writes them (a structure chosen in the StructuredType attribute), with values worked out by
// hand, and every wrong configuration refused with a message naming the block.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>

#include "external_data.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/type_registry.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "scratch_project.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;

TEST(ConfiguredBlocks, TheLibrariesArrayAndInstancePathTypesHaveTheirFilesInterfaces) {
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-3.0");
  JB_REQUIRE_EXTERNAL("iec61499/typelibrary-2.x");
  const fs::path root = test::external_root() / "iec61499";
  int compared = 0;
  for (const char* dir : {"typelibrary-3.0/utils-1.0.0/typelib", "typelibrary-2.x/utils"}) {
    for (const char* name : {"ARRAY2VALUES_2_LREAL", "VALUES2ARRAY_2_LREAL", "ARRAY2ARRAY_2_LREAL",
                             "GetInstancePath", "GetInstancePathAndName"}) {
      const fs::path file = root / dir / (std::string(name) + ".fbt");
      if (!fs::exists(file)) continue;  // the instance-path blocks are 3.0's only
      TypeLibrary types = jb::test::standard_types();
      auto tf = load_type_file(file, types);
      ASSERT_TRUE(tf) << tf.error().message;
      auto made = jb::blocks::standard_registry().create(name);
      ASSERT_TRUE(made) << name << ": " << made.error().message;
      EXPECT_EQ(test::interface_text((*made)->interface()), test::interface_text(tf->interface))
          << file;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 8);  // three array types in each library, two path types in 3.0
}

/// A scratch project with the structure Point (X: LREAL, Y: INT).
class Project : public test::ScratchProject {
 public:
  Project() : ScratchProject("configured") {
    std::ofstream(dir() / "Point.dtp")
        << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<DataType Name=\"Point\"><StructuredType>"
           "<VarDeclaration Name=\"X\" Type=\"LREAL\"/><VarDeclaration Name=\"Y\" Type=\"INT\"/>"
           "</StructuredType></DataType>\n";
  }
};

void fire(System& s, const std::string& fb) {
  Block* b = s.find("App." + fb);
  ASSERT_NE(b, nullptr) << fb;
  b->resource()->enqueue(EventTarget{b, 0});  // REQ
  s.run_until_idle();
}

template <class T>
T out(System& s, const std::string& fb, const char* port) {
  Block* b = s.find("App." + fb);
  return *static_cast<const T*>(b->data_output_storage(b->interface().find_data_output(port)));
}

const char* kStruct = "<Attribute Name=\"StructuredType\" Type=\"STRING\" Value=\"Point\"/>";

TEST(ConfiguredBlocks, AStructureMadeOfItsMembersAndTakenApartAgainAsTheIdeWritesThem) {
  // MUX (X := 2.5, Y := -7) -> DEMUX: its outputs X and Y are the values put in.
  Project p;
  auto s = p.load(std::string("<FB Name=\"MUX\" Type=\"STRUCT_MUX\">") + kStruct +
                      "<Parameter Name=\"X\" Value=\"2.5\"/><Parameter Name=\"Y\" Value=\"-7\"/>"
                      "</FB><FB Name=\"DEMUX\" Type=\"STRUCT_DEMUX\">" +
                      kStruct +
                      "</FB><EventConnections><Connection Source=\"MUX.CNF\" "
                      "Destination=\"DEMUX.REQ\"/></EventConnections><DataConnections>"
                      "<Connection Source=\"MUX.OUT\" Destination=\"DEMUX.IN\"/></DataConnections>",
                  {"MUX", "DEMUX"});
  ASSERT_TRUE(s) << s.error().message;
  Block* mux = (*s)->find("App.MUX");
  EXPECT_EQ(mux->type_name(), "STRUCT_MUX_1Point");  // as the IDE deploys it to FORTE
  EXPECT_EQ(test::interface_text(mux->interface()),
            "REQ(X,Y,) -> CNF(OUT,) | X:LREAL Y:INT | OUT:Point ");
  fire(**s, "MUX");
  EXPECT_EQ(out<double>(**s, "DEMUX", "X"), 2.5);
  EXPECT_EQ(out<std::int16_t>(**s, "DEMUX", "Y"), -7);
}

TEST(ConfiguredBlocks, ArraysToValuesAndBackThroughATwoFilesArraySize) {
  // A user's simple FB with an ArraySize="3" INT output (its own ARRAY [0..2] OF INT) feeds
  // ARRAY2ARRAY_3_INT -> ARRAY2VALUES_3_INT -> VALUES2ARRAY_3_INT: [4, -5, 6] all the way.
  Project p;
  std::ofstream(p.dir() / "Three.fbt")
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<FBType Name=\"Three\"><InterfaceList>"
         "<EventInputs><Event Name=\"REQ\"/></EventInputs><EventOutputs><Event Name=\"CNF\">"
         "<With Var=\"A\"/></Event></EventOutputs><OutputVars><VarDeclaration Name=\"A\" "
         "Type=\"INT\" ArraySize=\"3\"/></OutputVars></InterfaceList><SimpleFB><Algorithm "
         "Name=\"REQ\"><ST Text=\"A[0] := 4; A[1] := -5; A[2] := 6;\"/></Algorithm></SimpleFB>"
         "</FBType>\n";
  auto s = p.load(
      "<FB Name=\"T\" Type=\"Three\"/><FB Name=\"COPY\" Type=\"ARRAY2ARRAY_3_INT\"/>"
      "<FB Name=\"SPLIT\" Type=\"ARRAY2VALUES_3_INT\"/><FB Name=\"JOIN\" "
      "Type=\"VALUES2ARRAY_3_INT\"/><EventConnections>"
      "<Connection Source=\"T.CNF\" Destination=\"COPY.REQ\"/>"
      "<Connection Source=\"COPY.CNF\" Destination=\"SPLIT.REQ\"/>"
      "<Connection Source=\"SPLIT.CNF\" Destination=\"JOIN.REQ\"/></EventConnections>"
      "<DataConnections><Connection Source=\"T.A\" Destination=\"COPY.IN\"/>"
      "<Connection Source=\"COPY.OUT\" Destination=\"SPLIT.IN\"/>"
      "<Connection Source=\"SPLIT.OUT_1\" Destination=\"JOIN.IN_1\"/>"
      "<Connection Source=\"SPLIT.OUT_2\" Destination=\"JOIN.IN_2\"/>"
      "<Connection Source=\"SPLIT.OUT_3\" Destination=\"JOIN.IN_3\"/></DataConnections>",
      {"T", "COPY", "SPLIT", "JOIN"});
  ASSERT_TRUE(s) << s.error().message;
  fire(**s, "T");
  EXPECT_EQ(out<std::int16_t>(**s, "SPLIT", "OUT_1"), 4);
  EXPECT_EQ(out<std::int16_t>(**s, "SPLIT", "OUT_2"), -5);
  EXPECT_EQ(out<std::int16_t>(**s, "SPLIT", "OUT_3"), 6);
  Block* join = (*s)->find("App.JOIN");
  const auto* a = static_cast<const std::int16_t*>(join->data_output_storage(0));
  EXPECT_EQ(a[0], 4);
  EXPECT_EQ(a[1], -5);
  EXPECT_EQ(a[2], 6);
}

TEST(ConfiguredBlocks, AWrongConfigurationIsRefusedNamingTheBlockAndWhy) {
  Project p;
  struct Case {
    std::string fb;
    std::string says;
  };
  for (const Case& c : std::vector<Case>{
           {"<FB Name=\"M\" Type=\"STRUCT_MUX\"/>", "StructuredType"},
           {"<FB Name=\"M\" Type=\"STRUCT_MUX_1Nowhere\"/>", "unknown data type 'Nowhere'"},
           {"<FB Name=\"M\" Type=\"STRUCT_DEMUX_1LREAL\"/>", "'LREAL' is no structure"},
           {"<FB Name=\"M\" Type=\"ARRAY2VALUES_1_LREAL\"/>", "from 2"},
           {"<FB Name=\"M\" Type=\"VALUES2ARRAY_2_NOPE\"/>", "unknown data type 'NOPE'"},
           {"<FB Name=\"M\" Type=\"ARRAY2VALUES_2_Point\"/>", "built-in type"},
           {"<FB Name=\"M\" Type=\"ARRAY2ARRAY_X_INT\"/>", "the number of elements"}}) {
    auto s = p.load(c.fb, {"M"});
    ASSERT_FALSE(s) << c.fb;
    EXPECT_NE(s.error().message.find("block 'App.M'"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(c.says), std::string::npos) << s.error().message;
  }
}

TEST(ConfiguredBlocks, TheInstancePathIsTheApplicationsWithItsSeparator) {
  // GP in the subapplication SUB of App: App/SUB/GP; GN with Sep ':' gives App:SUB and GN.
  Project p;
  auto s = p.load(
      "<SubApp Name=\"SUB\"><SubAppInterfaceList/><SubAppNetwork>"
      "<FB Name=\"GP\" Type=\"GetInstancePath\"/>"
      "<FB Name=\"GN\" Type=\"GetInstancePathAndName\"><Parameter Name=\"Sep\" Value=\"':'\"/></FB>"
      "</SubAppNetwork></SubApp>",
      {"SUB"});
  ASSERT_TRUE(s) << s.error().message;
  for (const char* fb : {"SUB.GP", "SUB.GN"}) fire(**s, fb);
  EXPECT_EQ(out<std::string>(**s, "SUB.GP", "Path"), "App/SUB/GP");
  EXPECT_EQ(out<std::string>(**s, "SUB.GN", "Path"), "App:SUB");
  EXPECT_EQ(out<std::string>(**s, "SUB.GN", "Name"), "GN");
}

}  // namespace
}  // namespace jb::rt
