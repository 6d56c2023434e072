// A program started by this one (another `jb` for a device of a distributed run), its output into
// a file, stopped when it goes out of scope.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb {

class ChildProcess {
 public:
  /// Starts argv (argv[0] a path) with stdout and stderr into `log` (no shell).
  static Result<ChildProcess> spawn(const std::vector<std::string>& argv,
                                    const std::filesystem::path& log);
  ChildProcess(ChildProcess&& o) noexcept : pid_(o.pid_), status_(o.status_) { o.pid_ = -1; }
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  /// Its wait status once it has ended (nullopt while it runs).
  std::optional<int> poll();
  /// SIGTERM, then SIGKILL after `grace_ms` if it has not ended; returns its wait status.
  int stop(int grace_ms = 2000);
  /// SIGKILL now (fault tests).
  void kill();

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
  std::optional<int> status_;
};

/// "exit 0", "exit 3", "killed by Killed".
std::string describe_wait_status(int status);

}  // namespace jb
