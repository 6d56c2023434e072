// 4diac's FB_RANDOM (math): INIT seeds the generator with SEED (0: from the clock), each REQ draws
// VAL in [0, 0.32767) as FORTE computes it ((rand() % 32767) / 100000). The library's file carries
// its algorithms as C++ text for FORTE's code generator; this is that block in C++, with a
// generator of its own (std::mt19937) instead of the C library's one for the whole process.
#include <chrono>
#include <random>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

class FB_RANDOM final : public Basic<FB_RANDOM> {
 public:
  In<std::uint16_t> SEED{*this, "SEED", "0"};
  EventIn INIT{*this, "INIT", {&SEED}};
  EventIn REQ{*this, "REQ"};
  EventOut INITO{*this, "INITO"};
  Out<float> VAL{*this, "VAL"};
  EventOut CNF{*this, "CNF", {&VAL}};
  void on(const EventIn& e) override {
    if (&e == &INIT) {
      const auto clock = std::chrono::steady_clock::now().time_since_epoch().count();
      gen_.seed(*SEED != 0 ? *SEED : static_cast<std::uint32_t>(clock));
      INITO();
      return;
    }
    VAL = static_cast<float>(static_cast<double>(gen_() % 32767) / 100000.0);
    CNF();
  }

 private:
  std::mt19937 gen_;
};

}  // namespace

void register_random(TypeRegistry& r) {
  r.add<FB_RANDOM>("FB_RANDOM", "a pseudo-random REAL in [0, 0.32767) on each REQ");
}

}  // namespace jb::rt
