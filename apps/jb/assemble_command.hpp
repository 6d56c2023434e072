// `jb assemble --robot NAME --from X --to Y`: the arm formed from the modules that announce
// themselves (`jb module run`). It finds and checks the chain from the base to the tool, reports
// it, generates the controller `jb gen --devices per-joint` writes for the joined URDF, places
// every module on its device, and runs the arm's body (Bullet, from the joined URDF) and the
// planner in this process. A chain that is not an arm is refused and nothing moves.
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_assemble_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
