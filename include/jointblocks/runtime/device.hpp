// A device: one process's resources and the clock its timed blocks (E_DELAY, E_CYCLE) use.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/runtime/resource.hpp"

namespace jb::rt {

class SystemServices;

/// Posts events to resources at points in time. Real mode runs a thread on the steady clock;
/// manual mode (tests, the harness) moves only when advance() is called, deterministically.
class TimerService {
 public:
  using Handle = std::uint64_t;
  explicit TimerService(bool manual);
  ~TimerService();

  Time now() const;
  /// How a timer that falls due reaches its resource.
  enum class Delivery {
    Post,       ///< posted: the resource's thread runs it (the clock's thread moves on at once)
    RunIfIdle,  ///< run on the clock's thread if the resource is idle (Resource::run_or_post):
                ///< one thread wake-up, not two. For a resource's one paced timer (SIM_CONTROL
                ///< PACED): the clock's thread is held for the burst it starts.
  };
  /// Posts `target` to `resource` at `when` (absolute, on this service's clock).
  Handle schedule_at(Time when, Resource* resource, const EventTarget& target,
                     Delivery how = Delivery::Post);
  void cancel(Handle h);
  /// Manual mode: moves the clock by `dt`, posting every timer that falls due, in time order.
  void advance(Time dt);
  bool manual() const { return manual_; }
  /// Ends the clock's thread: no timer fires after it returns. A device calls it before its
  /// resources go, so that a timer falling due then is never posted to a resource being freed.
  void shutdown();

 private:
  void thread_main();
  struct Entry {
    Handle handle;
    Resource* resource;
    EventTarget target;
    Delivery how = Delivery::Post;
  };
  bool manual_;
  std::chrono::steady_clock::time_point epoch_;
  Time manual_now_{};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::multimap<std::int64_t, Entry> entries_;
  Handle next_handle_ = 1;
  bool stop_ = false;
  std::thread thread_;
};

class Device {
 public:
  /// `services`: its system's (null: one of its own, for a device made alone).
  explicit Device(std::string name, bool manual_clock = false,
                  std::shared_ptr<SystemServices> services = nullptr);
  ~Device();

  const std::string& name() const { return name_; }
  Resource& add_resource(const std::string& name);
  Resource* find_resource(const std::string& name) const;
  const std::vector<std::unique_ptr<Resource>>& resources() const { return resources_; }
  TimerService& timers() { return timers_; }

  /// What the blocks of its system share (system_services.hpp).
  SystemServices& services() const { return *services_; }
  const std::shared_ptr<SystemServices>& shared_services() const { return services_; }

 private:
  std::shared_ptr<SystemServices> services_;
  std::string name_;
  TimerService timers_;
  std::vector<std::unique_ptr<Resource>> resources_;
};

}  // namespace jb::rt
