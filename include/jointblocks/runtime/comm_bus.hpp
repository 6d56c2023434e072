// Where PUBLISH_n / SUBSCRIBE_n and CLIENT_m_n / SERVER_m_n find each other, by ID. A system has
// one bus (system_services.hpp): its own in-process one by default; a process that runs one
// device of a distributed system gives it one that also carries the same messages to the other
// processes (jb_dds).
//
// What travels is bytes: a value list in the wire format, each value preceded by its type's name
// (checked by the receiving block against its own ports), so a message means the same in every
// process. A receiving block owns a Mailbox: the bus delivers into it from any thread, and the
// block's own thread runs what arrived, unless the block has closed the mailbox (left the bus,
// re-initialised, stopped) in between: a delivery never reaches a block that has gone.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::rt {

class Resource;

class Mailbox : public std::enable_shared_from_this<Mailbox> {
 public:
  /// `receive` runs on `owner`'s thread with the message and the token a reply goes to (a
  /// server's requests; zero otherwise).
  using Receive = std::function<void(std::span<const std::byte> message, std::uint64_t token)>;
  Mailbox(Resource& owner, Receive receive);
  /// Any thread: the message is copied and posted to the owner.
  void deliver(std::span<const std::byte> message, std::uint64_t token = 0);
  /// A thread of the block's own (a socket's receiving thread): if the owner is idle the message
  /// runs here and now, with what it causes, on this thread, copying nothing (one wake-up per
  /// message, not two, as the Fast DDS links do: docs/distribution.md); else as deliver().
  void deliver_here_or_post(std::span<const std::byte> message, std::uint64_t token = 0);
  /// The owner's thread: nothing delivered after this runs.
  void close() { open_.store(false, std::memory_order_release); }

 private:
  friend struct MailboxDelivery;
  Resource& owner_;
  Receive receive_;
  std::atomic<bool> open_{true};
};

/// Where one PUBLISH's messages go, found once at its INIT (CommBus::publication), so that a REQ
/// looks up nothing and allocates nothing on its way to the bus's transport.
class Publication {
 public:
  virtual ~Publication() = default;
  virtual void send(std::span<const std::byte> message) = 0;
};

class CommBus {
 public:
  virtual ~CommBus() = default;
  virtual void subscribe(const std::string& id, std::shared_ptr<Mailbox> box) = 0;
  virtual void unsubscribe(const std::string& id, const Mailbox* box) = 0;
  virtual void publish(const std::string& id, std::span<const std::byte> message) = 0;
  /// False if another server has that ID.
  virtual bool serve(const std::string& id, std::shared_ptr<Mailbox> requests) = 0;
  virtual void unserve(const std::string& id, const Mailbox* requests) = 0;
  /// Sends a request to the server of `id`, whose response comes back to `replies`; false if no
  /// server is known (in this process, or, for a distributed bus, at all).
  virtual bool request(const std::string& id, std::span<const std::byte> message,
                       std::shared_ptr<Mailbox> replies) = 0;
  /// The server's answer to the request that came with `token`.
  virtual void respond(const std::string& id, std::uint64_t token,
                       std::span<const std::byte> message) = 0;
  /// A PUBLISH of `id` is here and will send through what this returns: a bus that reaches other
  /// processes prepares its way there now, at INIT, so that the first message is not lost to
  /// discovery. The publication lives no longer than the bus; null if the bus cannot publish
  /// `id` (its INIT then fails).
  virtual std::unique_ptr<Publication> publication(const std::string& id);
  /// The largest message this bus carries (bytes): a block refuses a larger one with a STATUS
  /// (a bus never drops one in silence).
  virtual std::size_t max_message() const { return SIZE_MAX; }
  virtual void advertise_requests(const std::string& /*id*/) {}
};

/// Blocks of one process meet here; a bus that reaches other processes builds on it.
class LocalCommBus : public CommBus {
 public:
  void subscribe(const std::string& id, std::shared_ptr<Mailbox> box) override;
  void unsubscribe(const std::string& id, const Mailbox* box) override;
  void publish(const std::string& id, std::span<const std::byte> message) override;
  bool serve(const std::string& id, std::shared_ptr<Mailbox> requests) override;
  void unserve(const std::string& id, const Mailbox* requests) override;
  bool request(const std::string& id, std::span<const std::byte> message,
               std::shared_ptr<Mailbox> replies) override;
  void respond(const std::string& id, std::uint64_t token,
               std::span<const std::byte> message) override;

 protected:
  /// Whether a server of `id` is in this process.
  bool serves(const std::string& id);
  /// Remembers where the answer to a request goes; the token to give the server.
  std::uint64_t await_reply(std::shared_ptr<Mailbox> replies);
  /// Hands a request to this process's server of `id` with `token`; false if there is none.
  bool deliver_request(const std::string& id, std::span<const std::byte> message,
                       std::uint64_t token);
  /// Delivers to every subscriber of `id` in this process.
  void deliver_published(const std::string& id, std::span<const std::byte> message);

 private:
  std::mutex mutex_;
  std::multimap<std::string, std::shared_ptr<Mailbox>> subscribers_;
  /// subscribers_.size(), read without the lock: a process whose SUBSCRIBEs are all elsewhere
  /// (a device of a distributed system) publishes without the lock or a lookup.
  std::atomic<std::size_t> subscribed_{0};
  std::map<std::string, std::shared_ptr<Mailbox>> servers_;
  std::map<std::uint64_t, std::shared_ptr<Mailbox>> pending_;
  std::uint64_t next_token_ = 0;
};

/// The protocol an ID names if it is one this runtime does not speak: 4diac writes an ID as
/// `protocol[parameters]` (`fbdk[].ip[225.0.0.1:61499]`, `opc_ua[...]`, `mqtt[...]`,
/// `http[...]`, `raw[...]`); an ID with no prefix, or `loc[...]`, is this runtime's own bus
/// (in-process or Fast DDS). Empty if the ID is one of those.
std::string unsupported_protocol(std::string_view id);

/// A value list as a bus message: per value, its type name's length (one byte), the name, the
/// wire encoding. Empty on failure (a string too long to send).
std::vector<std::byte> encode_values(std::span<const Value> values);
/// The most bytes encode_values_into can write for values of these types (a buffer sized once).
std::size_t values_capacity(std::span<const Value* const> values);
/// The same message into `out`: its size, 0 if it does not fit (a string too long to send) or a
/// value has no type.
std::size_t encode_values_into(std::span<const Value* const> values, std::span<std::byte> out);
/// Reads a message into `out` (already typed: a block's RD ports); an error says what does not
/// fit ("RD_2 is INT, received DINT").
Result<bool> decode_values(std::span<const std::byte> message, std::span<Value*> out);

}  // namespace jb::rt
