// What the 4diac IDE watches and forces in a running resource (`jb serve`): the count of each
// watched event input and output, and the inputs forced to a value. It is the resource's
// DispatchObserver for the inputs, attached only while it has one to count or force: a resource
// without dispatches as it would without it, with no check per event. A watched event output
// gets a counting sink of its own (Block::attach_emission_sink): only that output's emissions pay
// for it. Everything here runs on the resource's thread (the device posts its changes and reads
// there); nothing on the event path allocates.
#pragma once

#include <cstdint>
#include <memory>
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
  /// Counts the emissions of event output `event` of `b` from now (again: no change). The
  /// monitor must outlive `b`'s wiring (the resource's system goes first).
  void count_output(rt::Block* b, std::uint32_t event);
  void stop_counting_output(rt::Block* b, std::uint32_t event);
  std::uint32_t counted_output(const rt::Block* b, std::uint32_t event) const;
  /// Input `input` of `b` holds `value` whatever its connection brings, until released.
  void force(rt::Block* b, int input, rt::Value value);
  void release(const rt::Block* b, int input);
  bool forced(const rt::Block* b, int input) const;
  /// Output `output` of `b` holds `value` whatever the block writes: written now, and again
  /// after each emission that publishes it (a sink on each such event output), before anything
  /// samples it. False, and nothing changed, if its value is carried to another resource (a
  /// mirror would take the block's value first). A resource of `jb serve` has no link to another
  /// process, whose sink would read the value before this one writes it.
  bool force_output(rt::Block* b, int output, rt::Value value);
  void release_output(rt::Block* b, int output);
  bool forced_output(const rt::Block* b, int output) const;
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
  /// A watched event output's counter, told of each emission.
  struct Emissions final : rt::ConnectionSink {
    Emissions(rt::Block* b, std::uint32_t e) : block(b), event(e) {}
    void deliver(const rt::EventTarget&) override { ++n; }
    rt::Block* block;
    std::uint32_t event;
    std::uint32_t n = 0;
  };
  /// A forced output, written again after each emission that publishes it.
  struct OutputForce final : rt::ConnectionSink {
    OutputForce(rt::Block* b, int o, rt::Value v) : block(b), output(o), value(std::move(v)) {}
    void deliver(const rt::EventTarget&) override { apply(); }
    void apply();
    rt::Block* block;
    int output;
    rt::Value value;
    std::vector<int> events;  ///< the event outputs it rides on
  };
  std::vector<Count> counts_;
  std::vector<std::unique_ptr<Emissions>> emissions_;  ///< addresses the blocks keep
  std::vector<Force> forces_;
  std::vector<std::unique_ptr<OutputForce>> output_forces_;
};

}  // namespace jb::management
