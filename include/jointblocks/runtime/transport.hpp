// What carries messages between devices that run in different processes. The runtime asks for
// one ordered channel per pair of devices (everything device A sends device B travels in order
// on it, as events between two resources of one process keep their order); jb_dds implements it
// on Fast DDS, tests implement it in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "jointblocks/common/result.hpp"

namespace jb::rt {

class Transport {
 public:
  virtual ~Transport() = default;

  class Outbound {
   public:
    virtual ~Outbound() = default;
    /// Sends one message (at most the channel's capacity) of `cycle` (0 outside cycles); false if
    /// it could not be handed to the transport. Allocates nothing.
    virtual bool send(std::span<const std::byte> message, std::uint64_t cycle) = 0;
    /// How many receiving sides are there (matched); a topic may have several.
    virtual int matched() const = 0;
    bool connected() const { return matched() > 0; }
  };
  /// Called on a transport thread for each message: its sequence number on the channel (1, 2, ...
  /// in the order sent), its cycle, its bytes (valid during the call only).
  using Receive =
      std::function<void(std::uint64_t sequence, std::uint64_t cycle, std::span<const std::byte>)>;

  /// Whether `Receive` callbacks come on a thread of the transport's own that runs nothing else
  /// (so a receiver may run an idle resource's work on it: Resource::run_or_post), not on the
  /// sender's thread, and in the order the messages were sent whatever their channel, between
  /// two processes of one host: a message of a cycle never overtakes the state that begun it.
  virtual bool receives_on_own_thread() const { return false; }

  /// The channel from device `from` (this process) to device `to`.
  virtual Result<Outbound*> outbound(const std::string& from, const std::string& to,
                                     std::size_t capacity) = 0;
  class Inbound {
   public:
    virtual ~Inbound() = default;
    /// How many sending sides are there (matched); a topic may have several.
    virtual int matched() const = 0;
    bool connected() const { return matched() > 0; }
  };
  /// Receives what device `from` sends device `to` (this process). (A peer that goes away is
  /// not the channel's to tell: jb_dds's presence topic watches every device.)
  virtual Result<Inbound*> inbound(const std::string& from, const std::string& to,
                                   std::size_t capacity, Receive on_message) = 0;
  /// A topic of the system by name ("drive/arm/state"), written from this process (several
  /// processes may write one topic: a reader then sees each writer's sequence).
  virtual Result<Outbound*> topic_writer(const std::string& name, std::size_t capacity) = 0;
  virtual Result<Inbound*> topic_reader(const std::string& name, std::size_t capacity,
                                        Receive on_message) = 0;
};

}  // namespace jb::rt
