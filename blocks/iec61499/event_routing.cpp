// IEC 61499-1 Annex A event blocks that route events: E_SPLIT, E_MERGE, E_REND, E_PERMIT,
// E_SWITCH, E_SELECT. Interfaces (port names, WITH) as in the 4diac type library.
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

class E_SPLIT final : public Basic<E_SPLIT> {
 public:
  EventIn EI{*this, "EI"};
  EventOut EO1{*this, "EO1"};
  EventOut EO2{*this, "EO2"};
  void on(const EventIn&) override {
    EO1();
    EO2();
  }
};

class E_MERGE final : public Basic<E_MERGE> {
 public:
  EventIn EI1{*this, "EI1"};
  EventIn EI2{*this, "EI2"};
  EventOut EO{*this, "EO"};
  void on(const EventIn&) override { EO(); }
};

/// Rendezvous: EO once both EI1 and EI2 have arrived; R forgets them.
class E_REND final : public Basic<E_REND> {
 public:
  EventIn EI1{*this, "EI1"};
  EventIn EI2{*this, "EI2"};
  EventIn R{*this, "R"};
  EventOut EO{*this, "EO"};
  void on(const EventIn& e) override {
    if (&e == &R) {
      got1_ = got2_ = false;
      return;
    }
    (&e == &EI1 ? got1_ : got2_) = true;
    if (got1_ && got2_) {
      got1_ = got2_ = false;
      EO();
    }
  }

 private:
  bool got1_ = false;
  bool got2_ = false;
};

class E_PERMIT final : public Basic<E_PERMIT> {
 public:
  In<bool> PERMIT{*this, "PERMIT"};
  EventIn EI{*this, "EI", {&PERMIT}};
  EventOut EO{*this, "EO"};
  void on(const EventIn&) override {
    if (*PERMIT) EO();
  }
};

class E_SWITCH final : public Basic<E_SWITCH> {
 public:
  In<bool> G{*this, "G"};
  EventIn EI{*this, "EI", {&G}};
  EventOut EO0{*this, "EO0"};
  EventOut EO1{*this, "EO1"};
  void on(const EventIn&) override { *G ? EO1() : EO0(); }
};

class E_SELECT final : public Basic<E_SELECT> {
 public:
  In<bool> G{*this, "G"};
  EventIn EI0{*this, "EI0", {&G}};
  EventIn EI1{*this, "EI1", {&G}};
  EventOut EO{*this, "EO"};
  void on(const EventIn& e) override {
    if ((&e == &EI0 && !*G) || (&e == &EI1 && *G)) EO();
  }
};

}  // namespace

void register_event_routing_blocks(TypeRegistry& r) {
  r.add<E_SPLIT>("E_SPLIT", "splits one event into two, EO1 first");
  r.add<E_MERGE>("E_MERGE", "merges two events into one");
  r.add<E_REND>("E_REND", "rendezvous of EI1 and EI2, reset by R");
  r.add<E_PERMIT>("E_PERMIT", "passes EI when PERMIT is TRUE");
  r.add<E_SWITCH>("E_SWITCH", "EI to EO0 (G = FALSE) or EO1 (G = TRUE)");
  r.add<E_SELECT>("E_SELECT", "EI0 (G = FALSE) or EI1 (G = TRUE) to EO");
}

}  // namespace jb::rt
