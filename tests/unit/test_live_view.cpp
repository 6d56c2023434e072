// The live view's parts that need no deployment: the cycle-time histogram's bins (by hand from
// their definition), the device status record, a JointState read back, and the page server's
// HTTP (real sockets on loopback). The whole, in a browser on a real deployment, is
// View.TheLiveViewInABrowser.*.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/common/cycle_histogram.hpp"
#include "jointblocks/dds/joint_state.hpp"
#include "jointblocks/distributed/device_status.hpp"
#include "live/device_states.hpp"
#include "live/feed_choice.hpp"
#include "live/stream_server.hpp"

namespace {

using jb::CycleHistogram;

TEST(LiveView, CycleTimesFallInTheirLogSpacedBins) {
  // Bin i holds [10 us * 10^(i/10), 10 us * 10^((i+1)/10)): ten a decade from 10 us.
  EXPECT_EQ(CycleHistogram::bin_of(5'000), 0u);   // under 10 us: the first
  EXPECT_EQ(CycleHistogram::bin_of(10'000), 0u);  // 10 us
  EXPECT_EQ(CycleHistogram::bin_of(12'500), 0u);  // under 10^0.1 * 10 us = 12.59 us
  EXPECT_EQ(CycleHistogram::bin_of(12'700), 1u);
  EXPECT_EQ(CycleHistogram::bin_of(371'000), 15u);     // 10 log10(37.1) = 15.69
  EXPECT_EQ(CycleHistogram::bin_of(1'000'500), 20u);   // just over 1 ms
  EXPECT_EQ(CycleHistogram::bin_of(15'000'000), 31u);  // the 15 ms watchdog: 31.76
  EXPECT_EQ(CycleHistogram::bin_of(99'000'000), 39u);
  EXPECT_EQ(CycleHistogram::bin_of(5'000'000'000), 39u);  // 5 s: the last
  EXPECT_DOUBLE_EQ(CycleHistogram::edge_us(0), 10.0);
  EXPECT_DOUBLE_EQ(CycleHistogram::edge_us(20), 1000.0);
  EXPECT_DOUBLE_EQ(CycleHistogram::edge_us(40), 100000.0);
  CycleHistogram h;
  EXPECT_EQ(h.cycles(), 0u);
  h.record(371'000);
  h.record(380'000);
  h.record(20'000'000);
  EXPECT_EQ(h.cycles(), 3u);
  EXPECT_EQ(h.last_ns(), 20'000'000);
  const auto c = h.counts();
  EXPECT_EQ(c[15], 2u);
  EXPECT_EQ(c[33], 1u);  // 10 log10(2000) = 33.01
}

TEST(LiveView, ADeviceStatusReadsBackAndWhatIsNotRecordedStaysNull) {
  jb::distributed::DeviceStatus s;
  s.device = "Sim";
  s.state = jb::distributed::DeviceState::Held;
  s.blames = "Joint2";
  s.cycles = 314;
  s.last_cycle_us = 412.5;
  s.histogram.emplace();
  (*s.histogram)[15] = 314;
  s.feed_writer = 0x00a1b2c3d4e5f607ull;
  const std::string sim_text = jb::distributed::encode_status(s);
  EXPECT_NE(sim_text.find("\"feed_writer\":\"00a1b2c3d4e5f607\""), std::string::npos) << sim_text;
  const auto back = jb::distributed::decode_status(sim_text);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->feed_writer, 0x00a1b2c3d4e5f607ull);
  EXPECT_EQ(back->device, "Sim");
  EXPECT_EQ(back->state, jb::distributed::DeviceState::Held);
  EXPECT_EQ(back->blames, "Joint2");
  EXPECT_EQ(back->cycles, 314u);
  EXPECT_EQ((*back->histogram)[15], 314u);
  jb::distributed::DeviceStatus joint;
  joint.device = "Joint1";
  joint.state = jb::distributed::DeviceState::Running;
  const std::string text = jb::distributed::encode_status(joint);
  EXPECT_NE(text.find("\"cycles\":null"), std::string::npos) << text;
  EXPECT_NE(text.find("\"histogram\":null"), std::string::npos) << text;
  EXPECT_NE(text.find("\"feed_writer\":null"), std::string::npos) << text;
  const auto j = jb::distributed::decode_status(text);
  ASSERT_TRUE(j);
  EXPECT_FALSE(j->cycles);
  EXPECT_FALSE(j->histogram);
  EXPECT_FALSE(j->feed_writer);
  // What this jb cannot read is said, not guessed.
  auto bad = jb::distributed::decode_status(R"({"device":"X","state":"dancing"})");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("dancing"), std::string::npos);
  EXPECT_FALSE(
      jb::distributed::decode_status(R"({"device":"X","state":"running","histogram":[1,2]})"));
  EXPECT_FALSE(jb::distributed::decode_status("not json"));
  for (const char* w : {R"("a1b2")", R"("00A1B2C3D4E5F607")", "12345", R"("00a1b2c3d4e5f60g")"}) {
    auto f = jb::distributed::decode_status(std::string(R"({"device":"Sim","state":"running",)") +
                                            R"("feed_writer":)" + w + "}");
    ASSERT_FALSE(f) << w;
    EXPECT_EQ(f.error().message, "device Sim: a feed writer that is not 16 hex digits");
  }
}

TEST(LiveView, OnlyTheFeedTheSimulatorsStatusNamesIsShown) {
  // Heard before any status: the first writer is shown, a second is not.
  jb::view::FeedChoice c;
  EXPECT_TRUE(c.shows(7));
  EXPECT_FALSE(c.shows(9));
  EXPECT_TRUE(c.shows(7));
  EXPECT_TRUE(c.other_heard());
  EXPECT_FALSE(c.switched());
  EXPECT_FALSE(c.known());
  // The status names 9: the view leaves 7 for it, once.
  c.own(9);
  EXPECT_TRUE(c.known());
  EXPECT_TRUE(c.switched());
  EXPECT_FALSE(c.shows(7));
  EXPECT_TRUE(c.shows(9));
  // Named before any state: the other is never shown, there is nothing to leave.
  jb::view::FeedChoice d;
  d.own(5);
  EXPECT_FALSE(d.shows(3));
  EXPECT_TRUE(d.shows(5));
  EXPECT_TRUE(d.other_heard());
  EXPECT_FALSE(d.switched());
  // Named the one already shown: no switch, nothing else heard.
  jb::view::FeedChoice e;
  EXPECT_TRUE(e.shows(4));
  e.own(4);
  EXPECT_FALSE(e.switched());
  EXPECT_FALSE(e.other_heard());
}

TEST(LiveView, AJointStateReadsBackAndACutOneIsRefused) {
  jb::dds::JointStateSample sample({"shoulder", "elbow", "quill"}, "base");
  const double q[] = {0.5, -1.25, 0.24}, qd[] = {1, 2, 3}, tau[] = {-9.81, 0, 7};
  sample.set(17, 500, q, qd, tau);
  const auto bytes = sample.bytes();
  auto m = jb::dds::decode_joint_state(bytes);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->sec, 17);
  EXPECT_EQ(m->nanosec, 500u);
  EXPECT_EQ(m->frame_id, "base");
  ASSERT_EQ(m->names.size(), 3u);
  EXPECT_EQ(m->names[1], "elbow");
  ASSERT_EQ(m->position.size(), 3u);
  EXPECT_EQ(m->position[1], -1.25);
  EXPECT_EQ(m->effort[0], -9.81);
  for (std::size_t cut : {std::size_t{3}, std::size_t{20}, bytes.size() - 1})
    EXPECT_FALSE(jb::dds::decode_joint_state(bytes.first(cut))) << "cut at " << cut;
}

TEST(LiveView, AJointStateWrittenByHandInPlainCdrReads) {
  // sensor_msgs/JointState of one joint "j", by hand from the CDR rules (every primitive
  // aligned to its size from the data's start; a string: its length with the NUL, the bytes,
  // the NUL): sec 1 @0, nanosec 2 @4, frame_id "" (length 1, NUL) @8..12, names: count 1 @16,
  // "j" (length 2, 'j', NUL) @20..25, position: count 1 @28, 0.5 @32, velocity: count @40,
  // -2 @48, effort: count @56, 9.81 @64; 72 bytes.
  std::vector<std::byte> b(72, std::byte{0});
  auto put32 = [&](std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); };
  auto put64 = [&](std::size_t at, double v) { std::memcpy(b.data() + at, &v, 8); };
  put32(0, 1);
  put32(4, 2);
  put32(8, 1);
  put32(16, 1);
  put32(20, 2);
  b[24] = std::byte{'j'};
  put32(28, 1);
  put64(32, 0.5);
  put32(40, 1);
  put64(48, -2.0);
  put32(56, 1);
  put64(64, 9.81);
  auto m = jb::dds::decode_joint_state(b);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->sec, 1);
  EXPECT_EQ(m->nanosec, 2u);
  EXPECT_EQ(m->frame_id, "");
  ASSERT_EQ(m->names.size(), 1u);
  EXPECT_EQ(m->names[0], "j");
  EXPECT_EQ(m->position, std::vector<double>{0.5});
  EXPECT_EQ(m->velocity, std::vector<double>{-2.0});
  EXPECT_EQ(m->effort, std::vector<double>{9.81});
  // The project's own writer makes the same bytes.
  jb::dds::JointStateSample sample({"j"});
  const double q[] = {0.5}, qd[] = {-2.0}, tau[] = {9.81};
  sample.set(1, 2, q, qd, tau);
  ASSERT_EQ(sample.bytes().size(), b.size());
  EXPECT_EQ(std::memcmp(sample.bytes().data(), b.data(), b.size()), 0);
}

jb::view::HeardDevice heard(const std::string& device, jb::distributed::DeviceState state,
                            const std::string& blames = "", bool gone = false) {
  jb::view::HeardDevice h;
  h.status.device = device;
  h.status.state = state;
  h.status.blames = blames;
  h.gone = gone;
  return h;
}

TEST(LiveView, ADeviceIsFailedWhenAnotherNamesItOrItGoesWhileRunning) {
  using S = jb::distributed::DeviceState;
  std::map<std::string, jb::view::HeardDevice> h;
  h["Sim"] = heard("Sim", S::Held, "Joint2");
  h["Joint1"] = heard("Joint1", S::Stopped, "Joint2", true);  // left on purpose, for Joint2
  h["Joint2"] = heard("Joint2", S::Running);                  // its last word before it died
  h["Joint3"] = heard("Joint3", S::Running, "", true);        // gone while running
  h["Joint4"] = heard("Joint4", S::Failed);                   // its own start failed
  const std::vector<std::string> order = {"Sim", "Joint1", "Joint2", "Joint3", "Joint4", "Task"};
  auto v = jb::view::device_views(order, h, std::nullopt);
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].state, "held");
  EXPECT_EQ(v[0].why, "for Joint2");
  EXPECT_EQ(v[1].state, "stopped");
  EXPECT_EQ(v[2].state, "failed");
  EXPECT_EQ(v[2].why.rfind("named by ", 0), 0u) << v[2].why;
  EXPECT_EQ(v[3].state, "failed");
  EXPECT_NE(v[3].why.find("gone"), std::string::npos);
  EXPECT_EQ(v[4].state, "failed");
  EXPECT_EQ(v[5].state, "starting");  // not heard from yet
  EXPECT_EQ(v[5].status, nullptr);
  // At the end, one never heard from failed before it could say anything; one named by
  // another is failed even unheard.
  h["Joint1"].status.blames = "Task";
  v = jb::view::device_views(order, h, jb::view::RunEnd::Ended);
  EXPECT_EQ(v[5].state, "failed");
  EXPECT_EQ(v[5].why, "named by Joint1");
  h["Joint1"].status.blames = "";
  v = jb::view::device_views(order, h, jb::view::RunEnd::Ended);
  EXPECT_EQ(v[5].state, "failed");
  EXPECT_EQ(v[5].why, "never heard from");
  // A signal that stopped the run before a device was heard from is no failure of its; what
  // the others said stands.
  v = jb::view::device_views(order, h, jb::view::RunEnd::Interrupted);
  EXPECT_EQ(v[5].state, "stopped");
  EXPECT_EQ(v[5].why, "never heard from: a signal stopped the run first");
  EXPECT_EQ(v[2].state, "failed");
  EXPECT_EQ(v[3].state, "failed");
}

/// One HTTP exchange with the server on loopback: the request sent, everything read until the
/// server closes or `until` appears.
std::string http_exchange(int port, const std::string& request, const std::string& until = "") {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return "(no connection)";
  }
  timeval timeout{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (!until.empty() && out.find(until) != std::string::npos) break;
  }
  ::close(fd);
  return out;
}

TEST(LiveView, ThePageServerAnswersItsTwoPathsToLoopbackNamesOnly) {
  auto server = jb::view::StreamServer::listen(0);
  ASSERT_TRUE(server) << server.error().message;
  const int port = (*server)->port();
  ASSERT_GT(port, 0);
  jb::view::StreamServer::Handlers h;
  h.page = "<!doctype html><p>the page</p>";
  h.opened = [] { return std::string("event: status\ndata: {}\n\n"); };
  int ticks = 0;
  h.tick = [&ticks] { return "event: state\ndata: " + std::to_string(++ticks) + "\n\n"; };
  h.period = std::chrono::milliseconds(10);
  (*server)->serve(std::move(h));
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
  const std::string page = http_exchange(port, "GET / HTTP/1.1\r\n" + host + "\r\n");
  EXPECT_EQ(page.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << page;
  EXPECT_NE(page.find("Content-Type: text/html"), std::string::npos);
  EXPECT_NE(page.find("\r\n\r\n<!doctype html><p>the page</p>"), std::string::npos);
  // Another site's name for this address (DNS rebinding) gets nothing.
  const std::string other = http_exchange(
      port, "GET / HTTP/1.1\r\nHost: example.com:" + std::to_string(port) + "\r\n\r\n");
  EXPECT_EQ(other.rfind("HTTP/1.1 403", 0), 0u) << other;
  EXPECT_EQ(other.find("the page"), std::string::npos);
  EXPECT_EQ(
      http_exchange(port, "GET /etc/passwd HTTP/1.1\r\n" + host + "\r\n").rfind("HTTP/1.1 404", 0),
      0u);
  EXPECT_EQ(http_exchange(port, "POST / HTTP/1.1\r\n" + host + "\r\n").rfind("HTTP/1.1 405", 0),
            0u);
  const std::string stream =
      http_exchange(port, "GET /stream HTTP/1.1\r\n" + host + "\r\n", "event: state\ndata: ");
  EXPECT_NE(stream.find("Content-Type: text/event-stream"), std::string::npos) << stream;
  const auto opened = stream.find("event: status\ndata: {}\n\n");
  const auto state = stream.find("event: state\ndata: ");
  ASSERT_NE(opened, std::string::npos) << stream;
  ASSERT_NE(state, std::string::npos) << stream;
  EXPECT_LT(opened, state);  // what a stream gets first comes first
  // The end: an open stream gets the last words, then the server closes it. (The stream
  // above is closed first: the server has to have seen it go.)
  for (int i = 0; i < 2500 && (*server)->streams() != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ((*server)->streams(), 0u);
  std::string ended;
  std::thread reader(
      [&] { ended = http_exchange(port, "GET /stream HTTP/1.1\r\n" + host + "\r\n"); });
  for (int i = 0; i < 2500 && (*server)->streams() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ((*server)->streams(), 1u);
  (*server)->finish("event: end\ndata: {\"outcome\":\"done\"}\n\n", std::chrono::seconds(2));
  reader.join();
  EXPECT_NE(ended.find("event: end\ndata: {\"outcome\":\"done\"}\n\n"), std::string::npos) << ended;
  EXPECT_EQ((*server)->streams(), 0u);
}

TEST(LiveView, APortThatIsTakenOrNoPortIsNamed) {
  auto first = jb::view::StreamServer::listen(0);
  ASSERT_TRUE(first);
  auto second = jb::view::StreamServer::listen((*first)->port());
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find(std::to_string((*first)->port())), std::string::npos)
      << second.error().message;
  EXPECT_FALSE(jb::view::StreamServer::listen(70000));
}

}  // namespace
