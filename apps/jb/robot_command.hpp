// `jb robot`: inspect a robot model and run one kinematics or dynamics solve from the shell.
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

/// Adds `robot` and its subcommands to the app; they set `exit_code` when they run.
void add_robot_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
