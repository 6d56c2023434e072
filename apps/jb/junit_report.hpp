// `jb test --junit FILE`: the cases run, as the JUnit XML that CI servers read.
#pragma once

#include <string>
#include <vector>

#include "jointblocks/runtime/service_sequence.hpp"

namespace jb::cli {

/// One service sequence run: its type (the suite), its name, how it ended and how long it took.
struct CaseResult {
  std::string suite, name;
  rt::SequenceOutcome outcome;
  double seconds = 0.0;
};

/// Writes `results` to `file` (a suite per run of cases of one type); false if it could not.
bool write_junit(const std::string& file, const std::vector<CaseResult>& results);

}  // namespace jb::cli
