// A resource's threads: whatever thread runs its blocks (its own, or a transport's through
// run_or_post while it is idle), they run one at a time, in the order their work was handed in,
// and never before start() or after stop().
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/resource.hpp"

namespace jb::rt {
namespace {

/// Records, for every event, the thread it ran on and whether another thread was inside any
/// Recorder of the resource at the same time (which must never happen).
class Recorder final : public Basic<Recorder> {
 public:
  EventIn EI{*this, "EI"};
  void on(const EventIn&) override {
    if (inside_->exchange(true)) overlapped_->store(true);
    threads.push_back(std::this_thread::get_id());
    if (gate) gate();
    inside_->store(false);
  }
  std::vector<std::thread::id> threads;
  std::function<void()> gate;  ///< runs inside the event (a test holds the resource there)
  std::atomic<bool>* inside_ = nullptr;
  std::atomic<bool>* overlapped_ = nullptr;
};

struct Rig {
  Resource resource{"R"};
  Recorder* recorder = nullptr;
  std::atomic<bool> inside{false}, overlapped{false};
  Rig() {
    auto b = std::make_unique<Recorder>();
    recorder = b.get();
    recorder->inside_ = &inside;
    recorder->overlapped_ = &overlapped;
    recorder->finish_wiring();
    resource.adopt(std::move(b));
  }
  EventTarget target() const { return EventTarget{recorder, 0}; }
  /// Waits (bounded) until the resource has dispatched `n` events in all.
  bool wait_dispatched(std::uint64_t n) const {
    for (int i = 0; i < 20000 && resource.dispatched() < n; ++i)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    return resource.dispatched() >= n;
  }
};

TEST(Resource, BeforeItStartsWorkFromATransportIsPostedNotRun) {
  Rig rig;
  bool ran = false;
  rig.resource.run_or_post([&] { ran = true; });
  EXPECT_FALSE(ran);  // nothing runs on another thread before on_start()
  rig.resource.run_until_idle();
  EXPECT_TRUE(ran);
}

TEST(Resource, AnIdleResourceRunsATransportsWorkOnTheTransportsThread) {
  Rig rig;
  rig.resource.start();
  // Let its thread go idle (it waits for work).
  rig.resource.post(rig.target());
  ASSERT_TRUE(rig.wait_dispatched(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto resource_thread = rig.recorder->threads.at(0);
  std::thread transport([&] {
    rig.resource.run_or_post([&] { rig.resource.enqueue(rig.target()); });
    // Run here and then, not later: the event it caused was dispatched before the call returned.
    EXPECT_EQ(rig.resource.dispatched(), 2u);
  });
  const auto transport_id = transport.get_id();
  transport.join();
  rig.resource.stop();
  ASSERT_EQ(rig.recorder->threads.size(), 2u);
  EXPECT_NE(rig.recorder->threads[0], transport_id);
  EXPECT_EQ(rig.recorder->threads[0], resource_thread);
  EXPECT_EQ(rig.recorder->threads[1], transport_id);
}

TEST(Resource, ABusyResourceTakesATransportsWorkInOrderOnItsOwnThread) {
  Rig rig;
  std::mutex m;
  std::condition_variable cv;
  bool entered = false, release = false;
  rig.recorder->gate = [&] {
    std::unique_lock lock(m);
    if (entered) return;  // only the first event waits
    entered = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
  };
  rig.resource.start();
  rig.resource.post(rig.target());  // the resource's thread is held inside this one
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(5), [&] { return entered; }));
  }
  std::vector<int> order;  // the resource thread's; read here after stop() joined it
  std::atomic<int> ran{0};
  std::thread transport([&] {
    rig.resource.post([&] {
      order.push_back(1);
      ran.fetch_add(1);
    });
    rig.resource.run_or_post([&] {  // busy: queued behind 1
      order.push_back(2);
      ran.fetch_add(1);
    });
  });
  transport.join();
  EXPECT_EQ(ran.load(), 0);  // nothing ran beside the event being dispatched
  {
    std::lock_guard lock(m);
    release = true;
  }
  cv.notify_all();
  for (int i = 0; i < 5000 && ran.load() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  rig.resource.stop();
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
}

TEST(Resource, ManyThreadsHandingInWorkRunItOneAtATimeAndInEachThreadsOrder) {
  Rig rig;
  rig.resource.start();
  constexpr int kThreads = 3, kEach = 20000;
  std::vector<std::vector<int>> seen(kThreads);  // written on whichever thread holds the resource
  std::vector<std::thread> senders;
  for (int t = 0; t < kThreads; ++t) {
    senders.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        auto work = [&, t, i] {
          seen[static_cast<std::size_t>(t)].push_back(i);
          rig.resource.enqueue(rig.target());
        };
        // Two of them as transports would, one as another resource would.
        if (t < 2)
          rig.resource.run_or_post(work);
        else
          rig.resource.post(work);
        // Now and then a pause, as between a transport's messages: the resource goes idle.
        if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    });
  }
  std::vector<std::thread::id> sender_ids;
  for (auto& s : senders) sender_ids.push_back(s.get_id());
  for (auto& s : senders) s.join();
  ASSERT_TRUE(rig.wait_dispatched(kThreads * kEach));
  rig.resource.stop();
  EXPECT_FALSE(rig.overlapped.load());
  for (int t = 0; t < kThreads; ++t) {
    const auto& v = seen[static_cast<std::size_t>(t)];
    ASSERT_EQ(v.size(), static_cast<std::size_t>(kEach)) << t;
    for (int i = 0; i < kEach; ++i) ASSERT_EQ(v[static_cast<std::size_t>(i)], i) << t;
  }
  // Some of it ran on the senders' threads (the resource was idle now and then), some on its own.
  std::size_t inline_runs = 0;
  for (const auto& id : rig.recorder->threads) {
    bool sender = false;
    for (const auto& s : sender_ids) sender = sender || s == id;
    if (sender) ++inline_runs;
  }
  EXPECT_EQ(rig.recorder->threads.size(), static_cast<std::size_t>(kThreads * kEach));
  EXPECT_GT(inline_runs, 0u);
  std::printf("%zu of %d events ran on a sender's thread\n", inline_runs, kThreads * kEach);
}

TEST(Resource, AfterItStopsNothingRunsInline) {
  Rig rig;
  rig.resource.start();
  rig.resource.stop();
  bool ran = false;
  rig.resource.run_or_post([&] { ran = true; });
  EXPECT_FALSE(ran);
}

}  // namespace
}  // namespace jb::rt
