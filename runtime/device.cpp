#include "jointblocks/runtime/device.hpp"

#include <sys/prctl.h>

#include "jointblocks/runtime/system_services.hpp"

namespace jb::rt {

TimerService::TimerService(bool manual)
    : manual_(manual), epoch_(std::chrono::steady_clock::now()) {
  if (!manual_) thread_ = std::thread([this] { thread_main(); });
}

TimerService::~TimerService() {
  shutdown();
}

void TimerService::shutdown() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

Time TimerService::now() const {
  if (manual_) {
    std::lock_guard lock(mutex_);
    return manual_now_;
  }
  return Time{std::chrono::duration_cast<std::chrono::nanoseconds>(
                  std::chrono::steady_clock::now() - epoch_)
                  .count()};
}

TimerService::Handle TimerService::schedule_at(Time when, Resource* resource,
                                               const EventTarget& target, Delivery how) {
  Handle h;
  {
    std::lock_guard lock(mutex_);
    h = next_handle_++;
    entries_.emplace(when.ns, Entry{h, resource, target, how});
  }
  cv_.notify_all();
  return h;
}

void TimerService::cancel(Handle h) {
  std::lock_guard lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->second.handle == h) {
      entries_.erase(it);
      return;
    }
  }
}

void TimerService::advance(Time dt) {
  std::int64_t end;
  {
    std::lock_guard lock(mutex_);
    end = manual_now_.ns + dt.ns;
  }
  while (true) {
    Entry e;
    {
      std::lock_guard lock(mutex_);
      auto it = entries_.begin();
      if (it == entries_.end() || it->first > end) {
        manual_now_.ns = end;
        return;
      }
      manual_now_.ns = it->first;
      e = it->second;
      entries_.erase(it);
    }
    // Run the resource so that a block can schedule its next timer at the right virtual time.
    e.resource->post(e.target);
    e.resource->run_until_idle();
  }
}

void TimerService::thread_main() {
  // Linux lets a normal thread's timed waits end up to 50 us late (its timer slack) to batch
  // wake-ups; a timer of this clock is a cycle's start: 1 ns.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  std::unique_lock lock(mutex_);
  while (!stop_) {
    if (entries_.empty()) {
      cv_.wait(lock);
      continue;
    }
    const auto due = epoch_ + std::chrono::nanoseconds(entries_.begin()->first);
    if (std::chrono::steady_clock::now() < due) {
      cv_.wait_until(lock, due);
      continue;
    }
    Entry e = entries_.begin()->second;
    entries_.erase(entries_.begin());
    lock.unlock();
    if (e.how == Delivery::RunIfIdle)
      e.resource->run_or_post([r = e.resource, t = e.target] { r->enqueue(t); });
    else
      e.resource->post(e.target);
    lock.lock();
  }
}

Device::Device(std::string name, bool manual_clock, std::shared_ptr<SystemServices> services)
    : services_(services ? std::move(services) : std::make_shared<SystemServices>()),
      name_(std::move(name)),
      timers_(manual_clock) {}

Device::~Device() {
  timers_.shutdown();
  for (auto& r : resources_) r->stop();
}

Resource& Device::add_resource(const std::string& name) {
  resources_.push_back(std::make_unique<Resource>(name, this));
  return *resources_.back();
}

Resource* Device::find_resource(const std::string& name) const {
  for (const auto& r : resources_) {
    if (r->name() == name) return r.get();
  }
  return nullptr;
}

}  // namespace jb::rt
