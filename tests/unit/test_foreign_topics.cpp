// Topics of another program's type (Participant::foreign_writer and foreign_reader; real Fast
// DDS, loopback, participants of one process). Fast DDS refuses a type name registered twice
// with two sizes, so one participant could not carry two arms' /joint_states of different joint
// counts, nor write one and read another; each endpoint now bounds its own samples. A topic has
// one writer per process. Expected values are the ones written, or the rule's own words.
#include <gtest/gtest.h>
#include <unistd.h>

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
  // A reader whose capacity is under the larger arm's sample reads none of them, though its
  // participant registered the type for 64 KiB samples first.
  auto large_topic = joint_state_topic(large_ns);
  ASSERT_TRUE(large_topic);
  auto cut = Participant::create(o);
  ASSERT_TRUE(cut);
  Heard cut_small_heard;
  ASSERT_TRUE(read_joint_states(**cut, small_ns, cut_small_heard.handler(), bad));
  std::atomic<int> too_small_read{0};
  auto too_small = (*cut)->foreign_reader(*large_topic, kJointStateType, 100,
                                          [&](const MessageView&) { ++too_small_read; });
  ASSERT_TRUE(too_small) << too_small.error().message;

  std::vector<double> q_small{0.25, -0.5}, q_large(64), zero(64, 0.0);
  for (int i = 0; i < 64; ++i) q_large[i] = 0.5 * i;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until &&
         (small_heard.count() == 0 || large_heard.count() == 0 || own_heard.count() == 0 ||
          cut_small_heard.count() == 0 || (*too_small)->matched() == 0)) {
    (*small)->publish(q_small, {}, {});
    (*large)->publish(q_large, zero, zero);
    std::this_thread::sleep_for(10ms);
  }
  for (int i = 0; i < 20; ++i) {  // samples sent while the too-small reader is matched
    (*large)->publish(q_large, zero, zero);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_GT(small_heard.count(), 0);
  ASSERT_GT(large_heard.count(), 0);
  ASSERT_GT(own_heard.count(), 0);
  ASSERT_GT(cut_small_heard.count(), 0);
  ASSERT_GT((*too_small)->matched(), 0);  // the larger arm's writer sends to it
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
  EXPECT_EQ(too_small_read.load(), 0);
  cut->reset();
  watch->reset();
  arms->reset();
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
  // A second writer of the topic in one process is refused (two arms on one /joint_states
  // would reach a reader mixed); so is the topic with another type. Each error names the topic.
  auto twice = (*p)->foreign_writer(topic + "_wide", kJointStateType, 64);
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().message,
            "the DDS topic " + topic +
                "_wide has a writer in this process already (two would reach a reader mixed)");
  EXPECT_TRUE((*p)->foreign_reader(topic + "_wide", kJointStateType, 64, [](auto&) {}));
  auto other =
      (*p)->foreign_reader(topic + "_wide", "std_msgs::msg::dds_::String_", 64, [](auto&) {});
  ASSERT_FALSE(other);
  EXPECT_EQ(other.error().message, "the DDS topic " + topic + "_wide exists already, of the type " +
                                       kJointStateType + ", not std_msgs::msg::dds_::String_");
}

}  // namespace
}  // namespace jb::dds
