// A resource: one event-dispatch thread with a FIFO queue, run to completion, deterministic.
// Events emitted inside the resource go to its own queue (no lock, no allocation); events from
// other threads (another resource, a timer, the network) arrive through a locked inbox.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/event_queue.hpp"

namespace jb::rt {

class Device;
class SystemServices;

/// Observes dispatch (`jb run --trace`); called on the resource thread.
class DispatchObserver {
 public:
  virtual ~DispatchObserver() = default;
  /// An event is taken from the queue, before its block samples its inputs.
  virtual void dispatched(const Resource& r, const EventTarget& t) = 0;
  /// The block has sampled its WITH'd inputs and is about to run (a forced input is written
  /// here: monitoring).
  virtual void sampled(const Resource& /*r*/, const EventTarget& /*t*/) {}
};

/// Holds what a burst of dispatch produced until the burst ends: a batch of messages to another
/// process, sent as one (RemoteLinks). Called on the thread that holds the resource.
class BurstListener {
 public:
  virtual ~BurstListener() = default;
  virtual void burst_ended() = 0;
};

class Resource {
 public:
  explicit Resource(std::string name, Device* device = nullptr);
  ~Resource();
  Resource(const Resource&) = delete;
  Resource& operator=(const Resource&) = delete;

  const std::string& name() const { return name_; }
  Device* device() const { return device_; }
  /// Its system's services (its device's; a resource made alone has its own).
  SystemServices& services() const;

  /// Same-thread enqueue (an emitting block of this resource): the hot path.
  void enqueue(const EventTarget& t) { queue_.push(t); }
  /// From any thread: `action` runs on this resource's thread, then its events are dispatched.
  /// (Used for events from other resources, timers and transports.)
  void post(std::function<void()> action);
  void post(const EventTarget& t);
  /// From a transport's receiving thread: when the resource is idle (its thread asleep, waiting
  /// for work), runs `action` and what it causes here and now, on the calling thread; else posts
  /// it. Either way after everything posted before it. A message between processes then costs
  /// one thread wake-up (the transport's), not two. The blocks of a resource still run on one
  /// thread at a time: whichever holds the resource (see `busy_`).
  template <class Action>
  void run_or_post(Action&& action);
  /// run_or_post in two halves, for several actions in one hold (a transport message carrying
  /// several links' messages is one burst here, as it was one at the sender): true if the
  /// calling thread now holds the resource (what was posted before has run); then run actions
  /// with run_held() and give it back with end_hold().
  bool try_hold_here();
  template <class Action>
  void run_held(Action&& action) {
    action();
    dispatch_queue(kInlineEvents);
  }
  void end_hold() {
    end_burst();
    release_hold();
  }

  /// Blocks owned by this resource, in creation order (the loader adds them).
  void adopt(std::unique_ptr<Block> block);
  /// A channel read by this resource's blocks that mirrors one written on another thread.
  void adopt_channel(std::unique_ptr<DataChannel> channel) {
    channels_.push_back(std::move(channel));
  }
  /// `l` hears the end of every burst: whenever this resource has dispatched what it had (and
  /// every kBurstSlice events of a longer one). Add before start().
  void add_burst_listener(BurstListener* l) { burst_listeners_.push_back(l); }
  static constexpr std::size_t kBurstSlice = 256;
  /// The sink other resources' blocks use to send events here (posts them to the inbox).
  ConnectionSink* inbox_sink() { return &inbox_sink_; }
  const std::vector<std::unique_ptr<Block>>& blocks() const { return blocks_; }

  /// Starts the dispatch thread: on_start() of every block, then `initial` events (e.g. the
  /// START block's COLD), then whatever they cause.
  void start(std::vector<EventTarget> initial = {});
  /// Stops the thread after the event being dispatched; events still queued are dropped and
  /// counted in dropped_at_stop(). Then on_stop() of every block runs on the resource thread and
  /// up to kShutdownEvents events it causes (E_RESTART.STOP and its consequences) are dispatched.
  void stop();
  static constexpr std::size_t kShutdownEvents = 10000;
  bool running() const { return running_.load(); }

  /// Without a thread (tests, the harness): dispatches until the queue and the inbox are empty
  /// or `max_events` were dispatched. Returns the number dispatched.
  std::size_t run_until_idle(std::size_t max_events = SIZE_MAX);
  /// Manual mode: on_start() of every block (the thread does this itself).
  void start_manual();

  /// Acquire: what the counted events did is visible to the thread that sees the count.
  std::uint64_t dispatched() const { return dispatched_.load(std::memory_order_acquire); }
  /// The control cycle this resource is in (0: none): set by the block that starts a cycle
  /// (SIM_CONTROL) and by messages of a later cycle from other processes; carried by every
  /// message it sends. Read and written on the resource's thread only.
  std::uint64_t cycle() const { return cycle_; }
  void set_cycle(std::uint64_t k) { cycle_ = k; }
  std::size_t dropped_at_stop() const { return dropped_at_stop_; }
  std::size_t queue_growths() const { return queue_.growths(); }
  /// On this resource's thread (or before it starts): every event then passes `o` (null: none;
  /// the dispatch loop without an observer checks nothing per event).
  void set_observer(DispatchObserver* o) { observer_ = o; }

 private:
  friend class Block;  // Block::emit pushes into queue_ directly: the hot path
  void thread_main(std::vector<EventTarget> initial);
  std::size_t drain_inbox();  ///< actions run plus the events they caused
  std::size_t dispatch_some(std::size_t max_events);
  std::size_t dispatch_queue(std::size_t max_events);
  void end_burst() {
    for (BurstListener* l : burst_listeners_) l->burst_ended();
  }
  /// Takes the resource from its idle thread (false: someone holds it).
  bool try_hold() { return !busy_.exchange(true, std::memory_order_acquire); }
  /// Gives it back after a run on another thread, waking the resource's thread if work came in
  /// meanwhile or is left.
  void release_hold();
  static constexpr std::size_t kInlineEvents = 4096;  ///< then the resource's thread goes on

  class InboxSink : public ConnectionSink {
   public:
    explicit InboxSink(Resource& r) : r_(r) {}
    void deliver(const EventTarget& t) override { r_.post(t); }

   private:
    Resource& r_;
  };

  std::string name_;
  Device* device_;
  std::shared_ptr<SystemServices> own_services_;  ///< without a device only
  EventQueue queue_;
  InboxSink inbox_sink_{*this};
  std::vector<std::unique_ptr<DataChannel>> channels_;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<BurstListener*> burst_listeners_;
  std::mutex inbox_mutex_;
  std::condition_variable inbox_cv_;
  std::vector<std::function<void()>> inbox_;
  std::vector<std::function<void()>> draining_;  ///< the inbox's other half: swapped, kept sized
  std::atomic<bool> inbox_pending_{false};
  /// Held by whichever thread runs the blocks: the resource's own thread while it works, a
  /// transport thread during run_or_post. Held from construction until the thread waits for
  /// the first time, and for good once it has ended: nothing runs inline before start() or
  /// after stop(). Released only under inbox_mutex_ (so the waiting thread misses no release).
  std::atomic<bool> busy_{true};
  bool handed_over_ = false;  ///< under inbox_mutex_: events left in queue_ by an inline run
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> dispatched_{0};
  std::size_t dropped_at_stop_ = 0;
  DispatchObserver* observer_ = nullptr;
  std::uint64_t cycle_ = 0;
  std::thread thread_;
};

template <class Action>
void Resource::run_or_post(Action&& action) {
  if (!try_hold_here()) {
    post(std::function<void()>(std::forward<Action>(action)));
    return;
  }
  run_held(std::forward<Action>(action));
  end_hold();
}

// Emitting is on the hot path: inline, here where Resource is complete.
inline void Block::emit(int event) {
  const OutWiring& w = out_hot_[event];
  if (w.single) [[likely]] {
    resource_->queue_.push(w.local[0]);
    return;
  }
  if (w.general) [[unlikely]] {
    emit_with_data_or_remote(w);  // out of line: the path within the resource makes no call
    return;
  }
  for (std::uint32_t k = 0; k < w.publish_count; ++k) w.publishes[k].copy.run();
  EventQueue& q = resource_->queue_;
  if (w.local_count == 1) [[likely]] {
    q.push(w.local[0]);
    return;
  }
  for (std::uint32_t k = 0; k < w.local_count; ++k) q.push(w.local[k]);
}

}  // namespace jb::rt
