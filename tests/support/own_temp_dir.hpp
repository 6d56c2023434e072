// A temporary folder of the program's own (`<TMPDIR>/<prefix>_<pid>`), made TMPDIR for the
// program and every process it starts, and removed with everything in it when the object goes:
// the mains of the tests and the benchmarks hold one, so that nothing they write is left behind.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace jb::test {

class OwnTempDir {
 public:
  explicit OwnTempDir(const std::string& prefix) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::temp_directory_path(ec);
    if (ec) return;
    own_ = parent / (prefix + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(own_, ec);
    if (ec)
      own_.clear();
    else
      setenv("TMPDIR", own_.c_str(), 1);
  }
  ~OwnTempDir() {
    std::error_code ec;
    if (!own_.empty()) std::filesystem::remove_all(own_, ec);
  }
  OwnTempDir(const OwnTempDir&) = delete;
  OwnTempDir& operator=(const OwnTempDir&) = delete;

 private:
  std::filesystem::path own_;
};

}  // namespace jb::test
