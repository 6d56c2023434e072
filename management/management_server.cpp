// FORTE's management framing over TCP (management_server.hpp), with POSIX sockets.
#include "jointblocks/management/management_server.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "jointblocks/common/log.hpp"
#include "jointblocks/common/socket_io.hpp"
#include "jointblocks/runtime/fbdk_asn1.hpp"

namespace jb::management {

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

Result<std::unique_ptr<ManagementServer>> ManagementServer::open(ManagedDevice& device,
                                                                 ServerOptions options) {
  const std::string where = options.host + ":" + std::to_string(options.port);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(options.port));
  if (options.host == "localhost") options.host = "127.0.0.1";
  if (::inet_pton(AF_INET, options.host.c_str(), &addr.sin_addr) != 1)
    return Error{"jb serve: --host " + options.host + " is not an IPv4 address"};
  if (options.port < 0 || options.port > 65535)
    return Error{"jb serve: --port " + std::to_string(options.port) + " is not a port"};
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Error{"jb serve: cannot make a socket: " + errno_text()};
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 8) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    return Error{"jb serve: cannot listen on " + where + ": " + why};
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  return std::unique_ptr<ManagementServer>(
      new ManagementServer(device, std::move(options), fd, ntohs(addr.sin_port)));
}

ManagementServer::ManagementServer(ManagedDevice& device, ServerOptions options, int fd, int port)
    : device_(device), options_(std::move(options)), listen_fd_(fd), port_(port) {}

ManagementServer::~ManagementServer() {
  closing_.store(true);
  ::close(listen_fd_);
  std::vector<Connection> connections;
  {
    std::lock_guard lock(mutex_);
    for (auto& c : connections_) {
      if (c.fd >= 0) ::shutdown(c.fd, SHUT_RDWR);  // wakes its thread
    }
    connections.swap(connections_);
  }
  for (auto& c : connections) c.thread.join();
}

void ManagementServer::reap() {
  std::lock_guard lock(mutex_);
  for (auto it = connections_.begin(); it != connections_.end();) {
    if (it->done->load()) {
      it->thread.join();
      it = connections_.erase(it);
    } else {
      ++it;
    }
  }
}

void ManagementServer::run(const std::atomic<bool>& stop) {
  while (!stop.load() && !device_.kill_requested()) {
    pollfd p{listen_fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    reap();
    if (ready <= 0) continue;
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC);
    if (fd < 0) continue;
    char text[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
    std::string who = std::string(text) + ":" + std::to_string(ntohs(peer.sin_port));
    std::lock_guard lock(mutex_);
    if (static_cast<int>(connections_.size()) >= options_.max_connections) {
      log::warn("jb serve: " + who + ": refused, " + std::to_string(options_.max_connections) +
                " connections are open");
      ::close(fd);
      continue;
    }
    const int on = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    auto done = std::make_shared<std::atomic<bool>>(false);
    connections_.push_back({std::thread([this, fd, who, done] {
                              serve(fd, who);
                              done->store(true);
                            }),
                            fd, done});
  }
}

void ManagementServer::serve(int fd, std::string peer) {
  log::info("jb serve: connection from " + peer);
  std::vector<std::byte> in;
  std::byte chunk[4096];
  bool open = true;
  while (open && !closing_.load()) {
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    in.insert(in.end(), chunk, chunk + n);
    // As many whole requests as have come: destination, then request.
    while (open) {
      const auto dst = rt::fbdk::read_string(in);
      rt::fbdk::StringPoint req;
      if (dst.error == rt::fbdk::Asn1Error::None)
        req = rt::fbdk::read_string(std::span(in).subspan(dst.used));
      const auto error = dst.error != rt::fbdk::Asn1Error::None ? dst.error : req.error;
      if (error == rt::fbdk::Asn1Error::Truncated) break;  // more bytes to come
      if (error != rt::fbdk::Asn1Error::None) {
        log::error("jb serve: " + peer +
                   ": not a management request (a STRING data point, tag 0x50, "
                   "was expected): the connection is closed");
        open = false;
        break;
      }
      std::string response;
      try {
        response = device_.execute(dst.text, req.text);
      } catch (const std::exception& e) {
        // A bug or memory exhausted in one request: that request fails, the device goes on.
        log::error("jb serve: " + peer + ": a request failed: " + e.what());
        response =
            rt::short_response(rt::parse_request(req.text).request.id, rt::MgmReason::Overflow);
      }
      in.erase(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(dst.used + req.used));
      std::vector<std::byte> out;
      if (!rt::fbdk::append_string(response, out)) {
        log::error("jb serve: " + peer + ": a response of " + std::to_string(response.size()) +
                   " bytes does not fit a frame (65535 at most)");
        rt::fbdk::append_string(
            rt::short_response(rt::parse_request(req.text).request.id, rt::MgmReason::Overflow),
            out);
      }
      if (!send_all(fd, out)) open = false;
      if (device_.kill_requested()) open = false;
    }
  }
  {
    std::lock_guard lock(mutex_);  // before the number can be reused: the destructor shuts it
    for (auto& c : connections_) {
      if (c.fd == fd) c.fd = -1;
    }
  }
  ::close(fd);
  log::info("jb serve: " + peer + " closed");
}

}  // namespace jb::management
