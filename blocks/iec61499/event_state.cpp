// IEC 61499-1 Annex A event blocks with state: E_SR, E_RS, E_D_FF, E_R_TRIG, E_F_TRIG, E_CTU.
#include <limits>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

/// The reaction both bistables share: Q takes the new state; EO only when it changes.
void bistable_step(bool set, Out<bool>& Q, const EventOut& EO) {
  if (set != *Q) {
    Q = set;
    EO();
  }
}

/// Set-dominant bistable: EO with Q whenever Q changes.
class E_SR final : public Basic<E_SR> {
 public:
  EventIn S{*this, "S"};
  EventIn R{*this, "R"};
  Out<bool> Q{*this, "Q"};
  EventOut EO{*this, "EO", {&Q}};
  void on(const EventIn& e) override { bistable_step(&e == &S, Q, EO); }
};

/// Reset-dominant bistable (its ports in the other order; events arrive one at a time, so it
/// reacts as E_SR).
class E_RS final : public Basic<E_RS> {
 public:
  EventIn R{*this, "R"};
  EventIn S{*this, "S"};
  Out<bool> Q{*this, "Q"};
  EventOut EO{*this, "EO", {&Q}};
  void on(const EventIn& e) override { bistable_step(&e == &S, Q, EO); }
};

/// D flip-flop: on CLK, Q takes D; EO when Q changes.
class E_D_FF final : public Basic<E_D_FF> {
 public:
  In<bool> D{*this, "D"};
  EventIn CLK{*this, "CLK", {&D}};
  Out<bool> Q{*this, "Q"};
  EventOut EO{*this, "EO", {&Q}};
  void on(const EventIn&) override {
    if (*D != *Q) {
      Q = *D;
      EO();
    }
  }
};

class E_R_TRIG final : public Basic<E_R_TRIG> {
 public:
  In<bool> QI{*this, "QI"};
  EventIn EI{*this, "EI", {&QI}};
  EventOut EO{*this, "EO"};
  void on(const EventIn&) override {
    const bool rising = *QI && !last_;
    last_ = *QI;
    if (rising) EO();
  }

 private:
  bool last_ = false;
};

class E_F_TRIG final : public Basic<E_F_TRIG> {
 public:
  In<bool> QI{*this, "QI"};
  EventIn EI{*this, "EI", {&QI}};
  EventOut EO{*this, "EO"};
  void on(const EventIn&) override {
    const bool falling = !*QI && last_;
    last_ = *QI;
    if (falling) EO();
  }

 private:
  bool last_ = false;
};

/// Up counter: CU counts up to 65535 (no wrap), Q = CV >= PV; R resets.
class E_CTU final : public Basic<E_CTU> {
 public:
  In<std::uint16_t> PV{*this, "PV"};
  EventIn CU{*this, "CU", {&PV}};
  EventIn R{*this, "R"};
  Out<bool> Q{*this, "Q"};
  Out<std::uint16_t> CV{*this, "CV"};
  EventOut CUO{*this, "CUO", {&Q, &CV}};
  EventOut RO{*this, "RO", {&Q, &CV}};
  void on(const EventIn& e) override {
    if (&e == &CU) {
      if (*CV < std::numeric_limits<std::uint16_t>::max()) {
        CV = static_cast<std::uint16_t>(*CV + 1);
        Q = *CV >= *PV;
        CUO();
      }
    } else {
      CV = 0;
      Q = false;
      RO();
    }
  }
};

}  // namespace

void register_event_state_blocks(TypeRegistry& r) {
  r.add<E_SR>("E_SR", "event-driven set-dominant bistable");
  r.add<E_RS>("E_RS", "event-driven reset-dominant bistable");
  r.add<E_D_FF>("E_D_FF", "event-driven D flip-flop");
  r.add<E_R_TRIG>("E_R_TRIG", "event on a rising edge of QI");
  r.add<E_F_TRIG>("E_F_TRIG", "event on a falling edge of QI");
  r.add<E_CTU>("E_CTU", "event-driven up counter");
}

}  // namespace jb::rt
