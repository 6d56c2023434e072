#include "jointblocks/runtime/harness.hpp"

#include <stdexcept>

namespace jb::rt {

/// Records every emitted event synchronously, with the values of the outputs it published.
class BlockHarness::Probe : public ConnectionSink {
 public:
  explicit Probe(Block& b) : block_(b) {}
  void deliver(const EventTarget& target) override {
    const auto& iface = block_.interface();
    EmittedEvent e;
    e.event = iface.event_outputs[target.event].name;
    std::vector<int> with = iface.event_outputs[target.event].with;
    if (with.empty()) {
      for (std::size_t d = 0; d < iface.data_outputs.size(); ++d)
        with.push_back(static_cast<int>(d));
    }
    for (int d : with) {
      const DataChannel* ch = block_.data_output_channel(d);
      Value v(ch->type());
      ch->type().copy(v.data(), ch->data());
      e.data.emplace(iface.data_outputs[static_cast<std::size_t>(d)].name, std::move(v));
    }
    events.push_back(std::move(e));
  }
  std::vector<EmittedEvent> events;

 private:
  Block& block_;
};

Result<std::unique_ptr<BlockHarness>> BlockHarness::create(const std::string& type,
                                                           const TypeRegistry& registry) {
  auto b = registry.create(type);
  if (!b) return b.error();
  return std::make_unique<BlockHarness>(std::move(b).value());
}

BlockHarness::BlockHarness(std::unique_ptr<Block> block)
    : device_("harness", /*manual_clock=*/true),
      resource_(&device_.add_resource("RES")),
      block_(block.get()) {
  resource_->adopt(std::move(block));
  probe_ = std::make_unique<Probe>(*block_);
  const auto& iface = block_->interface();
  for (std::size_t i = 0; i < iface.data_inputs.size(); ++i) {
    const DataType* t = iface.data_inputs[i].type;
    if (t->is_any()) {
      input_channels_.push_back(nullptr);  // typed by the first set()
      continue;
    }
    auto ch = std::make_unique<DataChannel>(*t);
    t->copy(ch->data(), block_->data_input_storage(static_cast<int>(i)));
    block_->connect_data_input(static_cast<int>(i), ch.get());
    input_channels_.push_back(std::move(ch));
  }
  for (std::size_t o = 0; o < iface.data_outputs.size(); ++o) {
    if (!iface.data_outputs[o].type->is_any()) block_->data_output_channel(static_cast<int>(o));
  }
  for (std::size_t e = 0; e < iface.event_outputs.size(); ++e) {
    block_->add_event_target(static_cast<int>(e),
                             EventTarget{block_, static_cast<std::uint32_t>(e)}, probe_.get());
  }
  block_->finish_wiring();
  resource_->start_manual();
  resource_->run_until_idle();
}

BlockHarness::~BlockHarness() = default;

void BlockHarness::set(std::string_view input, std::string_view literal) {
  const int i = block_->interface().find_data_input(input);
  if (i < 0)
    throw std::invalid_argument(block_->type_name() + " has no data input '" + std::string(input) +
                                "'");
  const DataType& t = block_->data_input_type(i);
  if (t.is_any()) {
    throw std::invalid_argument(std::string(input) +
                                " is generic (ANY): set a typed Value instead of a literal");
  }
  std::string err;
  Value v = Value::parse(t, literal, err);
  if (!err.empty()) throw std::invalid_argument(std::string(input) + ": " + err);
  set(input, v);
}

void BlockHarness::set(std::string_view input, const Value& value) {
  const int i = block_->interface().find_data_input(input);
  if (i < 0)
    throw std::invalid_argument(block_->type_name() + " has no data input '" + std::string(input) +
                                "'");
  auto& ch = input_channels_[static_cast<std::size_t>(i)];
  if (!ch) {
    if (!block_->resolve_generic_input(i, *value.type())) {
      throw std::invalid_argument(std::string(input) + ": cannot take a " + value.type()->name());
    }
    ch = std::make_unique<DataChannel>(*value.type());
    block_->connect_data_input(i, ch.get());
    // Generic outputs follow the inputs' type where the block says so; give typed ones a channel
    // now.
    block_->type_outputs_from_inputs();
    const auto& iface = block_->interface();
    for (std::size_t o = 0; o < iface.data_outputs.size(); ++o) {
      if (!iface.data_outputs[o].type->is_any()) block_->data_output_channel(static_cast<int>(o));
    }
    block_->finish_wiring();
  }
  if (&ch->type() != value.type()) {
    throw std::invalid_argument(std::string(input) + " is " + ch->type().name() + ", not " +
                                value.type()->name());
  }
  ch->type().copy(ch->data(), value.data());
}

std::vector<EmittedEvent> BlockHarness::collect() {
  resource_->run_until_idle();
  std::vector<EmittedEvent> out;
  out.swap(probe_->events);
  return out;
}

std::vector<EmittedEvent> BlockHarness::fire(std::string_view event_input) {
  const int e = block_->interface().find_event_input(event_input);
  if (e < 0) {
    throw std::invalid_argument(block_->type_name() + " has no event input '" +
                                std::string(event_input) + "'");
  }
  finish_typing();
  resource_->enqueue(EventTarget{block_, static_cast<std::uint32_t>(e)});
  return collect();
}

void BlockHarness::finish_typing() {
  if (typed_) return;
  block_->type_inputs_from_siblings();
  if (auto r = block_->finish_typing(); !r) throw std::invalid_argument(r.error().message);
  typed_ = true;
  const auto& iface = block_->interface();
  for (std::size_t o = 0; o < iface.data_outputs.size(); ++o)
    if (!iface.data_outputs[o].type->is_any()) block_->data_output_channel(static_cast<int>(o));
  block_->finish_wiring();
}

std::vector<EmittedEvent> BlockHarness::advance(Time dt) {
  device_.timers().advance(dt);
  return collect();
}

Value BlockHarness::output(std::string_view name) const {
  const int o = block_->interface().find_data_output(name);
  if (o < 0)
    throw std::invalid_argument(block_->type_name() + " has no data output '" + std::string(name) +
                                "'");
  Value v(block_->data_output_type(o));
  v.type()->copy(v.data(), block_->data_output_storage(o));
  return v;
}

Value BlockHarness::input(std::string_view name) const {
  const int i = block_->interface().find_data_input(name);
  if (i < 0)
    throw std::invalid_argument(block_->type_name() + " has no data input '" + std::string(name) +
                                "'");
  Value v(block_->data_input_type(i));
  v.type()->copy(v.data(), block_->data_input_storage(i));
  return v;
}

}  // namespace jb::rt
