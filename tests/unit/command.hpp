// What the tests that run `jb` (or another program) as a process share: a command run through
// the shell with its output, and a scratch folder of the test's own that goes when it ends.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace jb::test {

struct CommandResult {
  int code;         ///< the exit code (-1: ended by a signal)
  std::string out;  ///< stdout and stderr together
};

/// The number that follows `prefix` in `line` (-1 if none): a figure read from a log line.
inline long long number_after(const std::string& line, const std::string& prefix) {
  const auto at = line.find(prefix);
  if (at == std::string::npos) return -1;
  std::size_t end = at + prefix.size();
  while (end < line.size() && std::isdigit(static_cast<unsigned char>(line[end]))) ++end;
  if (end == at + prefix.size()) return -1;
  return std::stoll(line.substr(at + prefix.size(), end - at - prefix.size()));
}

inline CommandResult shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// The whole text of a file ("" if it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The line "drive 'arm' made N steps; q = ..." a run printed (runs compare it to the bit).
inline std::string final_state(const std::string& out) {
  const std::size_t at = out.find("drive 'arm' made");
  return at == std::string::npos ? "(no final state in: " + out + ")"
                                 : out.substr(at, out.find('\n', at) - at);
}

/// SIM_CONTROL's MODEL value as a system file's text has it (between &apos; quotes), or "".
inline std::string model_of(const std::string& sys_text) {
  const std::string key = "<Parameter Name=\"MODEL\" Value=\"&apos;";
  const auto at = sys_text.find(key);
  if (at == std::string::npos) return "";
  const auto from = at + key.size();
  return sys_text.substr(from, sys_text.find("&apos;", from) - from);
}

/// `<temporary folder>/<name>_<pid>`, made empty at the start and removed at the end.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

}  // namespace jb::test
