// A small client of FORTE's management port, as the 4diac IDE is one (its
// EthernetDeviceManagementCommunicationHandler): a request is two STRING data points (0x50, a
// 2-byte big-endian length, the bytes), the destination and the XML; the response one. Written
// here from that description, not with the runtime's codec, so that the two check each other.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace jb::test {

class ManagementClient {
 public:
  /// Connects to 127.0.0.1:port, trying for up to `wait` (the device may be starting).
  explicit ManagementClient(int port, std::chrono::milliseconds wait = std::chrono::seconds(10)) {
    const auto until = std::chrono::steady_clock::now() + wait;
    while (fd_ < 0 && std::chrono::steady_clock::now() < until) {
      const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in addr{};
      addr.sin_family = AF_INET;
      addr.sin_port = htons(static_cast<std::uint16_t>(port));
      addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
        fd_ = fd;
        timeval tv{3, 0};  // the IDE's default read timeout
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      } else {
        ::close(fd);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
  }
  ~ManagementClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  ManagementClient(const ManagementClient&) = delete;
  ManagementClient& operator=(const ManagementClient&) = delete;
  bool connected() const { return fd_ >= 0; }

  /// Sends raw bytes (a broken frame, in a test).
  bool send_bytes(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }
  /// One request; the response's text, or nothing if the connection ended or timed out.
  std::optional<std::string> request(const std::string& destination, const std::string& xml) {
    if (!send_bytes(frame(destination) + frame(xml))) return std::nullopt;
    std::string head;
    if (!receive(3, head)) return std::nullopt;
    const std::size_t n =
        (static_cast<unsigned char>(head[1]) << 8) | static_cast<unsigned char>(head[2]);
    std::string body;
    if (!receive(n, body)) return std::nullopt;
    return body;
  }
  /// True once the device has closed the connection (reads until then, at most 3 s).
  bool closed_by_peer() {
    char c;
    return ::recv(fd_, &c, 1, 0) == 0;
  }
  /// Every line of a FORTE boot file sent in order: the responses.
  std::vector<std::string> send_boot_file(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto semi = line.find(';');
      if (semi == std::string::npos) continue;
      out.push_back(request(line.substr(0, semi), line.substr(semi + 1)).value_or("(no response)"));
    }
    return out;
  }

 private:
  static std::string frame(const std::string& s) {
    std::string out = {'\x50', static_cast<char>(s.size() >> 8),
                       static_cast<char>(s.size() & 0xFF)};
    return out + s;
  }
  bool receive(std::size_t n, std::string& out) {
    out.resize(n);
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::recv(fd_, out.data() + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  }
  int fd_ = -1;
};

/// A TCP port of loopback that was free a moment ago.
inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

}  // namespace jb::test
