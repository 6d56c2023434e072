// The blocks of 4diac's system tests (SystemTests/utils): TEST_CONDITION, STEST_END and
// E_STOPWATCH. TEST_CONDITION prints FORTE's log line for each check.
#include <cstdio>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {

namespace {

/// The report of the block's own system.
TestReport& report_of(const Block& b) {
  return b.resource()->services().test_report();
}

class TEST_CONDITION final : public Basic<TEST_CONDITION> {
 public:
  In<bool> check{*this, "check"};
  EventIn REQ{*this, "REQ", {&check}};
  EventOut CNF{*this, "CNF"};
  void on(const EventIn&) override {
    // A test block reports to the person running the tests: this line is its purpose.
    report_of(*this).record(name(), *check);
    if (*check) {
      report_of(*this).passed.fetch_add(1);
      std::printf("[TEST_CONDITION_PASSED] %s passed\n", name().c_str());
    } else {
      report_of(*this).failed.fetch_add(1);
      std::printf("[TEST_CONDITION_FAILED] %s failed\n", name().c_str());
    }
    std::fflush(stdout);
    CNF();
  }
};

/// Ends the test run (FORTE: stops the runtime).
class STEST_END final : public Basic<STEST_END> {
 public:
  EventIn REQ{*this, "REQ"};
  void on(const EventIn&) override {
    if (!fired_) report_of(*this).end_fired();
    fired_ = true;
  }

 private:
  bool fired_ = false;
};

/// TD = the time from START to STOP, on the device's clock.
class E_STOPWATCH final : public Basic<E_STOPWATCH> {
 public:
  EventIn START{*this, "START"};
  EventIn STOP{*this, "STOP"};
  Out<Time> TD{*this, "TD"};
  EventOut EO{*this, "EO", {&TD}};
  void on(const EventIn& e) override {
    const Time now = clock_now();
    if (&e == &START) {
      started_ = now;
    } else {
      TD = Time{now.ns - started_.ns};
      EO();
    }
  }

 private:
  Time clock_now() const {
    return resource() && resource()->device() ? resource()->device()->timers().now() : Time{};
  }
  Time started_{};
};

}  // namespace

void register_system_test_blocks(TypeRegistry& r) {
  r.add<TEST_CONDITION>("TEST_CONDITION", "a system-test check: prints passed or failed on REQ");
  r.add<STEST_END>("STEST_END", "ends a system-test run");
  r.add<E_STOPWATCH>("E_STOPWATCH", "time between START and STOP");
}

}  // namespace jb::rt
