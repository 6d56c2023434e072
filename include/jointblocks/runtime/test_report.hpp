// The outcome of FORTE-style system tests run by one system (System::test_report()):
// TEST_CONDITION blocks count here, STEST_END asks the run to end.
#pragma once

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <string>

namespace jb::rt {

struct TestReport {
  std::atomic<int> passed{0};
  std::atomic<int> failed{0};
  /// The run ends when every STEST_END block of the system has fired (FORTE's system tests put
  /// one at the end of each independent test; an application may run several in parallel).
  std::atomic<bool> end_requested{false};
  std::atomic<int> ends_expected{0};  ///< STEST_END blocks loaded (System::load counts them)
  std::atomic<int> ends_fired{0};
  void end_fired() {
    const int fired = ends_fired.fetch_add(1) + 1;
    if (fired >= std::max(1, ends_expected.load())) end_requested.store(true);
  }
  int total() const { return passed.load() + failed.load(); }
  /// Per TEST_CONDITION instance: false if it ever failed (a test may check more than once).
  void record(const std::string& instance, bool ok) {
    std::lock_guard lock(mutex);
    auto [it, fresh] = outcomes.emplace(instance, ok);
    if (!fresh) it->second = it->second && ok;
  }
  std::map<std::string, bool> snapshot() {
    std::lock_guard lock(mutex);
    return outcomes;
  }
  std::mutex mutex;
  std::map<std::string, bool> outcomes;
  void reset() {
    passed = 0;
    failed = 0;
    end_requested = false;
    ends_expected = 0;
    ends_fired = 0;
    std::lock_guard lock(mutex);
    outcomes.clear();
  }
};

}  // namespace jb::rt
