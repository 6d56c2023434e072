// A run that cannot run says so: a block's INIT that fails for a reason of its own (a model that
// does not load) ends `jb run` with exit code 4 and a line naming the block and the reason, before
// any cycle; and a generated file runs from any folder, its MODEL relative to the file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "command.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::shell;

/// A scratch folder with an empty folder "elsewhere" to run from.
struct Scratch : test::ScratchDir {
  Scratch() : ScratchDir("jb_run_outcomes") { fs::create_directories(path / "elsewhere"); }
};

using test::read_file;

using test::model_of;

TEST(RunOutcomes, AGeneratedFileRunsFromAnyFolderItsModelRelativeToTheFile) {
  Scratch dir;
  const fs::path file = dir.path / "other" / "long.sys";
  const CommandResult gen =
      shell(std::string(JB_BINARY) + " gen scara --devices per-joint -o '" + file.string() + "'");
  ASSERT_EQ(gen.code, 0) << gen.out;
  const std::string model = model_of(read_file(file));
  ASSERT_FALSE(model.empty());
  EXPECT_FALSE(fs::path(model).is_absolute()) << model;
  EXPECT_TRUE(fs::exists(file.parent_path() / model)) << model;
  // From another folder, by a relative path: every cycle runs.
  const CommandResult run = shell("cd '" + (dir.path / "elsewhere").string() + "' && " + JB_BINARY +
                                  " run ../other/long.sys --for 60s");
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("drive 'arm' made 1500 steps"), std::string::npos) << run.out;
}

TEST(RunOutcomes, AModelThatDoesNotLoadFailsTheStartNamingTheBlock) {
  Scratch dir;
  std::string text = read_file(JB_EXAMPLES_DIR "/scara_line.sys");
  const std::string model = model_of(text);
  ASSERT_FALSE(model.empty());
  text.replace(text.find(model), model.size(), "robots/no_such_arm.urdf");
  const fs::path file = dir.path / "bad_model.sys";
  std::ofstream(file) << text;
  const CommandResult run =
      shell(std::string(JB_BINARY) + " run '" + file.string() + "' --for 60s");
  EXPECT_EQ(run.code, 4) << run.out;  // the README's "the system did not start"
  EXPECT_NE(run.out.find("INIT failed: ScaraLine.SIM: MODEL: " +
                         (dir.path / "robots/no_such_arm.urdf").string() +
                         ": cannot open the file ('robots/no_such_arm.urdf', relative to the "
                         "system file's folder); the system did not start"),
            std::string::npos)
      << run.out;
  // It ended at once, not after --for: no arm was made, so nothing moved.
  EXPECT_EQ(run.out.find("made "), std::string::npos) << run.out;
}

}  // namespace
}  // namespace jb
