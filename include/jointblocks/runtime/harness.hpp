// Testing one block in isolation, with no thread: set its data inputs, fire an event input, and
// get back the events it emitted with the data each published. Timed blocks run on a virtual
// clock moved by advance().
//
//   auto h = BlockHarness::create("E_CTU");
//   h->set("PV", "2");
//   auto out = h->fire("CU");      // out[0].event == "CUO", out[0].data["CV"] == UINT 1
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {

struct EmittedEvent {
  std::string event;
  std::map<std::string, Value> data;  ///< the outputs published with it
  const Value& operator[](const std::string& output) const { return data.at(output); }
};

class BlockHarness {
 public:
  static Result<std::unique_ptr<BlockHarness>> create(const std::string& type,
                                                      const TypeRegistry& registry);
  explicit BlockHarness(std::unique_ptr<Block> block);
  ~BlockHarness();

  Block& block() { return *block_; }
  /// The services of the block's one-device system (register a drive here before INIT).
  SystemServices& services() { return device_.services(); }
  /// Sets a data input's connection value (it is sampled when a WITH'd event arrives, as in a
  /// network). Throws std::invalid_argument naming the port for an unknown port or bad literal.
  void set(std::string_view input, std::string_view literal);
  void set(std::string_view input, const Value& value);
  template <class T>
  void set_value(std::string_view input, const T& v) {
    set(input, Value::of(v));
  }
  /// Fires an event input and runs to completion; returns what the block emitted, in order.
  std::vector<EmittedEvent> fire(std::string_view event_input);
  /// Moves the virtual clock and returns what the block emitted meanwhile (timers).
  std::vector<EmittedEvent> advance(Time dt);
  /// The block's current value of a data output (its own storage, published or not).
  Value output(std::string_view name) const;
  /// The value a data input holds now (what it sampled last).
  Value input(std::string_view name) const;

 private:
  class Probe;
  std::vector<EmittedEvent> collect();
  /// Before the first event: generic ports nothing set take their types (the block's
  /// finish_typing(), as a network's loader calls it), and every output gets its channel.
  void finish_typing();

  Device device_;
  Resource* resource_;
  Block* block_;
  std::vector<std::unique_ptr<DataChannel>> input_channels_;
  std::unique_ptr<Probe> probe_;
  bool typed_ = false;
};

}  // namespace jb::rt
