// A small HTTP/1.1 server on loopback for the live view: GET / is the page, GET /stream an event
// stream (Server-Sent Events: text/event-stream, which a browser's EventSource reads and
// reconnects by itself). One thread serves every connection with poll(); nothing blocks on a
// slow page: each connection's output is queued, and a stream that falls 4 MiB behind is
// closed (its page reconnects). Requests from another host name than the loopback's are refused
// (a page of another site cannot reach it by DNS rebinding).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "jointblocks/common/result.hpp"

namespace jb::view {

class StreamServer {
 public:
  struct Handlers {
    std::string page;                     ///< GET / (text/html)
    std::function<std::string()> opened;  ///< what a new stream gets first (SSE text)
    /// Every `period`, on the server's thread: SSE text for every open stream (empty: none).
    std::function<std::string()> tick;
    std::chrono::milliseconds period{33};
  };
  /// Listens on 127.0.0.1:`port` (0: one the kernel picks); an error names the port.
  static Result<std::unique_ptr<StreamServer>> listen(int port);
  ~StreamServer();
  StreamServer(const StreamServer&) = delete;
  StreamServer& operator=(const StreamServer&) = delete;

  int port() const { return port_; }
  void serve(Handlers handlers);  ///< starts the thread
  std::size_t streams() const { return streams_.load(); }
  /// `last` (SSE text) to every open stream, then the streams close, within `linger`; the
  /// thread ends.
  void finish(std::string last, std::chrono::milliseconds linger);

 private:
  StreamServer() = default;
  void run();
  struct Connection;
  int listen_fd_ = -1;
  int port_ = 0;
  Handlers handlers_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> streams_{0};
  std::mutex finish_mutex_;
  std::string last_;  ///< under finish_mutex_
  std::chrono::steady_clock::time_point finish_by_{};
  std::atomic<bool> finishing_{false};
};

}  // namespace jb::view
