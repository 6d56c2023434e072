#include "jointblocks/distributed/start_barrier.hpp"

#include <thread>

namespace jb::distributed {

Result<bool> start_barrier(const rt::RemoteLinks& links, const blocks::DriveLinks* drives,
                           dds::Presence& presence, std::chrono::milliseconds timeout,
                           const std::atomic<bool>* cancel) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  auto cancelled = [&] { return cancel && cancel->load(); };
  auto names = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  const std::vector<std::string> peers = links.peers();
  // 1. Our own view.
  while ((!links.all_connected() || (drives && !drives->connected())) &&
         std::chrono::steady_clock::now() < until && !cancelled())
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (auto missing = links.unconnected(); !missing.empty() || (drives && !drives->connected())) {
    if (missing.empty()) missing.push_back("the other side of its drives");
    return Error{"no answer from " + names(missing)};
  }
  presence.set_state(dds::Presence::State::Ready);
  // 2. Theirs.
  std::vector<std::string> behind = presence.behind(peers, dds::Presence::State::Ready);
  while (!behind.empty() && std::chrono::steady_clock::now() < until && !cancelled()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    behind = presence.behind(peers, dds::Presence::State::Ready);
  }
  if (!behind.empty()) return Error{"no answer from " + names(behind) + " (not ready)"};
  presence.set_state(dds::Presence::State::Running);
  return true;
}

}  // namespace jb::distributed
