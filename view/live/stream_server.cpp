#include "stream_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <vector>

namespace jb::view {

namespace {
constexpr std::size_t kMaxRequest = 8192;
constexpr std::size_t kMaxBehind = std::size_t{4} << 20;

constexpr auto kRequestTimeout = std::chrono::seconds(10);

std::string response(const char* status, const char* type, const std::string& body,
                     bool keep_open = false) {
  std::string r = std::string("HTTP/1.1 ") + status + "\r\nCache-Control: no-store\r\n";
  if (type) r += std::string("Content-Type: ") + type + "\r\nX-Content-Type-Options: nosniff\r\n";
  if (keep_open)
    r += "Connection: keep-alive\r\n\r\n";
  else if (type)
    r += "Content-Length: " + std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n";
  else
    r += "Connection: close\r\n\r\n";  // 204: no body, and no Content-Length (RFC 9110)
  return r + body;
}

/// The request's Host names this server: 127.0.0.1 or localhost, with our port.
bool from_loopback_name(const std::string& request, int port) {
  std::string lower = request;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto at = lower.find("\r\nhost:");
  if (at == std::string::npos) return false;
  const auto begin = lower.find_first_not_of(" \t", at + 7);
  if (begin == std::string::npos) return false;
  const auto line_end = lower.find("\r\n", begin);
  if (line_end == std::string::npos) return false;
  const auto end = lower.find_last_not_of(" \t", line_end - 1) + 1;
  const std::string host = lower.substr(begin, end - begin);
  const std::string p = ":" + std::to_string(port);
  return host == "127.0.0.1" + p || host == "localhost" + p;
}
}  // namespace

struct StreamServer::Connection {
  int fd = -1;
  std::string in, out;
  std::size_t sent = 0;      ///< of `out` (a page of megabytes is not moved after every send)
  bool stream = false;       ///< an event stream: kept open
  bool close_after = false;  ///< a page or an error: closed once `out` is sent
  bool fresh = false;        ///< became a stream this turn: it has the latest already
  bool read_done = false;    ///< the client sent all it will (it half-closed)
  std::chrono::steady_clock::time_point opened = std::chrono::steady_clock::now();
};

Result<std::unique_ptr<StreamServer>> StreamServer::listen(int port) {
  if (port < 0 || port > 65535)
    return Error{"--view " + std::to_string(port) + ": not a port (0..65535; 0: any free one)"};
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return Error{std::string("the live view's socket: ") + std::strerror(errno)};
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 16) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return Error{"--view " + std::to_string(port) +
                 ": cannot listen on 127.0.0.1:" + std::to_string(port) + " (" + why + ")"};
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  auto s = std::unique_ptr<StreamServer>(new StreamServer());
  s->listen_fd_ = fd;
  s->port_ = ntohs(a.sin_port);
  return s;
}

StreamServer::~StreamServer() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void StreamServer::serve(Handlers handlers) {
  handlers_ = std::move(handlers);
  thread_ = std::thread([this] { run(); });
}

void StreamServer::finish(std::string last, std::chrono::milliseconds linger) {
  {
    std::lock_guard lock(finish_mutex_);
    last_ = std::move(last);
    finish_by_ = std::chrono::steady_clock::now() + linger;
  }
  finishing_.store(true);
  if (thread_.joinable()) thread_.join();
}

void StreamServer::run() {
  std::vector<Connection> connections;
  auto next_tick = std::chrono::steady_clock::now();
  bool finished = false;
  std::chrono::steady_clock::time_point deadline{};
  while (!stop_.load()) {
    if (finishing_.load() && !finished) {
      std::lock_guard lock(finish_mutex_);
      for (auto& c : connections)
        if (c.stream) {
          c.out += last_;
          c.close_after = true;
        }
      deadline = finish_by_;
      finished = true;
    }
    if (finished && (connections.empty() || std::chrono::steady_clock::now() >= deadline)) break;
    std::vector<pollfd> fds;
    fds.push_back({listen_fd_, static_cast<short>(finished ? 0 : POLLIN), 0});
    for (const auto& c : connections)
      fds.push_back(
          {c.fd,
           static_cast<short>((c.read_done ? 0 : POLLIN) | (c.sent < c.out.size() ? POLLOUT : 0)),
           0});
    ::poll(fds.data(), fds.size(), 10);
    if (!finished && (fds[0].revents & POLLIN)) {
      for (;;) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        connections.emplace_back().fd = fd;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    std::string ticked;
    if (!finished && now >= next_tick) {
      ticked = handlers_.tick ? handlers_.tick() : std::string();
      next_tick = now + handlers_.period;
    }
    for (std::size_t i = 0; i < connections.size(); ++i) {
      Connection& c = connections[i];
      const short revents = i + 1 < fds.size() ? fds[i + 1].revents : short(0);
      bool drop = (revents & (POLLERR | POLLNVAL)) != 0;
      c.fresh = false;
      if (!drop && !c.read_done && (revents & (POLLIN | POLLHUP))) {
        char buf[2048];
        const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
        if (n < 0 && errno != EAGAIN && errno != EINTR) drop = true;
        // The client has sent all it will: a stream's page has gone; a page's request may
        // still be answered (a client may half-close after its request).
        if (n == 0) {
          c.read_done = true;
          if (c.stream || (!c.close_after && c.in.find("\r\n\r\n") == std::string::npos))
            drop = true;
        }
        if (n > 0 && !c.stream && !c.close_after) c.in.append(buf, static_cast<std::size_t>(n));
      }
      // A request that never completes holds nothing for long.
      if (!drop && !c.stream && !c.close_after && now - c.opened > kRequestTimeout) drop = true;
      if (!drop && !c.stream && !c.close_after && c.in.find("\r\n\r\n") != std::string::npos) {
        const std::string line = c.in.substr(0, c.in.find("\r\n"));
        if (!from_loopback_name(c.in, port_)) {
          c.out = response("403 Forbidden", "text/plain", "the live view answers 127.0.0.1 only\n");
        } else if (line.rfind("GET / ", 0) == 0 || line.rfind("GET /index.html ", 0) == 0) {
          c.out = response("200 OK", "text/html; charset=utf-8", handlers_.page);
        } else if (line.rfind("GET /stream ", 0) == 0) {
          c.out = response("200 OK", "text/event-stream", "", true) + "retry: 500\n\n" +
                  (handlers_.opened ? handlers_.opened() : std::string());
          c.stream = true;
          c.fresh = true;
          streams_.fetch_add(1);
        } else if (line.rfind("GET /favicon.ico ", 0) == 0) {
          c.out = response("204 No Content", nullptr, "");  // none: no error in the page
        } else if (line.rfind("GET ", 0) == 0) {
          c.out = response("404 Not Found", "text/plain", "the live view has / and /stream\n");
        } else {
          c.out = response("405 Method Not Allowed", "text/plain", "the live view takes GET\n");
        }
        if (!c.stream) c.close_after = true;
        c.in.clear();
      } else if (!drop && c.in.size() > kMaxRequest) {
        drop = true;
      }
      if (!drop && c.stream && !c.fresh && !ticked.empty() && !c.close_after) c.out += ticked;
      if (!drop && c.out.size() - c.sent > kMaxBehind && c.stream) drop = true;  // it reconnects
      while (!drop && c.sent < c.out.size()) {
        const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL);
        if (n > 0) {
          c.sent += static_cast<std::size_t>(n);
          if (c.sent == c.out.size()) {
            c.out.clear();
            c.sent = 0;
          }
        } else {
          if (n < 0 && errno != EAGAIN && errno != EINTR) drop = true;
          break;
        }
      }
      if (!drop && c.close_after && c.out.empty()) drop = true;
      if (drop) {
        if (c.stream) streams_.fetch_sub(1);
        ::close(c.fd);
        c.fd = -1;
      }
    }
    std::erase_if(connections, [](const Connection& c) { return c.fd < 0; });
  }
  for (auto& c : connections) {
    if (c.stream) streams_.fetch_sub(1);
    ::close(c.fd);
  }
}

}  // namespace jb::view
