// The heartbeat's confirmation on one machine: a silent peer's process is asked of the kernel.
// Checked against processes this test makes and ends itself (fork, exit, SIGKILL, reaping).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vector>

#include "jointblocks/dds/process_identity.hpp"

namespace jb::dds {
namespace {

using Liveness = ProcessIdentity::Liveness;

/// The identity a child process sends about itself (through a pipe, as a peer's beat carries it).
ProcessIdentity identity_of_child(pid_t& child) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  child = fork();
  if (child == 0) {
    std::array<std::byte, ProcessIdentity::kBytes> bytes{};
    ProcessIdentity::self().write(bytes);
    (void)!write(fds[1], bytes.data(), bytes.size());
    pause();  // until killed
    _exit(0);
  }
  close(fds[1]);
  std::array<std::byte, ProcessIdentity::kBytes> bytes{};
  EXPECT_EQ(read(fds[0], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  close(fds[0]);
  return ProcessIdentity::read(bytes);
}

TEST(ProcessIdentity, ThisProcessIsAliveAndRoundTripsItsBytes) {
  const ProcessIdentity me = ProcessIdentity::self();
  EXPECT_EQ(me.pid, static_cast<std::uint32_t>(getpid()));
  EXPECT_GT(me.start, 0u);
  std::array<std::byte, ProcessIdentity::kBytes> bytes{};
  me.write(bytes);
  const ProcessIdentity back = ProcessIdentity::read(bytes);
  EXPECT_EQ(back.boot, me.boot);
  EXPECT_EQ(back.pid_namespace, me.pid_namespace);
  EXPECT_EQ(back.pid, me.pid);
  EXPECT_EQ(back.start, me.start);
  EXPECT_EQ(me.liveness(), Liveness::Alive);
}

TEST(ProcessIdentity, AKilledChildIsGoneAsAZombieAndOnceReaped) {
  pid_t child = -1;
  const ProcessIdentity peer = identity_of_child(child);
  ASSERT_GT(child, 0);
  EXPECT_EQ(peer.pid, static_cast<std::uint32_t>(child));
  EXPECT_NE(peer.start, 0u);
  EXPECT_EQ(peer.liveness(), Liveness::Alive);
  ASSERT_EQ(kill(child, SIGKILL), 0);
  // Not yet reaped: a zombie, which kill(pid, 0) would still find.
  siginfo_t info{};
  ASSERT_EQ(waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOWAIT), 0);
  EXPECT_EQ(peer.liveness(), Liveness::Gone);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_EQ(peer.liveness(), Liveness::Gone);
}

TEST(ProcessIdentity, APidNowAnotherProcesssIsGone) {
  // This process's pid with another start time: what a reused pid looks like.
  ProcessIdentity other = ProcessIdentity::self();
  other.start += 1;
  EXPECT_EQ(other.liveness(), Liveness::Gone);
}

TEST(ProcessIdentity, AProcessOfAnotherMachineOrPidNamespaceCannotBeAsked) {
  ProcessIdentity remote = ProcessIdentity::self();
  remote.boot[0] ^= 0xFF;
  EXPECT_EQ(remote.liveness(), Liveness::Unknown);
  ProcessIdentity contained = ProcessIdentity::self();
  contained.pid_namespace += 1;
  EXPECT_EQ(contained.liveness(), Liveness::Unknown);
  ProcessIdentity never{};  // a beat from a build that sends none
  EXPECT_EQ(never.liveness(), Liveness::Unknown);
}

}  // namespace
}  // namespace jb::dds
