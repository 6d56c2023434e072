// What the 4diac IDE's side adds to the event path allocates nothing either
// (allocation_counter.hpp): dispatch with a watched event and a forced input (jb serve's
// monitoring), PUBLISH over FORTE's IP layer (fbdk[].ip: an INIT-sized buffer and one datagram
// per REQ), and PUBLISH on the runtime's own bus (an INIT-sized buffer and the way out found at
// INIT; with no SUBSCRIBE in the process, no lock either).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstring>

#include "allocation_counter.hpp"
#include "jointblocks/management/resource_monitor.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "standard_options.hpp"

namespace jb {
namespace {

using test::AllocationCounter;

TEST(NoAllocation, EventDispatchWithAWatchedEventAndAForcedInput) {
  // The same ring with the IDE's monitoring on (jb serve): C0.CU and C3.CUO counted, S5.G
  // forced FALSE.
  // Dispatch through the monitor allocates nothing and takes no lock either.
  using namespace rt;
  test::ManualResource m;
  Resource& res = m.res;
  auto built = m.build(test::counting_ring());
  ASSERT_TRUE(built) << built.error().message;
  Block* c0 = built->find("C0");
  Block* s5 = built->find("S5");
  management::ResourceMonitor monitor;
  monitor.count(c0, static_cast<std::uint32_t>(c0->interface().find_event_input("CU")));
  // And an event output of another block counted by its own sink: C3's CUO.
  Block* c3 = built->find("C3");
  const auto cuo = static_cast<std::uint32_t>(c3->interface().find_event_output("CUO"));
  const int fanout = c3->event_output_fanout(static_cast<int>(cuo));
  monitor.count_output(c3, cuo);
  EXPECT_EQ(c3->event_output_fanout(static_cast<int>(cuo)), fanout + 1);  // its counting sink
  // G is C5's Q, TRUE once C5 has counted to 3 and for good: forced FALSE, it stays FALSE.
  monitor.force(s5, s5->interface().find_data_input("G"), Value::of(false));
  res.set_observer(&monitor);
  res.start_manual();
  res.enqueue(EventTarget{c0, 0});
  res.run_until_idle(1000);  // warm up
  AllocationCounter counter;
  const std::size_t n = res.run_until_idle(200000);
  EXPECT_EQ(n, 200000u);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(counter.locks(), 0);
  // One CU of C0 per round of 200 events: the count saw every one.
  EXPECT_NEAR(
      monitor.counted(c0, static_cast<std::uint32_t>(c0->interface().find_event_input("CU"))),
      201000 / 200, 1);
  EXPECT_NEAR(monitor.counted_output(c3, cuo), 201000 / 200, 1);
  monitor.stop_counting_output(c3, cuo);  // and gone from C3's wiring with its watch
  EXPECT_EQ(c3->event_output_fanout(static_cast<int>(cuo)), fanout);
  EXPECT_FALSE(
      *static_cast<const bool*>(s5->data_input_storage(s5->interface().find_data_input("G"))));
  Block* c5 = built->find("C5");  // what S5 would have sampled: TRUE
  EXPECT_TRUE(
      *static_cast<const bool*>(c5->data_output_storage(c5->interface().find_data_output("Q"))));
}

/// PUBLISH `pub` on `res`: INIT, ten REQs to warm up, then 1000 REQs counted (allocations,
/// locks); QO after INIT and after the last REQ.
struct PublishCost {
  long allocations = -1, locks = -1;
  bool initialised = false, sent = false;
};
PublishCost publish_thousand(rt::Resource& res, rt::Block* pub) {
  using rt::EventTarget;
  const auto init = static_cast<std::uint32_t>(pub->interface().find_event_input("INIT"));
  const auto req = static_cast<std::uint32_t>(pub->interface().find_event_input("REQ"));
  const auto qo = [pub] {
    return *static_cast<const bool*>(
        pub->data_output_storage(pub->interface().find_data_output("QO")));
  };
  PublishCost cost;
  res.start_manual();
  res.enqueue(EventTarget{pub, init});
  res.run_until_idle();
  cost.initialised = qo();
  for (int i = 0; i < 10; ++i) res.enqueue(EventTarget{pub, req});
  res.run_until_idle();
  AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    res.enqueue(EventTarget{pub, req});
    res.run_until_idle();
  }
  cost.allocations = counter.count();
  cost.locks = counter.locks();
  cost.sent = qo();
  return cost;
}

TEST(NoAllocation, APublishOverFortesIpLayer) {
  // PUBLISH_2 with an fbdk[].ip ID: each REQ encodes LREAL and STRING into the buffer sized at
  // INIT and sends one datagram, to a port of loopback this test reads.
  using namespace rt;
  test::ManualResource m;
  Resource& res = m.res;
  NetworkSpec s;
  s.blocks.push_back({"PUB",
                      "PUBLISH_2",
                      {{"QI", "TRUE", {}},
                       {"ID", "fbdk[].ip[127.0.0.1:61719]", {}},
                       {"SD_1", "LREAL#2.5", {}},
                       {"SD_2", "STRING#'a message'", {}}},
                      {},
                      {}});
  auto built = m.build(s);
  ASSERT_TRUE(built) << built.error().message;
  // What it sends is read here: the datagrams prove the IP layer, not the bus, carried them.
  const int listener = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(61719);
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
  const PublishCost cost = publish_thousand(res, built->find("PUB"));
  ASSERT_TRUE(cost.initialised);
  EXPECT_EQ(cost.allocations, 0);
  EXPECT_EQ(cost.locks, 0);
  EXPECT_TRUE(cost.sent);
  // LREAL 2.5 and STRING 'a message', FORTE's encoding: 9 + 12 bytes.
  unsigned char datagram[64];
  const ssize_t n = ::recv(listener, datagram, sizeof datagram, 0);
  ::close(listener);
  ASSERT_EQ(n, 21);
  EXPECT_EQ(datagram[0], 0x4B);
  EXPECT_EQ(datagram[9], 0x50);
}

/// A bus whose publications keep the last message in a fixed buffer: what a PUBLISH hands its
/// bus, seen without a transport's own costs.
class KeepingBus final : public rt::LocalCommBus {
 public:
  std::array<std::byte, 128> last{};
  std::size_t last_size = 0;
  int sent = 0;
  std::string id;  ///< the ID the publication was asked for
  std::unique_ptr<rt::Publication> publication(const std::string& asked) override {
    id = asked;
    return std::make_unique<Keeping>(*this);
  }

 private:
  struct Keeping final : rt::Publication {
    explicit Keeping(KeepingBus& b) : bus(b) {}
    void send(std::span<const std::byte> m) override {
      bus.last_size = m.size() <= bus.last.size() ? m.size() : 0;
      std::memcpy(bus.last.data(), m.data(), bus.last_size);
      ++bus.sent;
    }
    KeepingBus& bus;
  };
};

TEST(NoAllocation, APublishOnTheRuntimesBus) {
  using namespace rt;
  test::ManualResource m;
  KeepingBus bus;
  m.res.services().use_comm_bus(&bus);
  NetworkSpec s;
  s.blocks.push_back({"PUB",
                      "PUBLISH_2",
                      {{"QI", "TRUE", {}},
                       {"ID", "arm/setpoint", {}},
                       {"SD_1", "LREAL#2.5", {}},
                       {"SD_2", "STRING#'a message'", {}}},
                      {},
                      {}});
  auto built = m.build(s);
  ASSERT_TRUE(built) << built.error().message;
  const PublishCost cost = publish_thousand(m.res, built->find("PUB"));
  EXPECT_EQ(bus.id, "arm/setpoint");
  ASSERT_TRUE(cost.initialised);
  EXPECT_EQ(cost.allocations, 0);
  EXPECT_EQ(cost.locks, 0);
  EXPECT_TRUE(cost.sent);
  m.res.services().use_comm_bus(nullptr);
  EXPECT_EQ(bus.sent, 1010);
  // The bus's message format, by hand: per value its type name's length, the name, the value
  // (LREAL as its 8 bytes, STRING as a 4-byte length and its characters).
  ASSERT_EQ(bus.last_size, 1u + 5 + 8 + 1 + 6 + 4 + 9);
  const auto* b = reinterpret_cast<const unsigned char*>(bus.last.data());
  EXPECT_EQ(b[0], 5);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 1), 5), "LREAL");
  double v = 0;
  std::memcpy(&v, b + 6, 8);
  EXPECT_EQ(v, 2.5);
  EXPECT_EQ(b[14], 6);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 15), 6), "STRING");
  std::uint32_t n = 0;
  std::memcpy(&n, b + 21, 4);
  EXPECT_EQ(n, 9u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 25), 9), "a message");
}

TEST(NoAllocation, APublishOnTheInProcessBusWithNoSubscriber) {
  // The bus a device of a distributed system builds on, with its SUBSCRIBEs all elsewhere: the
  // default publication, through LocalCommBus::publish: no lock, no lookup, no allocation.
  using namespace rt;
  test::ManualResource m;
  LocalCommBus bus;
  m.res.services().use_comm_bus(&bus);
  NetworkSpec s;
  s.blocks.push_back({"PUB",
                      "PUBLISH_1",
                      {{"QI", "TRUE", {}}, {"ID", "nobody/here", {}}, {"SD_1", "LREAL#1.5", {}}},
                      {},
                      {}});
  auto built = m.build(s);
  ASSERT_TRUE(built) << built.error().message;
  const PublishCost cost = publish_thousand(m.res, built->find("PUB"));
  ASSERT_TRUE(cost.initialised);
  EXPECT_EQ(cost.allocations, 0);
  EXPECT_EQ(cost.locks, 0);
  EXPECT_TRUE(cost.sent);
  m.res.services().use_comm_bus(nullptr);
}

}  // namespace
}  // namespace jb
