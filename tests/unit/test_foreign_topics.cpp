// Topics of another program's type (Participant::foreign_writer and foreign_reader; real Fast
// DDS, loopback, participants of one process). Fast DDS refuses a type name registered twice
// with two sizes, so one participant could not carry two arms' /joint_states of different joint
// counts, nor write one and read another; each endpoint now bounds its own samples. A topic has
// one writer per participant. Expected values are the ones written, or the rule's own words.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/dds/joint_state.hpp"
#include "jointblocks/dds/participant.hpp"

namespace jb::dds {
namespace {

using namespace std::chrono_literals;

/// The last state a reader decoded, and how many it decoded.
struct Heard {
  std::mutex mutex;
  JointStateMessage last;
  std::uint64_t writer = 0;  ///< the last state's, as the reader was told it
  int states = 0;
  std::function<void(const JointStateMessage&, std::uint64_t)> handler() {
    return [this](const JointStateMessage& m, std::uint64_t w) {
      std::lock_guard lock(mutex);
      last = m;
      writer = w;
      ++states;
    };
  }
  int count() {
    std::lock_guard lock(mutex);
    return states;
  }
};

std::vector<std::string> joint_names(int n, std::size_t length) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) {
    std::string name = "joint_" + std::to_string(i) + "_";
    name.resize(length, 'x');
    names.push_back(name);
  }
  return names;
}

TEST(ForeignTopics, TwoArmsOfDifferentJointCountsShareOneParticipant) {
  const std::string tag = std::to_string(::getpid());
  const std::string small_ns = "jb_test_small_arm_" + tag, large_ns = "jb_test_large_arm_" + tag;
  DdsOptions o;
  o.partition = "jb-test-foreign-" + tag;
  auto arms = Participant::create(o);
  ASSERT_TRUE(arms) << arms.error().message;
  auto watch = Participant::create(o);
  ASSERT_TRUE(watch) << watch.error().message;

  // The smaller arm registers the type first: the larger one's samples are larger than that.
  const auto small_names = joint_names(2, 8), large_names = joint_names(64, 40);
  auto small = JointStatePublisher::create(**arms, small_names, small_ns);
  ASSERT_TRUE(small) << small.error().message;
  auto large = JointStatePublisher::create(**arms, large_names, large_ns);
  ASSERT_TRUE(large) << large.error().message;

  // Readers: another participant's, and one in the writers' own participant (registered after
  // them, at the smaller arm's size, with a sample of its own capacity).
  Heard small_heard, large_heard, own_heard;
  auto bad = [](const std::string& why) { ADD_FAILURE() << why; };
  ASSERT_TRUE(read_joint_states(**watch, small_ns, small_heard.handler(), bad));
  ASSERT_TRUE(read_joint_states(**watch, large_ns, large_heard.handler(), bad));
  ASSERT_TRUE(read_joint_states(**arms, large_ns, own_heard.handler(), bad));
  std::vector<double> q_small{0.25, -0.5}, q_large(64), zero(64, 0.0);
  for (int i = 0; i < 64; ++i) q_large[i] = 0.5 * i;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until &&
         (small_heard.count() == 0 || large_heard.count() == 0 || own_heard.count() == 0)) {
    (*small)->publish(q_small, {}, {});
    (*large)->publish(q_large, zero, zero);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(small_heard.count(), 0);
  ASSERT_GT(large_heard.count(), 0);
  ASSERT_GT(own_heard.count(), 0);
  // Each writer knows itself as its readers see it (the simulator's status names its feed's).
  EXPECT_NE((*large)->writer(), 0u);
  EXPECT_NE((*large)->writer(), (*small)->writer());
  for (Heard* h : {&large_heard, &own_heard}) {
    std::lock_guard lock(h->mutex);
    EXPECT_EQ(h->last.names, large_names);
    EXPECT_EQ(h->last.position, q_large);
    EXPECT_EQ(h->writer, (*large)->writer());
  }
  {
    std::lock_guard lock(small_heard.mutex);
    EXPECT_EQ(small_heard.last.names, small_names);
    EXPECT_EQ(small_heard.last.position, q_small);
    EXPECT_EQ(small_heard.writer, (*small)->writer());
  }
  watch->reset();
  arms->reset();
}

/// The sizes of the samples a reader was given.
struct Sizes {
  std::mutex mutex;
  std::vector<std::size_t> seen;
  MessageHandler handler() {
    return [this](const MessageView& m) {
      std::lock_guard lock(mutex);
      seen.push_back(m.bytes.size());
    };
  }
  int of(std::size_t size) {
    std::lock_guard lock(mutex);
    return static_cast<int>(std::count(seen.begin(), seen.end(), size));
  }
  std::size_t total() {
    std::lock_guard lock(mutex);
    return seen.size();
  }
};

TEST(ForeignTopics, AReaderReadsNoSampleOverItsOwnCapacityAndTheRestStill) {
  const std::string tag = std::to_string(::getpid());
  DdsOptions o;
  o.partition = "jb-test-foreign-sizes-" + tag;
  auto writing = Participant::create(o);
  ASSERT_TRUE(writing) << writing.error().message;
  auto small_reading = Participant::create(o);
  ASSERT_TRUE(small_reading) << small_reading.error().message;
  auto big_reading = Participant::create(o);
  ASSERT_TRUE(big_reading) << big_reading.error().message;
  const std::string topic = "rt/jb_test_sizes_" + tag;
  auto w = (*writing)->foreign_writer(topic, kJointStateType, 4096);
  ASSERT_TRUE(w) << w.error().message;
  // The small reader's participant registers the type for 64 KiB samples first (another
  // topic): the 100 bytes are the reader's own bound, not the type's.
  ASSERT_TRUE(
      (*small_reading)
          ->foreign_reader(topic + "_wide", kJointStateType, 64 * 1024, [](const MessageView&) {}));
  Sizes small, big;
  ASSERT_TRUE((*small_reading)->foreign_reader(topic, kJointStateType, 100, small.handler()));
  ASSERT_TRUE((*big_reading)->foreign_reader(topic, kJointStateType, 4096, big.handler()));

  // Large and small samples in turn, until both readers are matched and have had some; then 20
  // more pairs. The large ones reach the big reader, so they were sent to both.
  const std::vector<std::byte> large(1000, std::byte{7}), tiny(50, std::byte{3});
  auto pair = [&] {
    EXPECT_TRUE((*w)->write(large, 0));
    std::this_thread::sleep_for(2ms);
    EXPECT_TRUE((*w)->write(tiny, 0));
    std::this_thread::sleep_for(8ms);
  };
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until &&
         ((*w)->matched() < 2 || small.of(50) == 0 || big.of(1000) == 0))
    pair();
  ASSERT_EQ((*w)->matched(), 2);
  const int small_before = small.of(50), big_before = big.of(1000);
  for (int i = 0; i < 20; ++i) pair();
  std::this_thread::sleep_for(100ms);
  EXPECT_GE(small.of(50) - small_before, 10);  // best-effort: most, on loopback
  EXPECT_GE(big.of(1000) - big_before, 10);
  EXPECT_EQ(small.of(1000), 0);
  EXPECT_EQ(small.total(), static_cast<std::size_t>(small.of(50)));  // nothing else, cut or not
  big_reading->reset();
  small_reading->reset();
  writing->reset();
}

TEST(ForeignTopics, AWriterRefusesASampleOverItsOwnCapacityAndATopicOfAnotherType) {
  DdsOptions o;
  o.partition = "jb-test-foreign-cap-" + std::to_string(::getpid());
  auto p = Participant::create(o);
  ASSERT_TRUE(p) << p.error().message;
  const std::string topic = "rt/jb_test_capacity_" + std::to_string(::getpid());
  auto wide = (*p)->foreign_writer(topic + "_wide", kJointStateType, 64);
  ASSERT_TRUE(wide) << wide.error().message;
  auto narrow = (*p)->foreign_writer(topic + "_narrow", kJointStateType, 8);
  ASSERT_TRUE(narrow) << narrow.error().message;
  const std::vector<std::byte> nine(9, std::byte{1});
  EXPECT_FALSE((*narrow)->write(nine, 0));
  EXPECT_TRUE((*narrow)->write(std::span(nine).first(8), 0));
  EXPECT_TRUE((*wide)->write(nine, 0));
  // A second writer of the topic in one participant is refused (two arms on one /joint_states
  // would reach a reader mixed); so is the topic with another type. Each error names the topic.
  auto twice = (*p)->foreign_writer(topic + "_wide", kJointStateType, 64);
  ASSERT_FALSE(twice);
  EXPECT_EQ(
      twice.error().message,
      "the DDS topic " + topic +
          "_wide has a writer in this DDS participant already (two would reach a reader mixed)");
  EXPECT_TRUE((*p)->foreign_reader(topic + "_wide", kJointStateType, 64, [](auto&) {}));
  auto other =
      (*p)->foreign_reader(topic + "_wide", "std_msgs::msg::dds_::String_", 64, [](auto&) {});
  ASSERT_FALSE(other);
  EXPECT_EQ(other.error().message, "the DDS topic " + topic + "_wide exists already, of the type " +
                                       kJointStateType + ", not std_msgs::msg::dds_::String_");
}

}  // namespace
}  // namespace jb::dds
