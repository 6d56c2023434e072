// A program started by this one (another `jb` for a device of a distributed run), its output into
// a file or a pipe this one reads, stopped when it goes out of scope. The one way this project
// starts and supervises a process (`jb demo --distributed`, `jb deploy`).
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
  /// Starts argv with stdout and stderr into one pipe, read through output().
  static Result<ChildProcess> spawn_piped(const std::vector<std::string>& argv);
  ChildProcess(ChildProcess&& o) noexcept : pid_(o.pid_), out_(o.out_), status_(o.status_) {
    o.pid_ = -1;
    o.out_ = -1;
  }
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
  /// Sends `sig` if it still runs (a supervisor's own timing of SIGTERM and SIGKILL).
  void signal(int sig);
  /// spawn_piped: the pipe's reading end (non-blocking; closed with this object), else -1.
  int output() const { return out_; }
  /// spawn_piped: appends what the child has written so far to `to` (never blocks).
  void read_output(std::string& to);

 private:
  explicit ChildProcess(pid_t pid, int out = -1) : pid_(pid), out_(out) {}
  pid_t pid_ = -1;
  int out_ = -1;
  std::optional<int> status_;
};

/// "exit 0", "exit 3", "killed by Killed".
std::string describe_wait_status(int status);

}  // namespace jb
