// IEC 61499-1 Annex A timed and lifecycle blocks: E_DELAY, E_CYCLE, E_RESTART. The timers are the
// device's TimerService: real time when running, virtual time in the harness.
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

/// Shared timer plumbing: one pending timer whose expiry arrives as internal event 0.
class TimedBlock : public BasicBlock {
 protected:
  TimerService* timers() const {
    return resource() && resource()->device() ? &resource()->device()->timers() : nullptr;
  }
  void arm(Time at) {
    if (TimerService* t = timers()) {
      pending_ = t->schedule_at(at, resource(), EventTarget{this, internal_event_base()});
      active_ = true;
      deadline_ = at;
    }
  }
  void disarm() {
    if (active_) {
      if (TimerService* t = timers()) t->cancel(pending_);
    }
    active_ = false;
  }
  void on_stop() override { disarm(); }

  bool active_ = false;
  Time deadline_{};
  TimerService::Handle pending_ = 0;
};

/// A DT of zero or less is FORTE's one timer tick, 1 ms at its default 1000 ticks a second
/// (src/arch/timerha.cpp corrects a null interval to one tick): never a timer that fires at once,
/// or one that floods the queue.
Time effective(Time dt) {
  return dt.ns > 0 ? dt : Time{1'000'000};
}

/// The ports of E_DELAY and E_RDELAY, and EO once when the timer runs out.
class OneShot : public TimedBlock {
 public:
  In<Time> DT{*this, "DT"};
  EventIn START{*this, "START", {&DT}};
  EventIn STOP{*this, "STOP"};
  EventOut EO{*this, "EO"};
  void on_internal(int) override {
    // Cancelled after it was posted, or (E_RDELAY) posted for a deadline a START has moved.
    if (!active_ || (timers() && timers()->now().ns < deadline_.ns)) return;
    active_ = false;
    EO();
  }

 protected:
  void arm_for_dt() {
    if (timers()) arm(Time{timers()->now().ns + effective(*DT).ns});
  }
};

/// EO once, DT after START; a START while pending is ignored; STOP cancels.
class E_DELAY final : public OneShot {
 public:
  void on(const EventIn& e) override {
    if (&e != &START)
      disarm();
    else if (!active_)
      arm_for_dt();
  }
};

/// E_DELAY that starts again: a START while pending cancels it and waits DT from now (FORTE's
/// E_RDELAY).
class E_RDELAY final : public OneShot {
 public:
  void on(const EventIn& e) override {
    disarm();
    if (&e == &START) arm_for_dt();
  }
};

/// EO every DT after START until STOP; periods are counted from the first deadline, no drift.
class E_CYCLE final : public TimedBlock {
 public:
  In<Time> DT{*this, "DT"};
  EventIn START{*this, "START", {&DT}};
  EventIn STOP{*this, "STOP"};
  EventOut EO{*this, "EO"};
  void on(const EventIn& e) override {
    if (&e == &START) {
      if (!active_ && timers()) {
        period_ = effective(*DT);
        arm(Time{timers()->now().ns + period_.ns});
      }
    } else {
      disarm();
    }
  }
  void on_internal(int) override {
    if (!active_) return;
    arm(Time{deadline_.ns + period_.ns});
    EO();
  }

 private:
  Time period_{};
};

/// COLD when its resource starts, STOP when it stops (WARM is never emitted: no warm restart).
class E_RESTART final : public BasicBlock {
 public:
  EventOut COLD{*this, "COLD"};
  EventOut WARM{*this, "WARM"};
  EventOut STOP{*this, "STOP"};
  void on(const EventIn&) override {}
  void on_start() override { COLD(); }
  void on_stop() override { STOP(); }
};

}  // namespace

void register_event_timing_blocks(TypeRegistry& r) {
  r.add<E_DELAY>("E_DELAY", "delayed propagation of an event");
  r.add<E_RDELAY>("E_RDELAY", "delayed propagation of an event, restarted by each START");
  r.add<E_CYCLE>("E_CYCLE", "periodic event");
  r.add<E_RESTART>("E_RESTART", "events at the start (COLD) and stop (STOP) of its resource");
}

}  // namespace jb::rt
