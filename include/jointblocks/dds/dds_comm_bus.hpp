// The CommBus of a process that runs one device of a distributed system: PUBLISH/SUBSCRIBE and
// CLIENT/SERVER meet in this process as on the in-process bus, and also across processes on
// DDS topics named after the ID: "jb/<system>/pub/<ID>" (every PUBLISH of the ID writes, every
// SUBSCRIBE's process reads), "jb/<system>/req/<ID>" (clients write, the server's process
// reads) and "jb/<system>/rsp/<ID>" (the server's process writes, clients' processes read).
// A message names the process it comes from (a random 64-bit number), so a process ignores its
// own publications coming back, and a response finds the process and the request it answers.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "jointblocks/dds/participant.hpp"
#include "jointblocks/runtime/comm_bus.hpp"

namespace jb::dds {

class DdsCommBus final : public rt::LocalCommBus {
 public:
  /// The largest message a bus topic carries (a PUBLISH_n's values).
  static constexpr std::size_t kCapacity = 8192;

  DdsCommBus(Participant& participant, std::string system);

  std::size_t max_message() const override { return kCapacity; }
  void subscribe(const std::string& id, std::shared_ptr<rt::Mailbox> box) override;
  void publish(const std::string& id, std::span<const std::byte> message) override;
  bool serve(const std::string& id, std::shared_ptr<rt::Mailbox> requests) override;
  bool request(const std::string& id, std::span<const std::byte> message,
               std::shared_ptr<rt::Mailbox> replies) override;
  void respond(const std::string& id, std::uint64_t token,
               std::span<const std::byte> message) override;
  /// Its writer made now, so that the first message is not lost to discovery.
  std::unique_ptr<rt::Publication> publication(const std::string& id) override;
  void advertise_requests(const std::string& id) override;

 private:
  class DdsPublication;
  Writer* writer(const std::string& what);
  void reader(const std::string& what, MessageHandler handler);
  void send(Writer* w, std::uint64_t origin, std::uint64_t token, std::span<const std::byte> m);

  Participant& participant_;
  std::string system_;
  std::uint64_t me_;
  std::mutex mutex_;
  std::map<std::string, Writer*> writers_;
  std::map<std::string, bool> readers_;
  /// Tokens this process gave its servers for requests from other processes.
  std::map<std::uint64_t, std::pair<std::uint64_t, std::uint64_t>> remote_requests_;
  std::uint64_t next_remote_ = 0;
};

}  // namespace jb::dds
