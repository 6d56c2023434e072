// The presence topic between devices of one participant (real Fast DDS, loopback): a device
// that stops because another failed names that device in its Stopping, one that ends on
// purpose names none. A device that never heard of the failed one (killed before discovery
// reached it) learns of the failure from the stop.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <thread>

#include "jointblocks/dds/participant.hpp"
#include "jointblocks/dds/presence.hpp"

namespace jb::dds {
namespace {

bool within(std::chrono::milliseconds limit, const std::function<bool()>& done) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

TEST(Presence, AStopForAFailureNamesTheFailedDeviceAndAnEndOnPurposeNone) {
  DdsOptions o;
  o.partition = "jb-test-presence-" + std::to_string(::getpid());
  auto p = Participant::create(o);
  ASSERT_TRUE(p) << p.error().message;
  auto a = Presence::create(**p, "S", "Joint2");
  auto b = Presence::create(**p, "S", "Joint3");
  auto c = Presence::create(**p, "S", "Joint4");
  ASSERT_TRUE(a && b && c);
  ASSERT_TRUE(within(std::chrono::seconds(10), [&] {
    return (*b)->silent_for("Joint2") < std::chrono::milliseconds(50) &&
           (*b)->silent_for("Joint4") < std::chrono::milliseconds(50);
  }));
  EXPECT_FALSE((*b)->left("Joint2"));
  EXPECT_EQ((*b)->stopped_for("Joint2"), "");
  // Joint2 saw Joint1 fail: it beats Stopping, with Joint1's name, at once.
  (*a)->stop_for_failure("Joint1");
  ASSERT_TRUE(within(std::chrono::seconds(2), [&] { return (*b)->left("Joint2"); }));
  EXPECT_EQ((*b)->stopped_for("Joint2"), "Joint1");
  // Joint4 ends on purpose: Stopping, and no failure named.
  c->reset();
  ASSERT_TRUE(within(std::chrono::seconds(2), [&] { return (*b)->left("Joint4"); }));
  EXPECT_EQ((*b)->stopped_for("Joint4"), "");
  a->reset();
  b->reset();
}

}  // namespace
}  // namespace jb::dds
