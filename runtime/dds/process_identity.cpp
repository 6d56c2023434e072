#include "jointblocks/dds/process_identity.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace jb::dds {

namespace {

std::array<std::uint8_t, 16> boot_id() {
  std::array<std::uint8_t, 16> id{};
  std::ifstream f("/proc/sys/kernel/random/boot_id");
  std::string text;
  std::getline(f, text);
  std::size_t n = 0;
  for (std::size_t k = 0; k + 1 < text.size() && n < id.size(); ++k) {
    if (text[k] == '-') continue;
    const auto hex = [](char c) {
      return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    };
    const int hi = hex(text[k]), lo = hex(text[k + 1]);
    if (hi < 0 || lo < 0) break;
    id[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    ++k;
  }
  return id;
}

std::uint64_t own_pid_namespace() {
  struct stat st {};
  if (::stat("/proc/self/ns/pid", &st) != 0) return 0;
  return static_cast<std::uint64_t>(st.st_ino);
}

/// The state letter and start time of /proc/PID/stat; false if there is no such process.
bool read_stat(std::uint32_t pid, char& state, std::uint64_t& start) {
  char path[64];
  std::snprintf(path, sizeof path, "/proc/%u/stat", pid);
  std::ifstream f(path);
  std::string text;
  if (!std::getline(f, text)) return false;
  // "pid (comm) S ppid ...": comm may hold spaces and parentheses; the fields follow the last ')'.
  const auto close = text.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream rest(text.substr(close + 1));
  std::string field;
  rest >> state;
  // Fields 4..21, then 22: starttime.
  for (int k = 4; k <= 21; ++k) rest >> field;
  rest >> start;
  return static_cast<bool>(rest);
}

/// The machine's part (read once).
const ProcessIdentity& machine() {
  static const ProcessIdentity m = [] {
    ProcessIdentity p;
    p.boot = boot_id();
    p.pid_namespace = own_pid_namespace();
    return p;
  }();
  return m;
}

}  // namespace

ProcessIdentity ProcessIdentity::self() {
  // The process's own part for the process asking (a child forked after a first call is
  // another process).
  ProcessIdentity p = machine();
  p.pid = static_cast<std::uint32_t>(::getpid());
  char state = 0;
  if (!read_stat(p.pid, state, p.start)) p.start = 0;
  return p;
}

void ProcessIdentity::write(std::span<std::byte, kBytes> out) const {
  std::memcpy(out.data(), boot.data(), 16);
  std::memcpy(out.data() + 16, &pid_namespace, 8);
  std::memcpy(out.data() + 24, &pid, 4);
  std::memcpy(out.data() + 28, &start, 8);
}

ProcessIdentity ProcessIdentity::read(std::span<const std::byte, kBytes> in) {
  ProcessIdentity p;
  std::memcpy(p.boot.data(), in.data(), 16);
  std::memcpy(&p.pid_namespace, in.data() + 16, 8);
  std::memcpy(&p.pid, in.data() + 24, 4);
  std::memcpy(&p.start, in.data() + 28, 8);
  return p;
}

ProcessIdentity::Liveness ProcessIdentity::liveness() const {
  const ProcessIdentity& me = machine();
  if (pid == 0 || start == 0 || boot != me.boot || pid_namespace != me.pid_namespace ||
      me.pid_namespace == 0)
    return Liveness::Unknown;
  char state = 0;
  std::uint64_t started = 0;
  if (!read_stat(pid, state, started)) return Liveness::Gone;
  if (started != start || state == 'Z' || state == 'X' || state == 'x') return Liveness::Gone;
  return Liveness::Alive;
}

}  // namespace jb::dds
