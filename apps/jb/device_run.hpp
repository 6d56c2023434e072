// `jb run`: a system, or with --device one device of a distributed system (its links to the
// others over DDS, the start barrier, the watchdog and the hold, the end), run to its outcome.
#pragma once

#include <atomic>

#include "jointblocks/distributed/device_outcome.hpp"
#include "run_args.hpp"

namespace jb::cli {

/// Set by SIGINT and SIGTERM once stop_on_signals() ran (a run does at its start): the run ends
/// as it would at its --for; a host of runs (jb module run, jb assemble) ends too.
std::atomic<bool>& stop_requested();
void stop_on_signals();

/// Runs `a`; returns its exit code (exit_codes.hpp), what a supervisor reads of the run in `out`.
int run_device(const RunArgs& a, jb::distributed::DeviceOutcome& out);

}  // namespace jb::cli
