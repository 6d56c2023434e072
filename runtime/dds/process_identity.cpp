#include "jointblocks/dds/process_identity.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace jb::dds {

namespace {

/// The kernel's boot id; all zeros if it cannot be read whole (then nothing is asked of the
/// kernel: two machines without one would look alike).
std::array<std::uint8_t, 16> boot_id() {
  std::array<std::uint8_t, 16> id{};
  std::ifstream f("/proc/sys/kernel/random/boot_id");
  std::string text;
  std::getline(f, text);
  std::size_t n = 0;
  const auto hex = [](char c) {
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
  };
  for (std::size_t k = 0; k + 1 < text.size() && n < id.size(); ++k) {
    if (text[k] == '-') continue;
    const int hi = hex(text[k]), lo = hex(text[k + 1]);
    if (hi < 0 || lo < 0) break;
    id[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    ++k;
  }
  if (n != id.size()) return {};
  return id;
}

std::uint64_t own_pid_namespace() {
  struct stat st {};
  if (::stat("/proc/self/ns/pid", &st) != 0) return 0;
  return static_cast<std::uint64_t>(st.st_ino);
}

enum class Stat : std::uint8_t { Read, NoSuchProcess, Unreadable };

/// The pid, state letter and start time of /proc/PID/stat (`pid` 0: /proc/self/stat). Only a
/// file that is not there says the process is not; any other failure says nothing.
Stat read_stat(std::uint32_t pid, std::uint32_t& shown_pid, char& state, std::uint64_t& start,
               std::uint64_t& flags) {
  char path[64];
  if (pid == 0)
    std::snprintf(path, sizeof path, "/proc/self/stat");
  else
    std::snprintf(path, sizeof path, "/proc/%u/stat", pid);
  // POSIX reads, no streams: a process that dies between the open and the read fails the read
  // with ESRCH (a stream would throw), and that too says it is gone.
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT || errno == ESRCH ? Stat::NoSuchProcess : Stat::Unreadable;
  // The whole file: the command name may hold spaces, parentheses and newlines.
  std::string text;
  char chunk[1024];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n > 0) {
      text.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    const int err = n < 0 ? errno : 0;
    ::close(fd);
    if (n < 0) return err == ESRCH || err == ENOENT ? Stat::NoSuchProcess : Stat::Unreadable;
    break;
  }
  // "pid (comm) S ppid ...": the fields follow the last ')'.
  const auto paren = text.rfind(')');
  if (paren == std::string::npos) return Stat::Unreadable;
  shown_pid = static_cast<std::uint32_t>(std::strtoul(text.c_str(), nullptr, 10));
  std::istringstream rest(text.substr(paren + 1));
  std::string field;
  rest >> state;
  // Fields 4..21 (9: the kernel's flags), then 22: starttime.
  for (int k = 4; k <= 21; ++k) {
    rest >> field;
    if (k == 9) flags = std::strtoull(field.c_str(), nullptr, 10);
  }
  rest >> start;
  return rest ? Stat::Read : Stat::Unreadable;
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
  // another process). If /proc is not this pid namespace's (its "self" is not getpid()), the
  // start is left 0: peers then cannot ask about this process and go by its silence.
  ProcessIdentity p = machine();
  p.pid = static_cast<std::uint32_t>(::getpid());
  std::uint32_t shown = 0;
  char state = 0;
  std::uint64_t flags = 0;
  if (read_stat(0, shown, state, p.start, flags) != Stat::Read || shown != p.pid) p.start = 0;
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
  const std::array<std::uint8_t, 16> none{};
  if (pid == 0 || start == 0 || boot != me.boot || me.boot == none ||
      pid_namespace != me.pid_namespace || me.pid_namespace == 0)
    return Liveness::Unknown;
  std::uint32_t shown = 0;
  char state = 0;
  std::uint64_t started = 0, flags = 0;
  switch (read_stat(pid, shown, state, started, flags)) {
    case Stat::NoSuchProcess:
      return Liveness::Gone;
    case Stat::Unreadable:
      return Liveness::Unknown;  // hidepid, no descriptor left...: nothing known
    case Stat::Read:
      break;
  }
  if (started != start || state == 'Z' || state == 'X' || state == 'x') return Liveness::Gone;
  // Killed and still tearing down (PF_EXITING: the kernel is in do_exit for it; a process with
  // a large address space, as under AddressSanitizer, takes tens of ms to become a zombie).
  constexpr std::uint64_t kExiting = 0x4;
  if (flags & kExiting) return Liveness::Gone;
  return Liveness::Alive;
}

}  // namespace jb::dds
