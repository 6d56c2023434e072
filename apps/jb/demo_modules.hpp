// `jb demo scara --modules`: the SCARA as four module processes and the assembler (this
// process holds the body and the planner), its quill swapped mid-line for the longer, heavier
// one of examples/modules/parts; the trace, the summary with its reconfiguration, and a plot
// that marks the hold and the re-formation (docs/modules.md).
#pragma once

#include <string>

#include "task_options.hpp"

namespace jb::cli {

/// Runs it into `out`; the exit code. `domain` below 0 is $JB_DDS_DOMAIN or 0.
int run_modules_demo(const TaskArgs& task, const std::string& out, bool plots, int domain,
                     const std::string& watchdog);

}  // namespace jb::cli
