// `jb test`: a block type's own service sequences (the <Service> of its .fbt) run headless as
// unit tests, against the block this runtime runs for that type (docs/testing.md).
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_test_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
