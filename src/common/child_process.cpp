#include "jointblocks/common/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

extern char** environ;

namespace jb {

namespace {

/// posix_spawn of argv (argv[0] a path, no shell) with `actions`, which it destroys; `pid` set.
/// Returns 0 or the error number.
int spawn_with(const std::vector<std::string>& argv, posix_spawn_file_actions_t& actions,
               pid_t& pid) {
  std::vector<char*> args;
  for (const auto& s : argv) args.push_back(const_cast<char*>(s.c_str()));
  args.push_back(nullptr);
  const int r = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return r;
}

}  // namespace

Result<ChildProcess> ChildProcess::spawn(const std::vector<std::string>& argv,
                                         const std::filesystem::path& log) {
  if (argv.empty()) return Error{"nothing to start"};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  if (const int r = spawn_with(argv, actions, pid); r != 0)
    return Error{"cannot start " + argv[0] + ": " + std::strerror(r)};
  return ChildProcess(pid);
}

Result<ChildProcess> ChildProcess::spawn_piped(const std::vector<std::string>& argv) {
  if (argv.empty()) return Error{"nothing to start"};
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return Error{std::string("pipe: ") + std::strerror(errno)};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  pid_t pid = -1;
  const int r = spawn_with(argv, actions, pid);
  close(fds[1]);
  if (r != 0) {
    close(fds[0]);
    return Error{"cannot start " + argv[0] + ": " + std::strerror(r)};
  }
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  return ChildProcess(pid, fds[0]);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) stop(500);
  if (out_ >= 0) close(out_);
}

void ChildProcess::read_output(std::string& to) {
  if (out_ < 0) return;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(out_, buf, sizeof buf);
    if (n <= 0) return;
    to.append(buf, static_cast<std::size_t>(n));
  }
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0 && !poll()) ::kill(pid_, sig);
}

std::optional<int> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) status_ = status;
  return status_;
}

int ChildProcess::stop(int grace_ms) {
  if (pid_ <= 0) return 0;
  if (poll()) return *status_;
  ::kill(pid_, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  while (!poll() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!status_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    status_ = status;
  }
  return *status_;
}

void ChildProcess::kill() {
  if (pid_ > 0 && !poll()) ::kill(pid_, SIGKILL);
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "ended";
}

}  // namespace jb
