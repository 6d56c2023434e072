// `jb deploy FILE.sys`: one `jb run FILE --device D` process per device on this machine,
// supervised (docs/distribution.md).
#pragma once

#include <CLI/CLI.hpp>

namespace jb::cli {

void add_deploy_command(CLI::App& app, int& exit_code);

}  // namespace jb::cli
