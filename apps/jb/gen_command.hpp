// `jb gen`: writes the line-tracking controller system `jb demo` runs, for a user to open in the
// 4diac IDE, edit, and run with `jb run` (or, one process per device, `jb deploy`).
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_gen_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
