// `jb view RUN_DIR`: the run's 3D view, one self-contained page (docs/view.md).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "jointblocks/view/run_view.hpp"

namespace jb::cli {

void add_view_command(CLI::App& app, int& exit_code);

/// Writes the view of `options` and says what it wrote; the exit code.
int write_run_view(const jb::view::ViewOptions& options, const std::string& who);

}  // namespace jb::cli
