// The runtime's Transport on Fast DDS: the channel from device A to device B of system S is the
// topic "jb/S/A/B", written by A's process, read by B's (one writer, so B receives in the order
// A sent). Messages keep the participant's QoS (participant.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "jointblocks/dds/participant.hpp"
#include "jointblocks/runtime/transport.hpp"

namespace jb::dds {

class DdsTransport final : public rt::Transport {
 public:
  DdsTransport(Participant& participant, std::string system);
  ~DdsTransport() override;

  /// On loopback (the default) one receiving thread takes every message in arrival order: yes.
  /// Across hosts, messages from different hosts may arrive out of their causal order (a joint's
  /// GET_ANGLE would wait, on that thread, for a state queued behind it): no.
  bool receives_on_own_thread() const override;
  Result<Outbound*> outbound(const std::string& from, const std::string& to,
                             std::size_t capacity) override;
  Result<Inbound*> inbound(const std::string& from, const std::string& to, std::size_t capacity,
                           Receive on_message) override;
  Result<Outbound*> topic_writer(const std::string& name, std::size_t capacity) override;
  Result<Inbound*> topic_reader(const std::string& name, std::size_t capacity,
                                Receive on_message) override;

 private:
  class Out;
  class In;
  Participant& participant_;
  std::string system_;
  std::vector<std::unique_ptr<Out>> outs_;
  std::vector<std::unique_ptr<In>> ins_;
};

}  // namespace jb::dds
