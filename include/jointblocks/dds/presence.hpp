// Who of a distributed system is there. Every process publishes, every 20 ms (kBeat) and at once
// when its state changes, from a thread of its own, its device's name and state on
// "jb/<system>/presence"; every process keeps when it
// last heard of each device and in which state. Two uses:
//  - the start barrier: a device starts only once every device it talks to reports READY (all
//    of that device's own channels matched), because a DDS writer can see its reader before the
//    reader sees it, and best-effort samples sent in between are lost;
//  - a heartbeat independent of the control flow: a process that is stuck or gone stops beating
//    (the watchdog of a lockstep run names it). One that ends on purpose says Stopping first.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/dds/participant.hpp"
#include "jointblocks/dds/process_identity.hpp"

namespace jb::dds {

class Presence {
 public:
  /// Every beat is a sample each peer's receive thread wakes for, and renews the writer's DDS
  /// lease on Fast DDS's event thread: 20 ms, not 5, left that traffic a quarter of what it was
  /// (docs/performance.md). A dead process of this machine is found when a cycle stalls, from
  /// /proc, not from a missed beat (distributed/peer_watch.hpp).
  static constexpr std::chrono::milliseconds kBeat{20};
  enum class State : std::uint8_t { Waiting = 1, Ready = 2, Running = 3, Stopping = 4 };

  static Result<std::unique_ptr<Presence>> create(Participant& participant,
                                                  const std::string& system,
                                                  const std::string& device);
  ~Presence();

  /// Said at once (the start barrier waits for it), then with every beat.
  void set_state(State s);
  /// This device stops because `failed` failed: from now on it says Stopping with that name, so
  /// that a device which never heard of `failed` (it is no peer of it, or was killed before
  /// discovery reached it) does not take this stop for an end on purpose.
  void stop_for_failure(const std::string& failed);
  /// The device `device` said it stopped for (empty: it has not, or it ended on purpose).
  std::string stopped_for(const std::string& device) const;
  /// The devices of `peers` not heard of in a state at least `s`.
  std::vector<std::string> behind(const std::vector<std::string>& peers, State s) const;
  /// Every other device heard of.
  std::vector<std::string> known() const;
  /// Whether `device` said it is leaving (its last word was Stopping).
  bool left(const std::string& device) const;
  /// The devices whose presence writer lost its DDS liveliness (its lease lapsed: the process
  /// is gone or cut off), the second line behind the beats.
  std::vector<std::string> lost() const;
  /// Time since `device` was last heard of (a large value if never).
  std::chrono::milliseconds silent_for(const std::string& device) const;
  /// Whether the process of `device` still runs, where this machine's kernel can tell
  /// (process_identity.hpp): Unknown for one on another machine or never heard of.
  ProcessIdentity::Liveness liveness(const std::string& device) const;

 private:
  Presence() = default;
  void beat();
  /// State, this process's identity, the device, and after a NUL the failed device it stops
  /// for (if any).
  std::vector<std::byte> message() const;
  std::string failure_;  ///< set once, before failed_ is (the beat thread reads it after)
  std::atomic<bool> failed_{false};
  Writer* writer_ = nullptr;
  std::string device_;
  std::atomic<State> state_{State::Waiting};
  std::atomic<bool> stop_{false};
  std::mutex wake_mutex_;  ///< with wake_: the beat thread sleeps on it until a beat or a change
  std::condition_variable wake_;
  bool changed_ = false;  ///< under wake_mutex_
  void wake();
  std::thread thread_;
  struct Seen {
    std::mutex mutex;
    std::map<std::string, std::pair<State, std::chrono::steady_clock::time_point>> devices;
    std::map<std::uint64_t, std::string> writers;  ///< presence writer id -> device
    std::set<std::string> lost;
    std::map<std::string, ProcessIdentity> processes;
    std::map<std::string, std::string> stopped_for;  ///< device -> the failed device it named
  };
  std::shared_ptr<Seen> seen_ = std::make_shared<Seen>();
};

}  // namespace jb::dds
