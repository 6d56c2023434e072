// Where the project's data files are: the joint modules' type files (types/) and the examples
// (examples/). In a build tree they are the repository's own; once installed (cmake --install)
// they are under <prefix>/share/jointblocks. JB_DATA_DIR overrides both (a relocated install).
#pragma once

#include <filesystem>
#include <string_view>

namespace jb {

/// "types" or "examples": $JB_DATA_DIR/<what> if JB_DATA_DIR is set; else the source tree's
/// folder if it exists; else the installed one.
std::filesystem::path data_dir(std::string_view what);

}  // namespace jb
