// Which process a device is, so that a peer on the same machine can ask the kernel whether it is
// still alive: the heartbeat's silence is then confirmed, not guessed. A 2-core VM holds a
// healthy process for 15 ms now and then (the hypervisor takes the CPU: steal time); a silent
// process that the kernel still runs is being held, one it does not is gone. Across machines
// nothing can be asked, and the silence alone decides.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace jb::dds {

struct ProcessIdentity {
  /// The kernel's boot id and the pid namespace's inode: equal on both sides means the pid
  /// names the same process table.
  std::array<std::uint8_t, 16> boot{};
  std::uint64_t pid_namespace = 0;
  std::uint32_t pid = 0;
  /// The process's start (clock ticks since boot, /proc/PID/stat): a reused pid is not taken
  /// for the process that had it.
  std::uint64_t start = 0;

  static constexpr std::size_t kBytes = 16 + 8 + 4 + 8;
  /// This process (reads /proc: not for a hot path).
  static ProcessIdentity self();
  void write(std::span<std::byte, kBytes> out) const;
  static ProcessIdentity read(std::span<const std::byte, kBytes> in);

  enum class Liveness : std::uint8_t {
    Unknown,  ///< another machine (or pid namespace): the kernel cannot be asked
    Alive,    ///< running (or held by the scheduler)
    Gone,     ///< exiting, exited, killed, a zombie, or its pid now another process's
  };
  /// Asks this machine's kernel about the process (a read of /proc/PID/stat; not for a hot path).
  Liveness liveness() const;
};

}  // namespace jb::dds
