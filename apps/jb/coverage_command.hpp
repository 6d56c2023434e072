// `jb types --coverage DIR`: how much of a type library this runtime runs. Every .fbt under DIR
// is loaded as a one-block system (its ports typed by their defaults) and started; the report
// gives, per top-level folder, how many types are known (their file loads), how many run, and
// for each that does not, why (docs/compatibility.md holds the report for the IDE's libraries).
#pragma once

#include <string>

namespace jb::cli {

/// Prints the report; 0, or 2 if DIR cannot be read.
int type_coverage(const std::string& dir);

}  // namespace jb::cli
