#include "jointblocks/runtime/resource.hpp"

#include <algorithm>

#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/system_services.hpp"

namespace jb::rt {

Resource::Resource(std::string name, Device* device)
    : name_(std::move(name)),
      device_(device),
      own_services_(device ? nullptr : std::make_shared<SystemServices>()) {}

SystemServices& Resource::services() const {
  return device_ ? device_->services() : *own_services_;
}

Resource::~Resource() {
  stop();
  // The blocks go first, while the inbox they may still post to is here: a block that never
  // ran (manual mode) stops its receiving threads in its destructor.
  blocks_.clear();
}

void Resource::adopt(std::unique_ptr<Block> block) {
  block->set_resource(this);
  blocks_.push_back(std::move(block));
}

void Resource::post(std::function<void()> action) {
  {
    std::lock_guard lock(inbox_mutex_);
    inbox_.push_back(std::move(action));
    inbox_pending_.store(true, std::memory_order_release);
  }
  inbox_cv_.notify_one();
}

void Resource::post(const EventTarget& t) {
  // The target only (two words: std::function's own storage, no allocation); its block is
  // this resource's.
  post([t] { t.block->resource()->enqueue(t); });
}

std::size_t Resource::drain_inbox() {
  if (!inbox_pending_.load(std::memory_order_acquire)) return 0;
  {
    // The two halves swap: both keep their capacity, so a steady stream of posts allocates
    // nothing once they have grown to it.
    std::lock_guard lock(inbox_mutex_);
    draining_.swap(inbox_);
    inbox_pending_.store(false, std::memory_order_relaxed);
  }
  // One action at a time, each followed by what it caused: a mirrored value posted before an
  // event must be the value that event samples, not one posted after it.
  std::size_t work = 0;
  for (auto& a : draining_) {
    a();
    work += 1 + dispatch_queue(SIZE_MAX);
  }
  draining_.clear();
  return work;
}

std::size_t Resource::dispatch_queue(std::size_t max_events) {
  std::size_t n = 0;
  if (observer_ != nullptr) {
    EventTarget t;
    while (n < max_events && queue_.pop(t)) {
      observer_->dispatched(*this, t);
      t.block->receive_event_hooked(t.event, [&] { observer_->sampled(*this, t); });
      ++n;
    }
  } else {
    // The hot loop: no observer check, the target kept in registers.
    while (n < max_events && !queue_.empty()) {
      const EventTarget t = queue_.pop_front();
      t.block->receive_event(t.event);
      ++n;
    }
  }
  dispatched_.fetch_add(n, std::memory_order_release);
  return n;
}

std::size_t Resource::dispatch_some(std::size_t max_events) {
  std::size_t n = 0;
  while (n < max_events && !queue_.empty()) {
    // In slices, letting events from other threads in between and honouring stop().
    n += dispatch_queue(std::min<std::size_t>(kBurstSlice, max_events - n));
    if (!queue_.empty()) end_burst();  // a long burst: what it sent so far goes now
    if (stop_requested_.load(std::memory_order_relaxed)) break;
    drain_inbox();
  }
  return n;
}

bool Resource::try_hold_here() {
  if (stop_requested_.load(std::memory_order_relaxed) || !try_hold()) return false;
  drain_inbox();  // what was posted before comes first
  return true;
}

void Resource::release_hold() {
  bool wake = false;
  {
    std::lock_guard lock(inbox_mutex_);
    // Events left (the inline budget ran out) go on on the resource's thread.
    if (!queue_.empty()) handed_over_ = true;
    busy_.store(false, std::memory_order_release);
    wake = handed_over_ || !inbox_.empty() || stop_requested_.load();
  }
  if (wake) inbox_cv_.notify_one();
}

void Resource::start_manual() {
  for (auto& b : blocks_) b->on_start();
}

std::size_t Resource::run_until_idle(std::size_t max_events) {
  std::size_t total = 0;
  do {
    // What the inbox caused counts too: a caller that runs several resources until all are idle
    // must see that this one worked (and may have posted to another).
    total += drain_inbox();
    total += dispatch_some(max_events - total);
  } while (total < max_events && (!queue_.empty() || inbox_pending_.load()));
  end_burst();
  return total;
}

void Resource::start(std::vector<EventTarget> initial) {
  if (running_.exchange(true)) return;
  stop_requested_.store(false);
  thread_ = std::thread(
      [this, initial = std::move(initial)]() mutable { thread_main(std::move(initial)); });
}

void Resource::thread_main(std::vector<EventTarget> initial) {
  for (auto& b : blocks_) b->on_start();
  for (const auto& t : initial) enqueue(t);
  while (!stop_requested_.load(std::memory_order_relaxed)) {
    drain_inbox();
    dispatch_some(SIZE_MAX);
    if (stop_requested_.load(std::memory_order_relaxed)) break;
    if (queue_.empty()) {
      end_burst();
      std::unique_lock lock(inbox_mutex_);
      if (!inbox_.empty() || stop_requested_.load()) continue;
      // Idle: a transport thread may now run this resource's work itself (run_or_post). Wake
      // up for work it could not take (posted while it held the resource, or left over), or
      // to stop; and take the resource back before touching a block.
      busy_.store(false, std::memory_order_release);
      for (;;) {
        inbox_cv_.wait(lock, [&] {
          return (handed_over_ || !inbox_.empty() || stop_requested_.load()) &&
                 !busy_.load(std::memory_order_acquire);
        });
        if (try_hold()) break;
      }
      handed_over_ = false;
    }
  }
  // Held for good from here: nothing runs inline any more.
  // Shutdown: what is still queued is dropped (and counted); then every block hears on_stop()
  // (E_RESTART emits STOP) and what that causes is dispatched, bounded, so shutdown logic runs.
  dropped_at_stop_ = queue_.size();
  queue_.clear();
  for (auto& b : blocks_) b->on_stop();
  stop_requested_.store(false);
  dispatch_some(kShutdownEvents);
  end_burst();
  queue_.clear();
}

void Resource::stop() {
  if (!running_.load()) return;
  {
    std::lock_guard lock(inbox_mutex_);
    stop_requested_.store(true);
  }
  inbox_cv_.notify_one();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
  running_.store(false);
}

}  // namespace jb::rt
