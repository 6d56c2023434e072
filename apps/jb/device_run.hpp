// `jb run`: a system, or with --device one device of a distributed system, run to its outcome
// by the device run (jointblocks/distributed/device_run.hpp), with this process's stop flag.
#pragma once

#include <atomic>

#include "jointblocks/distributed/device_outcome.hpp"
#include "run_args.hpp"

namespace jb::cli {

/// Set by SIGINT and SIGTERM once stop_on_signals() ran (a run does at its start): the run ends
/// as it would at its --for; a host of runs (jb module run, jb assemble) ends too.
std::atomic<bool>& stop_requested();
void stop_on_signals();

/// Runs `a` with stop_requested() as its stop flag (unless it has one); returns its exit code
/// (exit_codes.hpp), what a supervisor reads of the run in `out`.
int run_device_with_signals(const RunArgs& a, jb::distributed::DeviceOutcome& out);

using jb::distributed::exact_joint_values;
using jb::distributed::simulations_ended;

}  // namespace jb::cli
