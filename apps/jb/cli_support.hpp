// What the jb subcommands share at their edges: strict number lists, checked file writes, and
// running a helper program (gnuplot) without a shell.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/percentile.hpp"
#include "jointblocks/common/result.hpp"
#include "jointblocks/distributed/device_run.hpp"

namespace jb::cli {

/// "2s", "500ms", "T#1m" (the device run's, so that every option reads a duration alike).
using jb::distributed::parse_duration;

/// "0.1,0.2,-3e-2": every cell a whole finite number (spaces around it allowed), else an error
/// naming the option and the cell ("--from: '0.7x' is not a finite number").
Result<std::vector<double>> parse_numbers(std::string_view text, std::string_view option);

/// Writes `content` to `file` and checks every step (open, write, flush, close): a full disk or
/// a missing directory is an error naming the file.
Result<bool> write_file(const std::filesystem::path& file, std::string_view content);

/// Runs `argv` (argv[0] looked up on PATH) in `directory`, its stderr into `log_file`, without a
/// shell, and waits; an error says why it did not run or how it ended.
Result<bool> run_program(const std::vector<std::string>& argv,
                         const std::filesystem::path& directory,
                         const std::filesystem::path& log_file);

/// Whether a program of that name is on PATH.
bool on_path(const std::string& program);

/// Whether stderr is a terminal (progress is redrawn in place only there).
bool stderr_is_terminal();

using jb::percentile;

}  // namespace jb::cli
