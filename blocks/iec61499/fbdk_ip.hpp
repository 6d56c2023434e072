// FORTE's network layer for an ID `fbdk[].ip[ADDR:PORT]` or `raw[].ip[ADDR:PORT]`, as its
// ipcomlayer has it: PUBLISH/SUBSCRIBE over UDP (a multicast group, or unicast to one host),
// CLIENT/SERVER over TCP. The bytes are FORTE's fbdk ASN.1 data points (fbdk_asn1.hpp) or, for
// raw[], a single STRING's bytes as they are. Each socket that receives has a thread of its own
// that hands whole messages to a callback (a block's mailbox); sending is a system call on the
// block's thread into a buffer sized at INIT (docs/ide.md).
//
// Multicast leaves and joins on the interface of SystemServices' FbdkNetwork (loopback unless
// `--fbdk-interface` names another), with loop-back on, so that devices of one host meet.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "jointblocks/blocks/fbdk_network.hpp"
#include "jointblocks/common/result.hpp"

namespace jb::rt::fbdk {

struct IpId {
  bool raw = false;  ///< raw[]: a STRING's bytes, no ASN.1
  std::string host;
  std::uint16_t port = 0;
  bool multicast = false;  ///< 224.0.0.0/4
};

/// Whether `id` names FORTE's IP layer (fbdk[].ip[...] or raw[].ip[...]).
bool is_ip_id(std::string_view id);
/// Reads such an ID; the error says what is wrong with it ("fbdk[].ip[...] needs ADDR:PORT").
Result<IpId> parse_ip_id(std::string_view id);

/// Splits a TCP stream into messages: the length of the first whole message at the front of the
/// bytes, 0 if more are needed, or SIZE_MAX if they can never be one.
using Framer = std::function<std::size_t(std::span<const std::byte>)>;
/// Receives one message (and, from a server, the connection it came on).
using OnMessage = std::function<void(std::span<const std::byte>, std::uint64_t connection)>;

/// A socket's receiving thread, stopped and joined with its owner.
class Receiver {
 public:
  ~Receiver();
  void stop();
  /// Whether the caller is this socket's receiving thread (running a message inline).
  bool on_own_thread() const { return std::this_thread::get_id() == thread_.get_id(); }

 protected:
  void start(std::function<void()> loop);
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

/// PUBLISH: one datagram per message to the group or host.
class UdpSender {
 public:
  static Result<std::unique_ptr<UdpSender>> open(const IpId& id, const FbdkNetwork& net);
  ~UdpSender();
  bool send(std::span<const std::byte> message);

 private:
  int fd_ = -1;
  std::vector<std::byte> address_;  ///< a sockaddr_in
};

/// SUBSCRIBE: every datagram to the group or port, whole.
class UdpListener : public Receiver {
 public:
  static Result<std::unique_ptr<UdpListener>> open(const IpId& id, const FbdkNetwork& net,
                                                   OnMessage on_message);
  ~UdpListener();
  /// Closes a listener from any thread, its own included (a SUBSCRIBE's INIT run inline by its
  /// socket's thread, which cannot join itself): there the port is closed at once, so that a new
  /// INIT can bind it, and another thread waits for the loop to return and frees it.
  static void retire(std::unique_ptr<UdpListener> listener);

 private:
  int fd_ = -1;
};

/// CLIENT: connected at INIT; requests sent, responses framed and handed on.
class TcpClient : public Receiver {
 public:
  static Result<std::unique_ptr<TcpClient>> open(const IpId& id, Framer framer,
                                                 OnMessage on_message);
  ~TcpClient();
  bool send(std::span<const std::byte> message);
  bool connected() const { return !closed_.load(); }

 private:
  int fd_ = -1;
  std::atomic<bool> closed_{false};
};

/// SERVER: listens at INIT; each connection's requests framed and handed on with its number,
/// to which respond() sends the answer.
class TcpServer : public Receiver {
 public:
  static Result<std::unique_ptr<TcpServer>> open(const IpId& id, Framer framer,
                                                 OnMessage on_message);
  ~TcpServer();
  bool respond(std::uint64_t connection, std::span<const std::byte> message);

 private:
  void serve(const Framer& framer, const OnMessage& on_message);
  int fd_ = -1;
  std::mutex mutex_;
  std::map<std::uint64_t, int> connections_;  ///< number -> socket
};

}  // namespace jb::rt::fbdk
