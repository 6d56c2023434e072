// The main of every test program: a temporary folder of its own for each run of the program, as
// TMPDIR for the tests and every process they start (fs::temp_directory_path(), mkstemp, jb's
// children), removed when the program ends. So no test leaves anything in the temporary folder,
// whether or not its assertions let it reach its own clean-up; scripts/test.sh checks that the
// folder is empty after the tests.
#include <gtest/gtest.h>

#include "own_temp_dir.hpp"

int main(int argc, char** argv) {
  const jb::test::OwnTempDir scratch("jb_test");
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
