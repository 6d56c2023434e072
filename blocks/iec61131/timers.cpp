// IEC 61131-3's timers as 4diac's function blocks FB_TON, FB_TOF and FB_TP: evaluated on each REQ
// against the device's clock (the steady clock when running, virtual time in the harness), as
// FORTE's are (src/modules/IEC61131-3/Timers/): no timer of their own, so Q changes when a REQ
// comes after PT has passed, never between two REQs.
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

class TimerBlock : public BasicBlock {
 public:
  In<bool> IN{*this, "IN"};
  In<Time> PT{*this, "PT"};
  EventIn REQ{*this, "REQ", {&IN, &PT}};
  Out<bool> Q{*this, "Q"};
  Out<Time> ET{*this, "ET"};
  EventOut CNF{*this, "CNF", {&Q, &ET}};

 protected:
  std::int64_t now() const {
    Device* d = resource() ? resource()->device() : nullptr;
    return d ? d->timers().now().ns : 0;
  }
  std::int64_t start_ = 0;
};

/// On delay: Q once IN has been TRUE for PT (ET counts up to PT); IN FALSE resets.
class FB_TON final : public TimerBlock {
 public:
  void on(const EventIn&) override {
    if (!*IN) {
      Q = false;
      ET = Time{0};
      rising_ = false;
    } else if (!rising_) {
      rising_ = true;  // the rising edge: counting starts (ET stays 0 on this REQ)
      start_ = now();
    } else if (const std::int64_t count = now() - start_; PT->ns <= count) {
      Q = true;
      ET = *PT;
    } else {
      ET = Time{count};
    }
    CNF();
  }

 private:
  bool rising_ = false;
};

/// Off delay: Q TRUE while IN is, and for PT after it falls (not before IN was ever TRUE).
class FB_TOF final : public TimerBlock {
 public:
  void on(const EventIn&) override {
    if (*IN) {
      Q = true;
      ET = Time{0};
      falling_ = false;
      was_true_ = true;
    } else if (was_true_) {
      if (!falling_) {
        falling_ = true;
        start_ = now();
      } else if (const std::int64_t count = now() - start_; PT->ns <= count) {
        Q = false;
        ET = *PT;
      } else {
        ET = Time{count};
      }
    }
    CNF();
  }

 private:
  bool falling_ = false, was_true_ = false;
};

/// Pulse: a rising IN makes Q TRUE for PT, whatever IN does meanwhile; ET then stays at its last
/// count until IN is FALSE.
class FB_TP final : public TimerBlock {
 public:
  void on(const EventIn&) override {
    if (pulse_) {
      if (ET->ns >= PT->ns) {
        Q = false;
        pulse_ = false;
      } else {
        ET = Time{now() - start_};
      }
    } else if (*IN && ET->ns == 0) {
      Q = true;
      pulse_ = true;
      start_ = now();
    } else if (!*IN && ET->ns > 0) {
      ET = Time{0};
    }
    CNF();
  }

 private:
  bool pulse_ = false;
};

}  // namespace

void register_standard_timers(TypeRegistry& r) {
  r.add<FB_TON>("FB_TON", "on-delay timer (IEC 61131-3 TON)");
  r.add<FB_TOF>("FB_TOF", "off-delay timer (IEC 61131-3 TOF)");
  r.add<FB_TP>("FB_TP", "pulse timer (IEC 61131-3 TP)");
}

}  // namespace jb::rt
