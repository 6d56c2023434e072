// ROS 2 tools can watch a distributed run: while `jb deploy` runs the distributed SCARA, this test
// is the ROS 2 side. It subscribes as a ROS 2 node would (a participant with Fast DDS's default
// QoS and transports, a reliable reader) to the topic and type that ROS 2 maps /joint_states and
// sensor_msgs/msg/JointState to, and decodes every sample with Fast CDR, field by field after
// the message's IDL, not with this project's encoder. A sample arrives only if topic and type
// names match; the last one must be the arm's final state as the simulator's device printed it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "jointblocks/robot/dh_table.hpp"

namespace jb {
namespace {

namespace fdds = eprosima::fastdds::dds;
using test::CommandResult;
using test::shell;

// sensor_msgs/msg/JointState, from its IDL (with std_msgs/Header, builtin_interfaces/Time).
struct JointState {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::string frame_id;
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort;
};

class JointStateType final : public fdds::TopicDataType {
 public:
  JointStateType() {
    setName("sensor_msgs::msg::dds_::JointState_");
    m_typeSize = 1 << 16;
    m_isGetKeyDefined = false;
  }
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* m = static_cast<JointState*>(data);
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      cdr.read_encapsulation();
      cdr >> m->sec >> m->nanosec >> m->frame_id >> m->name >> m->position >> m->velocity >>
          m->effort;
    } catch (const std::exception&) {
      return false;
    }
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 1u << 16; };
  }
  void* createData() override { return new JointState(); }
  void deleteData(void* data) override { delete static_cast<JointState*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

class Collector final : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    JointState s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex);
      samples.push_back(s);
    }
  }
  std::mutex mutex;
  std::vector<JointState> samples;
};

TEST(Ros2JointStates, ARos2ReaderSeesTheArmMoveAndItsFinalState) {
  const int domain = 100 + getpid() % 100;  // nothing else of this machine on it
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // As a ROS 2 node with ROS_LOCALHOST_ONLY=1 (rmw_fastrtps: UDP on 127.0.0.1 only), which is
  // where jb's processes are by default.
  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  pq.transport().user_transports.push_back(udp);
  pq.transport().use_builtin_transports = false;
  // The run is short (1.5 s of arm): the reader announces itself every 50 ms for 10 s, so that the
  // simulator's participant, which starts after it, finds it at once. With Fast DDS's default (5
  // announcements 100 ms apart, then one every 3 s) a reader whose first ones went before the
  // simulator existed, and whose own burst the simulator's missed, met it too late about one run
  // in ten under the sanitizers: 0 samples.
  pq.wire_protocol().builtin.discovery_config.initial_announcements.count = 200;
  pq.wire_protocol().builtin.discovery_config.initial_announcements.period = {0, 50'000'000u};
  fdds::DomainParticipant* participant = factory->create_participant(domain, pq);
  ASSERT_NE(participant, nullptr);
  fdds::TypeSupport type(new JointStateType());
  ASSERT_EQ(type.register_type(participant), ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic =
      participant->create_topic("rt/joint_states", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 10;
  Collector collector;
  fdds::DataReader* reader =
      subscriber->create_datareader(topic, rq, &collector, fdds::StatusMask::data_available());
  ASSERT_NE(reader, nullptr);

  const std::string root = std::string(JB_EXAMPLES_DIR) + "/..";
  const std::time_t started = std::time(nullptr);
  const CommandResult run =
      shell("cd '" + root + "' && " + JB_BINARY +
            " deploy examples/scara_distributed.sys --for 60s --watchdog 200ms --domain " +
            std::to_string(domain));
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  ASSERT_EQ(run.code, 0) << run.out;

  std::string final_q;  // "q = a b c d" of the simulator's device, %.17g
  std::stringstream ss(run.out);
  for (std::string l; std::getline(ss, l);)
    if (const auto at = l.find("drive 'arm' made 1500 steps; q = "); at != std::string::npos)
      final_q = l.substr(at + 33);
  ASSERT_FALSE(final_q.empty()) << run.out;

  auto chain = load_robot(std::string(JB_EXAMPLES_DIR) + "/robots/scara.urdf");
  ASSERT_TRUE(chain) << chain.error().message;
  std::lock_guard lock(collector.mutex);
  // Every 10th of 1500 cycles and the end: the first ones may go before the reader is matched.
  ASSERT_GE(collector.samples.size(), 100u);
  EXPECT_LE(collector.samples.size(), 151u);
  for (const JointState& s : collector.samples) {
    EXPECT_EQ(s.name, chain->joint_names);
    EXPECT_EQ(s.frame_id, "");
    ASSERT_EQ(s.position.size(), 4u);
    ASSERT_EQ(s.velocity.size(), 4u);
    ASSERT_EQ(s.effort.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_TRUE(std::isfinite(s.position[i]) && std::isfinite(s.velocity[i]) &&
                  std::isfinite(s.effort[i]));
    EXPECT_GE(s.sec, started - 1);  // the wall clock, as ROS 2 stamps
    EXPECT_LE(s.sec, std::time(nullptr) + 1);
    EXPECT_LT(s.nanosec, 1'000'000'000u);
  }
  // The arm moved, and the last sample is its final state, to the last bit.
  EXPECT_NE(collector.samples.front().position, collector.samples.back().position);
  std::string last;
  char buf[40];
  for (double v : collector.samples.back().position) {
    std::snprintf(buf, sizeof buf, "%s%.17g", last.empty() ? "" : " ", v);
    last += buf;
  }
  EXPECT_EQ(last, final_q);
}

}  // namespace
}  // namespace jb
