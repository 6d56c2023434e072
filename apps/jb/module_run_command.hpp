// `jb module run FILE --robot NAME`: a joint module as a process started with only its own file.
// It announces its description, waits to be placed in an arm by `jb assemble`, checks that it
// is placed as it describes itself, and runs its device of the controller (`jb run --device`).
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

/// Adds `run` to the `module` command.
void add_module_run_command(CLI::App* module, int& exit_code);

}  // namespace jb::cli
