#include "cli_support.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace jb::cli {

Result<std::vector<double>> parse_numbers(std::string_view text, std::string_view option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    std::string_view cell = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
    while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size() || !std::isfinite(v))
      return Error{std::string(option) + ": '" + std::string(cell) +
                   "' is not a finite number (expected e.g. 0.1,0.2,0.3)"};
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

Result<bool> write_file(const std::filesystem::path& file, std::string_view content) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) return Error{"cannot write " + file.string() + ": " + std::strerror(errno)};
  const bool wrote = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_errno = errno;
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !flushed || !closed)
    return Error{"cannot write " + file.string() + ": " +
                 std::strerror(wrote ? errno : write_errno)};
  return true;
}

Result<bool> run_program(const std::vector<std::string>& argv,
                         const std::filesystem::path& directory,
                         const std::filesystem::path& log_file) {
  if (argv.empty()) return Error{"no program to run"};
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::error_code ec;
  const auto log = std::filesystem::absolute(log_file, ec);
  if (ec) return Error{"cannot name " + log_file.string() + ": " + ec.message()};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, directory.c_str());
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return Error{"cannot run " + argv[0] + ": " + std::strerror(spawned)};
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return Error{"lost " + argv[0] + ": " + std::strerror(errno)};
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  if (WIFEXITED(status))
    return Error{argv[0] + " exited with status " + std::to_string(WEXITSTATUS(status)) + "; see " +
                 log_file.string()};
  return Error{argv[0] + " was killed by signal " + std::to_string(WTERMSIG(status))};
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string_view p(path);
  while (!p.empty()) {
    const auto colon = p.find(':');
    const std::string dir(p.substr(0, colon));
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    if (colon == std::string_view::npos) break;
    p.remove_prefix(colon + 1);
  }
  return false;
}

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

}  // namespace jb::cli
