// IEC 61499-1 Annex A event blocks that route events: E_SPLIT, E_MERGE, E_REND, E_PERMIT,
// E_SWITCH, E_SELECT, and FORTE's generic E_DEMUX_n and E_MUX_n. Interfaces (port names, WITH) as
// in the 4diac type library.
#include <memory>
#include <span>
#include <vector>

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

/// FORTE's generic E_DEMUX_n: EI with K sends EO(K+1) (EO1 for K = 0); a K past the outputs
/// sends nothing, as FORTE.
class E_DEMUX_N final : public BasicBlock {
 public:
  explicit E_DEMUX_N(int n) {
    for (int k = 1; k <= n; ++k)
      eo_.push_back(std::make_unique<EventOut>(*this, "EO" + std::to_string(k)));
  }
  In<std::uint16_t> K{*this, "K"};
  EventIn EI{*this, "EI", {&K}};
  void on(const EventIn&) override {
    if (*K < eo_.size()) (*eo_[*K])();
  }

 private:
  std::vector<std::unique_ptr<EventOut>> eo_;
};

/// FORTE's generic E_MUX_n: EIk sends EO with K = k - 1.
class E_MUX_N final : public BasicBlock {
 public:
  explicit E_MUX_N(int n) {
    for (int k = 1; k <= n; ++k)
      ei_.push_back(std::make_unique<EventIn>(*this, "EI" + std::to_string(k)));
  }
  Out<std::uint16_t> K{*this, "K"};
  EventOut EO{*this, "EO", {&K}};
  void on(const EventIn& e) override {
    for (std::size_t k = 0; k < ei_.size(); ++k)
      if (&e == ei_[k].get()) K = static_cast<std::uint16_t>(k);
    EO();
  }

 private:
  std::vector<std::unique_ptr<EventIn>> ei_;
};

}  // namespace

void register_event_routing_blocks(TypeRegistry& r) {
  r.add_generic(
      "E_DEMUX", 1,
      [](std::span<const int> n) -> std::unique_ptr<Block> {
        return std::make_unique<E_DEMUX_N>(n[0]);
      },
      "EI to EO(K+1): EO1 for K = 0 (FORTE's generic E_DEMUX)");
  r.add_generic(
      "E_MUX", 1,
      [](std::span<const int> n) -> std::unique_ptr<Block> {
        return std::make_unique<E_MUX_N>(n[0]);
      },
      "EIk to EO with K = k - 1 (FORTE's generic E_MUX)");
  r.add<E_SPLIT>("E_SPLIT", "splits one event into two, EO1 first");
  r.add<E_MERGE>("E_MERGE", "merges two events into one");
  r.add<E_REND>("E_REND", "rendezvous of EI1 and EI2, reset by R");
  r.add<E_PERMIT>("E_PERMIT", "passes EI when PERMIT is TRUE");
  r.add<E_SWITCH>("E_SWITCH", "EI to EO0 (G = FALSE) or EO1 (G = TRUE)");
  r.add<E_SELECT>("E_SELECT", "EI0 (G = FALSE) or EI1 (G = TRUE) to EO");
}

}  // namespace jb::rt
