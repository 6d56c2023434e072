#include "jointblocks/distributed/joint_state_feed.hpp"

#include "jointblocks/common/log.hpp"

namespace jb::distributed {

JointStateFeed::JointStateFeed(dds::Participant& participant, const blocks::DriveLinks& drives,
                               unsigned every, std::string ros_namespace) {
  for (const auto& s : drives.servers()) {
    blocks::DriveServer* server = s.get();
    const std::size_t i = servers_.size();
    servers_.push_back(server);
    publishers_.emplace_back();
    server->on_attach(
        [this, i, server, &participant, every, ros_namespace](const blocks::SimulatedArm& arm) {
          if (publishers_[i]) return;  // a second INIT: the same arm's names
          auto p =
              dds::JointStatePublisher::create(participant, arm.chain().joint_names, ros_namespace);
          if (!p) {
            log::warn("drive '" + server->name() +
                      "': no /joint_states for ROS 2: " + p.error().message);
            return;
          }
          publishers_[i] = std::move(*p);
          if (i == 0) writer_.store(publishers_[i]->writer(), std::memory_order_release);
          dds::JointStatePublisher* publisher = publishers_[i].get();
          server->observe_states(
              [publisher](std::span<const double> q, std::span<const double> qd,
                          std::span<const double> tau) { publisher->publish(q, qd, tau); },
              every);
        });
  }
}

JointStateFeed::~JointStateFeed() {
  for (blocks::DriveServer* s : servers_) {
    s->observe_states({}, 1);
    s->on_attach({});
  }
  // The last state is what a ROS 2 tool most wants: it is reliable, let it arrive.
  for (const auto& p : publishers_)
    if (p && !p->flush(std::chrono::seconds(2)))
      log::warn("/joint_states: a reader did not acknowledge the last state within 2 s");
}

std::uint64_t JointStateFeed::published() const {
  std::uint64_t n = 0;
  for (const auto& p : publishers_)
    if (p) n += p->published();
  return n;
}

std::optional<std::uint64_t> JointStateFeed::writer() const {
  const std::uint64_t w = writer_.load(std::memory_order_acquire);
  if (w == 0) return std::nullopt;
  return w;
}

}  // namespace jb::distributed
