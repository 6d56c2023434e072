// `jb serve`: a device the 4diac IDE deploys to and watches, on FORTE's management port
// (docs/ide.md); `jb boot FILE.sys --device D`: the requests the IDE would send it.
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_serve_commands(CLI::App& app, int& exit_code);

}  // namespace jb::cli
