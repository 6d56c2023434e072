// The main of every test program: a temporary folder of its own for each run of the program, as
// TMPDIR for the tests and every process they start (fs::temp_directory_path(), mkstemp, jb's
// children), removed when the program ends. So no test leaves anything in the temporary folder,
// whether or not its assertions let it reach its own clean-up; scripts/test.sh checks that the
// folder is empty after the tests.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = fs::temp_directory_path(ec);
  fs::path own;
  if (!ec) {
    own = parent / ("jb_test_" + std::to_string(getpid()));
    fs::create_directories(own, ec);
    if (!ec) setenv("TMPDIR", own.c_str(), 1);
  }
  testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  if (!own.empty()) fs::remove_all(own, ec);
  return result;
}
