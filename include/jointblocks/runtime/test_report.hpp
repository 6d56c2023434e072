// The outcome of FORTE-style system tests run in this process: TEST_CONDITION blocks count here,
// STEST_END asks the run to end.
#pragma once

#include <atomic>

namespace jb::rt {

struct TestReport {
  std::atomic<int> passed{0};
  std::atomic<int> failed{0};
  std::atomic<bool> end_requested{false};  ///< an STEST_END block fired
  int total() const { return passed.load() + failed.load(); }
  void reset() {
    passed = 0;
    failed = 0;
    end_requested = false;
  }
};

/// The process's report (one `jb run` is one test run).
TestReport& test_report();

}  // namespace jb::rt
