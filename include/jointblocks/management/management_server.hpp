// The TCP port of a managed device (`jb serve`): FORTE's framing, as the 4diac IDE and FORTE's
// DEV_MGR speak it. A request is two fbdk STRING data points (0x50, a 2-byte big-endian length,
// the bytes): the destination (empty: the device) and the request's XML; the response is one.
// Each connection has a thread of its own and takes one request at a time, in order; several
// connections at once are served (FORTE takes one). A connection whose bytes are no such frame
// is closed with an error logged; the device goes on.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/management/managed_device.hpp"

namespace jb::management {

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< the address to listen on (loopback unless told)
  int port = 61499;                ///< 0: any free port (tests)
  int max_connections = 8;         ///< more at once are closed at accept, with a warning
};

class ManagementServer {
 public:
  /// Listens on host:port; the error names the address and why (in use, not an address).
  static Result<std::unique_ptr<ManagementServer>> open(ManagedDevice& device,
                                                        ServerOptions options);
  ~ManagementServer();
  ManagementServer(const ManagementServer&) = delete;
  ManagementServer& operator=(const ManagementServer&) = delete;

  int port() const { return port_; }
  /// Accepts and serves until `stop` is set or the device is killed.
  void run(const std::atomic<bool>& stop);

 private:
  ManagementServer(ManagedDevice& device, ServerOptions options, int fd, int port);
  void serve(int fd, std::string peer);
  void reap();

  ManagedDevice& device_;
  ServerOptions options_;
  int listen_fd_;
  int port_;
  std::atomic<bool> closing_{false};
  struct Connection {
    std::thread thread;
    int fd = -1;
    std::shared_ptr<std::atomic<bool>> done;
  };
  std::mutex mutex_;
  std::vector<Connection> connections_;
};

}  // namespace jb::management
