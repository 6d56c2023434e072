// ROS 2 tools see the arms a process simulates: every drive server of the process publishes its
// arm's joint states on /joint_states in its ROS 2 namespace (dds/joint_state.hpp) every
// `every`-th cycle and at the end, from SIM_CONTROL's thread, after the cycle's own state message.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/dds/joint_state.hpp"

namespace jb::distributed {

class JointStateFeed {
 public:
  /// Publishers are made when SIM_CONTROL attaches its arm (INIT: the joint names are known).
  /// `ros_namespace` must be one joint_state_topic() takes (the caller checks it first).
  JointStateFeed(dds::Participant& participant, const blocks::DriveLinks& drives, unsigned every,
                 std::string ros_namespace = "");
  ~JointStateFeed();
  JointStateFeed(const JointStateFeed&) = delete;
  JointStateFeed& operator=(const JointStateFeed&) = delete;
  /// Samples published so far, over all arms.
  std::uint64_t published() const;
  /// The first arm's feed's writer (JointStatePublisher::writer), once SIM_CONTROL attached it;
  /// any thread.
  std::optional<std::uint64_t> writer() const;

 private:
  std::vector<blocks::DriveServer*> servers_;
  std::vector<std::unique_ptr<dds::JointStatePublisher>> publishers_;  ///< one per server
  std::atomic<std::uint64_t> writer_{0};                               ///< writer(); 0: none yet
};

}  // namespace jb::distributed
