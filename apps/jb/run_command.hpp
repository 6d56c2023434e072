// `jb run`, `jb check` and `jb types`: IEC 61499 systems from the command line.
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_run_commands(CLI::App& app, int& exit_code);

}  // namespace jb::cli
