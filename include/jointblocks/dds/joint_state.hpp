// The simulator's joint states as ROS 2 publishes them, so that ROS 2 tools on the same DDS
// domain see the arm (`ros2 topic echo /joint_states`): ROS 2 maps the topic /joint_states to the
// DDS topic "rt/joint_states" and the message sensor_msgs/msg/JointState to the DDS type
// "sensor_msgs::msg::dds_::JointState_", whose IDL is
//   struct Time { int32 sec; uint32 nanosec; };                    // builtin_interfaces::msg
//   struct Header { Time stamp; string frame_id; };                // std_msgs::msg
//   struct JointState_ { Header header; sequence<string> name;
//                        sequence<double> position, velocity, effort; };
// in plain CDR. The joint names are written once; each sample patches the stamp and the numbers
// in place (no allocation when publishing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/dds/participant.hpp"

namespace jb::dds {

inline constexpr const char* kJointStateTopic = "rt/joint_states";
inline constexpr const char* kJointStateType = "sensor_msgs::msg::dds_::JointState_";

/// The DDS topic of /joint_states in the ROS 2 namespace `ros_namespace` ("" or "/": the
/// global one, "rt/joint_states"; "arm1" or "/lab/arm1": "rt/arm1/joint_states",
/// "rt/lab/arm1/joint_states"). A namespace is what keeps two deployments' feeds apart on one
/// domain: ROS 2 topics know no DDS partition. An error names what ROS 2 would refuse in it (a
/// token is letters, digits and underscores, not starting with a digit; no empty token).
Result<std::string> joint_state_topic(const std::string& ros_namespace);

/// A JointState sample in its serialised form (without the encapsulation header), for fixed
/// joint names: set() fills in a time and the values.
class JointStateSample {
 public:
  JointStateSample(const std::vector<std::string>& names, const std::string& frame_id = "");
  /// `position`, `velocity`, `effort`: one value per joint (others ignored, missing ones 0).
  void set(std::int32_t sec, std::uint32_t nanosec, std::span<const double> position,
           std::span<const double> velocity, std::span<const double> effort);
  std::span<const std::byte> bytes() const { return bytes_; }
  std::size_t joints() const { return n_; }

 private:
  std::vector<std::byte> bytes_;
  std::size_t n_ = 0;
  std::size_t position_ = 0, velocity_ = 0, effort_ = 0;  ///< offsets of the first double
};

/// Publishes an arm's joint states on ROS 2's /joint_states.
class JointStatePublisher {
 public:
  /// On joint_state_topic(ros_namespace).
  static Result<std::unique_ptr<JointStatePublisher>> create(Participant& participant,
                                                             const std::vector<std::string>& names,
                                                             const std::string& ros_namespace = "");
  /// Stamps with the wall clock (CLOCK_REALTIME, as ROS 2's default clock).
  void publish(std::span<const double> position, std::span<const double> velocity,
               std::span<const double> effort);
  std::uint64_t published() const { return published_; }
  /// Its writer as a reader of the feed sees it (MessageView::writer): the simulator names it in
  /// its status record, so that a watcher shows its own deployment's feed.
  std::uint64_t writer() const { return writer_->id(); }
  /// Waits up to `timeout` for the readers to have every sample (before the process leaves).
  bool flush(std::chrono::milliseconds timeout) { return writer_->acknowledged(timeout); }

 private:
  explicit JointStatePublisher(const std::vector<std::string>& names) : sample_(names) {}
  JointStateSample sample_;
  Writer* writer_ = nullptr;
  std::uint64_t published_ = 0;
};

/// A JointState sample as read back (decode_joint_state).
struct JointStateMessage {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::string frame_id;
  std::vector<std::string> names;
  std::vector<double> position, velocity, effort;
};

/// Reads a serialised JointState (plain CDR, little-endian, no encapsulation header); an error
/// says where it ends too soon or what is out of bounds. Allocates: for a watcher, not a cycle.
Result<JointStateMessage> decode_joint_state(std::span<const std::byte> bytes);

/// The largest JointState sample a reader of read_joint_states takes (64 joints of long names).
inline constexpr std::size_t kJointStateReadBytes = 64 * 1024;

/// Reads /joint_states in `ros_namespace` (joint_state_topic): `on_state` for each sample that
/// decodes, with the writer that sent it (MessageView's id); `on_bad` with why for one that does
/// not. On a DDS thread; best-effort, keep-last 1 (participant.hpp's foreign_reader).
Result<Reader*> read_joint_states(
    Participant& participant, const std::string& ros_namespace,
    std::function<void(const JointStateMessage&, std::uint64_t writer)> on_state,
    std::function<void(const std::string& why)> on_bad);

}  // namespace jb::dds
