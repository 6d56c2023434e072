// `jb demo`: the line-tracking demo (the project's main job). `jb demo scara` runs the paper's
// SCARA task; `jb demo ROBOT.urdf --from x,y,z --to x,y,z` the same on any serial arm.
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_demo_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
