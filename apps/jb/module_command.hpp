// `jb module`: joint modules that describe themselves (docs/modules.md). `split` writes the
// module files of a robot, `join` writes the URDF of the arm that module files form, `check`
// reports that arm (the modules in order, the joints, the reach) or why they form none.
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_module_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
