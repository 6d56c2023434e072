// FORTE's IP layer between two jb processes on loopback, as two FORTE devices would use it: every
// elementary type, an array of DINT, one of BOOL and a struct over fbdk[].ip multicast
// (tests/data/fbdk_types_pub.fboot -> fbdk_types_sub.fboot, whose TEST_CONDITIONs compare each
// value with the literal sent), a CLIENT and a SERVER over TCP, and the publisher's datagram read
// by this test byte for byte against FORTE's own test vectors (fbdkasn1layer_serdeserdata.h).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "command.hpp"
#include "jointblocks/common/child_process.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;
const std::string kJb = JB_BINARY;
const fs::path kData = fs::path(JB_TESTS_DIR) / "data";

ChildProcess run_in_background(const std::string& file, const std::string& duration,
                               const fs::path& log) {
  auto p = ChildProcess::spawn({kJb, "run", (kData / file).string(), "--types",
                                (kData / "types").string(), "--for", duration},
                               log);
  EXPECT_TRUE(p) << p.error().message;
  return std::move(*p);
}

TEST(FbdkIp, TwoProcessesExchangeEveryTypeOverMulticast) {
  test::ScratchDir dir("jb_fbdk_types");
  ChildProcess pub = run_in_background("fbdk_types_pub.fboot", "20s", dir.path / "pub.log");
  const auto sub = test::shell(kJb + " run " + (kData / "fbdk_types_sub.fboot").string() +
                               " --types " + (kData / "types").string() + " --for 15s");
  pub.stop();
  EXPECT_EQ(sub.code, 0) << sub.out;
  // 27 elementary types, 3 + 2 array elements, 4 struct members.
  EXPECT_NE(sub.out.find("36 passed, 0 failed"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("[TEST_CONDITION_PASSED] fbdk_types_sub.R.WSTRING passed"),
            std::string::npos);
}

TEST(FbdkIp, ThePublishersDatagramIsFortesEncoding) {
  // Joined as FORTE's SUBSCRIBE would (the group on loopback), the first data points read as
  // FORTE's serializer writes them: BOOL TRUE, SINT -90, INT -10934, DINT -800058586.
  test::ScratchDir dir("jb_fbdk_bytes");
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(61600);
  ::inet_pton(AF_INET, "239.192.0.3", &a.sin_addr);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ip_mreq m{};
  m.imr_multiaddr = a.sin_addr;
  ::inet_pton(AF_INET, "127.0.0.1", &m.imr_interface);
  ASSERT_EQ(::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m), 0);
  ChildProcess pub = run_in_background("fbdk_types_pub.fboot", "20s", dir.path / "pub.log");
  unsigned char datagram[2048];
  pollfd p{fd, POLLIN, 0};
  ASSERT_GT(::poll(&p, 1, 10000), 0) << test::read_file(dir.path / "pub.log");
  const ssize_t n = ::recv(fd, datagram, sizeof datagram, 0);
  pub.stop();
  ::close(fd);
  ASSERT_GT(n, 12);
  const std::vector<unsigned char> head(datagram, datagram + 12);
  EXPECT_EQ(head, (std::vector<unsigned char>{0x41, 0x42, 0xA6, 0x43, 0xD5, 0x4A, 0x44, 0xD0, 0x50,
                                              0x13, 0x26, 0x45}));
  // The struct at the end: its tag, BOOL TRUE as a tag, DINT -2, STRING 'jb', TIME 1 ms in us: 18
  // bytes.
  const std::vector<unsigned char> tail(datagram + n - 18, datagram + n);
  EXPECT_EQ(tail, (std::vector<unsigned char>{0x61, 0x41, 0xFF, 0xFF, 0xFF, 0xFE, 0x00, 0x02, 'j',
                                              'b', 0, 0, 0, 0, 0, 0, 0x03, 0xE8}))
      << "the datagram's last 18 bytes";
}

/// The client connects at INIT, as FORTE's does: waits until a server listens on `port`.
void wait_for_listener(int port) {
  for (int i = 0; i < 200; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool up = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    if (up) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
}

TEST(FbdkIp, AClientAndAServerInTwoProcessesOverTcp) {
  test::ScratchDir dir("jb_fbdk_tcp");
  ChildProcess server = run_in_background("fbdk_server.fboot", "20s", dir.path / "server.log");
  wait_for_listener(61601);
  const auto client =
      test::shell(kJb + " run " + (kData / "fbdk_client.fboot").string() + " --for 10s");
  server.stop();
  EXPECT_EQ(client.code, 0) << client.out << test::read_file(dir.path / "server.log");
  EXPECT_NE(client.out.find("[TEST_CONDITION_PASSED] fbdk_client.R.ANSWER passed"),
            std::string::npos)
      << client.out;
}

TEST(FbdkIp, ASubscribeInitialisedByItsOwnMessageGoesOnReceiving) {
  // SUB.IND -> SUB.INIT: each message re-initialises the SUBSCRIBE, and that INIT runs on the
  // socket's own thread (it runs messages inline on an idle resource), which cannot join itself:
  // the old socket is closed at once and freed by another thread; five messages still arrive.
  test::ScratchDir dir("jb_fbdk_reinit");
  ChildProcess pub = run_in_background("fbdk_reinit_pub.fboot", "20s", dir.path / "pub.log");
  const auto sub =
      test::shell(kJb + " run " + (kData / "fbdk_reinit_sub.fboot").string() + " --for 10s");
  pub.stop();
  EXPECT_EQ(sub.code, 0) << sub.out;
  EXPECT_NE(sub.out.find("1 passed, 0 failed"), std::string::npos) << sub.out;
}

TEST(FbdkIp, TheFilesRunWithAFortePeerPassBetweenTwoJbProcesses) {
  // tests/data/forte: the boot files run against FORTE 3 (docs/ide.md), each side by jb here. A
  // FORTE SUBSCRIBE needs each RD typed by its destination (convert's X2X blocks), and FORTE 3
  // sends 21 of the 27 elementary types.
  test::ScratchDir dir("jb_fbdk_forte_files");
  struct Pair {
    const char *background, *foreground, *result;
    int listener;
  };
  for (const Pair& p :
       {Pair{"forte/to_jb_pub.fboot", "forte/to_jb_sub.fboot", "21 passed, 0 failed", 0},
        Pair{"forte/to_forte_pub.fboot", "forte/to_forte_sub.fboot", "15 passed, 0 failed", 0},
        Pair{"forte/forte_server.fboot", "fbdk_client.fboot", "1 passed, 0 failed", 61601},
        Pair{"fbdk_server.fboot", "forte/forte_client.fboot", "1 passed, 0 failed", 61601}}) {
    SCOPED_TRACE(std::string(p.background) + " with " + p.foreground);
    ChildProcess bg = run_in_background(p.background, "20s", dir.path / "background.log");
    if (p.listener) wait_for_listener(p.listener);
    const auto fg = test::shell(kJb + " run " + (kData / p.foreground).string() + " --for 10s");
    bg.stop();
    EXPECT_EQ(fg.code, 0) << fg.out << test::read_file(dir.path / "background.log");
    EXPECT_NE(fg.out.find(p.result), std::string::npos) << fg.out;
  }
}

}  // namespace
}  // namespace jb
