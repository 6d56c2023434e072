// Files this project did not write and does not ship (the 4diac IDE's and FORTE's files, public
// robot descriptions): tests find them under one folder, JB_EXTERNAL_DATA (an environment
// variable at test time; default: the build's JB_EXTERNAL_DATA_DEFAULT, `../shared` beside the
// repository). Where they are missing a test is skipped with one line that says what is missing
// and where it comes from (tests/README.md); with JB_REQUIRE_EXTERNAL_DATA=1 (CI) it fails.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

namespace jb::test {

inline std::filesystem::path external_root() {
  if (const char* env = std::getenv("JB_EXTERNAL_DATA"); env != nullptr && *env != '\0') return env;
  return JB_EXTERNAL_DATA_DEFAULT;
}

/// A path under the external-data folder (it may not exist: see JB_REQUIRE_EXTERNAL).
inline std::string external(const std::string& rel) {
  return (external_root() / rel).string();
}

/// Where a file under the external-data folder comes from, for the skip message.
inline std::string external_origin(std::string_view rel) {
  if (rel.starts_with("iec61499"))
    return "Eclipse 4diac's 4diac-examples, 4diac-ide and 4diac-forte repositories";
  if (rel.starts_with("robots/kuka_iiwa")) return "bulletphysics/bullet3, data/kuka_iiwa";
  if (rel.starts_with("robots/franka_panda"))
    return "bulletphysics/bullet3, examples/pybullet/gym/pybullet_data/franka_panda";
  return "see tests/README.md";
}

inline bool external_required() {
  const char* env = std::getenv("JB_REQUIRE_EXTERNAL_DATA");
  return env != nullptr && std::string_view(env) == "1";
}

inline std::string external_missing(const std::string& rel) {
  return "needs " + external(rel) + " (" + external_origin(rel) +
         "; see tests/README.md), which is not there: set JB_EXTERNAL_DATA to its folder";
}

}  // namespace jb::test

/// In a test body: skips the test (fails it where JB_REQUIRE_EXTERNAL_DATA=1) unless the file or
/// folder `rel` exists under the external-data folder.
#define JB_REQUIRE_EXTERNAL(rel)                                                        \
  do {                                                                                  \
    if (!std::filesystem::exists(::jb::test::external(rel))) {                          \
      if (::jb::test::external_required()) FAIL() << ::jb::test::external_missing(rel); \
      GTEST_SKIP() << ::jb::test::external_missing(rel);                                \
    }                                                                                   \
  } while (false)
