// FORTE's IP layer with POSIX sockets (fbdk_ip.hpp).
#include "fbdk_ip.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "jointblocks/common/log.hpp"
#include "jointblocks/common/socket_io.hpp"

namespace jb::rt::fbdk {

namespace {

constexpr std::size_t kMaxBuffered = 1 << 20;  ///< a stream that holds no message in this: closed
constexpr int kPollMs = 100;                   ///< how soon a receiving thread sees its stop
/// A CLIENT's INIT waits this long for its server (on the resource's thread, as FORTE's does).
constexpr int kConnectMs = 1000;
/// A send to a peer that does not read fails after this, rather than stall a resource's thread.
constexpr int kSendTimeoutMs = 200;

void set_send_timeout(int fd) {
  timeval tv{0, kSendTimeoutMs * 1000};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

/// connect() that gives up after `ms` (errno then ETIMEDOUT); the socket is left blocking.
bool connect_within(int fd, const sockaddr_in& a, int ms) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  int r = ::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (r != 0 && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, ms) == 1) {
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      errno = err;
      r = err == 0 ? 0 : -1;
    } else {
      errno = ETIMEDOUT;
    }
  }
  ::fcntl(fd, F_SETFL, flags);
  return r == 0;
}

std::string errno_text() {
  return std::strerror(errno);
}

sockaddr_in address_of(const IpId& id) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(id.port);
  ::inet_pton(AF_INET, id.host.c_str(), &a.sin_addr);
  return a;
}

std::string where(const IpId& id) {
  return id.host + ":" + std::to_string(id.port);
}

/// Hands on every whole message at the front of `buffer`; false if the bytes can never be one.
bool drain(std::vector<std::byte>& buffer, const Framer& framer, const OnMessage& on_message,
           std::uint64_t connection) {
  while (!buffer.empty()) {
    const std::size_t n = framer(buffer);
    if (n == SIZE_MAX) return false;
    if (n == 0) return buffer.size() <= kMaxBuffered;
    on_message(std::span<const std::byte>(buffer.data(), n), connection);
    buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return true;
}

}  // namespace

bool is_ip_id(std::string_view id) {
  return id.starts_with("fbdk[") || id.starts_with("raw[");
}

Result<IpId> parse_ip_id(std::string_view id) {
  IpId out;
  out.raw = id.starts_with("raw[");
  const std::string_view layer = out.raw ? "raw[]" : "fbdk[]";
  const std::string text(id);
  if (!id.starts_with(layer) || !id.substr(layer.size()).starts_with(".ip[") || !id.ends_with("]"))
    return Error{"ID " + text + ": FORTE's IP layer is written " + std::string(layer) +
                 ".ip[ADDR:PORT] (no other layer below " + std::string(layer) + " is supported)"};
  const std::string_view inner = id.substr(layer.size() + 4, id.size() - layer.size() - 5);
  const auto colon = inner.rfind(':');
  if (colon == std::string_view::npos) return Error{"ID " + text + ": needs ADDR:PORT"};
  out.host = std::string(inner.substr(0, colon));
  if (out.host == "localhost") out.host = "127.0.0.1";
  const std::string_view port = inner.substr(colon + 1);
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || end != port.data() + port.size() || value == 0 || value > 65535)
    return Error{"ID " + text + ": '" + std::string(port) + "' is not a port"};
  out.port = static_cast<std::uint16_t>(value);
  in_addr a{};
  if (::inet_pton(AF_INET, out.host.c_str(), &a) != 1)
    return Error{"ID " + text + ": '" + out.host + "' is not an IPv4 address"};
  out.multicast = (ntohl(a.s_addr) >> 28) == 0xE;
  return out;
}

Receiver::~Receiver() {
  stop();
}

void Receiver::stop() {
  stopping_.store(true);
  if (thread_.joinable()) thread_.join();
}

void Receiver::start(std::function<void()> loop) {
  thread_ = std::thread([loop = std::move(loop)] {
    // What a receiving loop throws (memory exhausted) ends that thread, logged, not the process.
    try {
      loop();
    } catch (const std::exception& e) {
      log::error(std::string("fbdk: a receiving thread ended: ") + e.what());
    }
  });
}

// ---- UDP ---------------------------------------------------------------------------------------

Result<std::unique_ptr<UdpSender>> UdpSender::open(const IpId& id, const FbdkNetwork& net) {
  auto s = std::make_unique<UdpSender>();
  s->fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s->fd_ < 0) return Error{"cannot make a UDP socket: " + errno_text()};
  if (id.multicast) {
    in_addr iface{};
    ::inet_pton(AF_INET, net.interface.c_str(), &iface);
    const unsigned char loop = 1, ttl = 1;
    if (::setsockopt(s->fd_, IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface) != 0)
      return Error{"multicast on interface " + net.interface + ": " + errno_text()};
    ::setsockopt(s->fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
    ::setsockopt(s->fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  }
  const sockaddr_in a = address_of(id);
  s->address_.resize(sizeof a);
  std::memcpy(s->address_.data(), &a, sizeof a);
  return s;
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::send(std::span<const std::byte> message) {
  const ssize_t n = ::sendto(fd_, message.data(), message.size(), 0,
                             reinterpret_cast<const sockaddr*>(address_.data()),
                             static_cast<socklen_t>(address_.size()));
  return n == static_cast<ssize_t>(message.size());
}

Result<std::unique_ptr<UdpListener>> UdpListener::open(const IpId& id, const FbdkNetwork& net,
                                                       OnMessage on_message) {
  auto l = std::make_unique<UdpListener>();
  l->fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (l->fd_ < 0) return Error{"cannot make a UDP socket: " + errno_text()};
  const int one = 1;
  // Several subscribers of one group on a host, as FORTE's do. A unicast port has one: a second
  // would silently take half of the datagrams, so its bind fails instead.
  if (id.multicast) {
    ::setsockopt(l->fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ::setsockopt(l->fd_, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
  }
  sockaddr_in a = address_of(id);
  if (::bind(l->fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return Error{"cannot receive on " + where(id) + ": " + errno_text()};
  if (id.multicast) {
    ip_mreq m{};
    m.imr_multiaddr = a.sin_addr;
    ::inet_pton(AF_INET, net.interface.c_str(), &m.imr_interface);
    if (::setsockopt(l->fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0)
      return Error{"cannot join " + id.host + " on interface " + net.interface + ": " +
                   errno_text()};
  }
  const int fd = l->fd_;
  UdpListener* self = l.get();
  l->start([self, fd, on_message = std::move(on_message)] {
    std::vector<std::byte> datagram(65536);
    while (!self->stopping_.load()) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, kPollMs) <= 0) continue;
      const ssize_t n = ::recv(fd, datagram.data(), datagram.size(), 0);
      if (n >= 0)
        on_message(std::span<const std::byte>(datagram.data(), static_cast<std::size_t>(n)), 0);
    }
  });
  return l;
}

UdpListener::~UdpListener() {
  stop();
  if (fd_ >= 0) ::close(fd_);
}

void UdpListener::retire(std::unique_ptr<UdpListener> listener) {
  if (!listener || !listener->on_own_thread()) return;  // freed here: its thread joined
  // The loop checks stopping_ as soon as this message's callback returns, before it touches the
  // socket again: closing it now is safe, and the object lives until that thread has ended.
  listener->stopping_.store(true);
  ::close(listener->fd_);
  listener->fd_ = -1;
  std::thread([l = std::move(listener)]() mutable { l.reset(); }).detach();
}

// ---- TCP ---------------------------------------------------------------------------------------

Result<std::unique_ptr<TcpClient>> TcpClient::open(const IpId& id, Framer framer,
                                                   OnMessage on_message) {
  auto c = std::make_unique<TcpClient>();
  c->fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (c->fd_ < 0) return Error{"cannot make a TCP socket: " + errno_text()};
  sockaddr_in a = address_of(id);
  if (!connect_within(c->fd_, a, kConnectMs))
    return Error{"cannot connect to " + where(id) + ": " + errno_text()};
  const int on = 1;
  ::setsockopt(c->fd_, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  set_send_timeout(c->fd_);
  const int fd = c->fd_;
  TcpClient* self = c.get();
  c->start([self, fd, framer = std::move(framer), on_message = std::move(on_message)] {
    std::vector<std::byte> buffer;
    std::byte chunk[4096];
    while (!self->stopping_.load()) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, kPollMs) <= 0) continue;
      const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
      if (n <= 0) break;
      buffer.insert(buffer.end(), chunk, chunk + n);
      if (!drain(buffer, framer, on_message, 0)) break;
    }
    self->closed_.store(true);
  });
  return c;
}

TcpClient::~TcpClient() {
  stop();
  if (fd_ >= 0) ::close(fd_);
}

bool TcpClient::send(std::span<const std::byte> message) {
  return !closed_.load() && send_all(fd_, message);
}

Result<std::unique_ptr<TcpServer>> TcpServer::open(const IpId& id, Framer framer,
                                                   OnMessage on_message) {
  auto s = std::make_unique<TcpServer>();
  s->fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s->fd_ < 0) return Error{"cannot make a TCP socket: " + errno_text()};
  const int one = 1;
  ::setsockopt(s->fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = address_of(id);
  if (::bind(s->fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(s->fd_, 4) != 0)
    return Error{"cannot listen on " + where(id) + ": " + errno_text()};
  TcpServer* self = s.get();
  s->start([self, framer = std::move(framer), on_message = std::move(on_message)] {
    self->serve(framer, on_message);
  });
  return s;
}

void TcpServer::serve(const Framer& framer, const OnMessage& on_message) {
  std::map<std::uint64_t, std::vector<std::byte>> buffers;
  std::uint64_t next = 1;
  std::byte chunk[4096];
  while (!stopping_.load()) {
    std::vector<pollfd> fds = {{fd_, POLLIN, 0}};
    std::vector<std::uint64_t> numbers = {0};
    {
      std::lock_guard lock(mutex_);
      for (const auto& [n, fd] : connections_) {
        fds.push_back({fd, POLLIN, 0});
        numbers.push_back(n);
      }
    }
    if (::poll(fds.data(), fds.size(), kPollMs) <= 0) continue;
    if (fds[0].revents & POLLIN) {
      const int c = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (c >= 0) {
        const int on = 1;
        ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
        set_send_timeout(c);
        std::lock_guard lock(mutex_);
        connections_[next++] = c;
      }
    }
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::recv(fds[i].fd, chunk, sizeof chunk, 0);
      auto& buffer = buffers[numbers[i]];
      bool keep = n > 0;
      if (keep) {
        buffer.insert(buffer.end(), chunk, chunk + n);
        keep = drain(buffer, framer, on_message, numbers[i]);
        if (!keep)
          log::warn("fbdk server: a client sent bytes that are no message of this SERVER: closed");
      }
      if (!keep) {
        std::lock_guard lock(mutex_);
        ::close(fds[i].fd);
        connections_.erase(numbers[i]);
        buffers.erase(numbers[i]);
      }
    }
  }
}

TcpServer::~TcpServer() {
  stop();
  std::lock_guard lock(mutex_);
  for (const auto& [n, fd] : connections_) ::close(fd);
  if (fd_ >= 0) ::close(fd_);
}

bool TcpServer::respond(std::uint64_t connection, std::span<const std::byte> message) {
  std::lock_guard lock(mutex_);
  const auto it = connections_.find(connection);
  return it != connections_.end() && send_all(it->second, message);
}

}  // namespace jb::rt::fbdk
