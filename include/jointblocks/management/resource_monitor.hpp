// What the 4diac IDE watches and forces in a running resource (`jb serve`): the count of each
// watched event input and the inputs forced to a value. It is the resource's DispatchObserver,
// attached only while it has something to do: a resource without watched events or forced
// inputs dispatches as it would without it, with no check per event. Everything here runs on
// the resource's thread (the device posts its changes and reads there); nothing on the event
// path allocates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::management {

class ResourceMonitor final : public rt::DispatchObserver {
 public:
  void dispatched(const rt::Resource& r, const rt::EventTarget& t) override;
  void sampled(const rt::Resource& r, const rt::EventTarget& t) override;

  /// Counts event input `event` of `b` from now (again: no change).
  void count(const rt::Block* b, std::uint32_t event);
  void stop_counting(const rt::Block* b, std::uint32_t event);
  /// Its count (0 if not counted).
  std::uint32_t counted(const rt::Block* b, std::uint32_t event) const;
  /// Input `input` of `b` holds `value` whatever its connection brings, until released.
  void force(rt::Block* b, int input, rt::Value value);
  void release(const rt::Block* b, int input);
  bool forced(const rt::Block* b, int input) const;
  /// Whether it has anything to do (else the resource needs no observer).
  bool busy() const { return !counts_.empty() || !forces_.empty(); }

 private:
  struct Count {
    const rt::Block* block;
    std::uint32_t event;
    std::uint32_t n;
  };
  struct Force {
    rt::Block* block;
    int input;
    rt::Value value;
  };
  std::vector<Count> counts_;
  std::vector<Force> forces_;
};

}  // namespace jb::management
