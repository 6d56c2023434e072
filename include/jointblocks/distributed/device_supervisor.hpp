// The supervisor of a system's device processes (`jb run --device` each, as `jb deploy` starts
// them): their lines printed with the device's name, each reaped, and once one has ended the
// others given a moment to end on their own, then stopped. Its verdict reads their exit codes
// (jointblocks/common/exit_codes.hpp), never their log text.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "jointblocks/common/child_process.hpp"
#include "jointblocks/common/result.hpp"

namespace jb::distributed {

/// One supervised device process.
struct SupervisedDevice {
  std::string device;
  ChildProcess process;  ///< its stdout and stderr, one pipe
  std::string partial;   ///< an unfinished line
  bool running = true;
  int status = 0;  ///< its wait status, once it has ended
  std::string state = "starting";

  static Result<SupervisedDevice> spawn(const std::string& device,
                                        const std::vector<std::string>& argv);
  /// Prints what it wrote, line by line, prefixed with its device.
  void drain();
};

/// What supervising the devices came to.
struct Supervision {
  std::string failed;       ///< the first device that failed (not a test's own failure: exit 1)
  std::string not_started;  ///< the first device whose system did not start (exit 4)
  bool tests_failed = false;
  bool fault = false;  ///< a device died or saw a peer fail during the run
};

/// Prints the devices' lines and reaps them until every one has ended: after the first has
/// ended, or `signal` is set, the others get 3 s, then SIGTERM, then 5 s more and SIGKILL.
/// `name` starts the supervisor's own lines ("jb deploy").
Supervision supervise(std::vector<SupervisedDevice>& devices, const std::string& name,
                      const std::atomic<int>& signal);

}  // namespace jb::distributed
