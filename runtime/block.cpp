#include "jointblocks/runtime/block.hpp"

#include <algorithm>

#include "jointblocks/runtime/resource.hpp"

namespace jb::rt {

namespace {
template <class Ports>
int find_port(const Ports& ports, std::string_view name) {
  for (std::size_t i = 0; i < ports.size(); ++i) {
    if (ports[i].name == name) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int BlockInterface::find_event_input(std::string_view n) const {
  return find_port(event_inputs, n);
}
int BlockInterface::find_event_output(std::string_view n) const {
  return find_port(event_outputs, n);
}
int BlockInterface::find_data_input(std::string_view n) const {
  return find_port(data_inputs, n);
}
int BlockInterface::find_data_output(std::string_view n) const {
  return find_port(data_outputs, n);
}

void DataChannel::forward_to_mirrors() const {
  for (const Mirror& m : mirrors_) {
    DataChannel* target = m.channel;
    m.resource->post(
        [target, snapshot = value_]() { target->type().copy(target->data(), snapshot.data()); });
  }
}

Block::~Block() = default;

void Block::set_identity(std::string name, std::string type_name) {
  name_ = std::move(name);
  type_name_ = std::move(type_name);
}

int Block::declare_event_input(std::string name, std::vector<int> with) {
  interface_.event_inputs.push_back({std::move(name), std::move(with)});
  return static_cast<int>(interface_.event_inputs.size()) - 1;
}

int Block::declare_event_output(std::string name, std::vector<int> with) {
  interface_.event_outputs.push_back({std::move(name), std::move(with)});
  targets_.emplace_back();
  return static_cast<int>(interface_.event_outputs.size()) - 1;
}

int Block::declare_data_input(std::string name, const DataType& type, void* storage,
                              std::string initial) {
  interface_.data_inputs.push_back({std::move(name), &type, std::move(initial)});
  inputs_.push_back({&type, storage, nullptr});
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::declare_data_output(std::string name, const DataType& type, void* storage,
                               std::string initial) {
  interface_.data_outputs.push_back({std::move(name), &type, std::move(initial)});
  outputs_.push_back({&type, storage, nullptr});
  return static_cast<int>(outputs_.size()) - 1;
}

void Block::declare_adapter(std::string name, std::string adapter_type, bool plug) {
  (plug ? interface_.plugs : interface_.sockets)
      .push_back({std::move(name), std::move(adapter_type), plug});
}

void Block::set_input_storage(int i, const DataType& type, void* storage) {
  inputs_[static_cast<std::size_t>(i)].type = &type;
  inputs_[static_cast<std::size_t>(i)].storage = storage;
  interface_.data_inputs[static_cast<std::size_t>(i)].type = &type;
}

void Block::set_output_storage(int i, const DataType& type, void* storage) {
  outputs_[static_cast<std::size_t>(i)].type = &type;
  outputs_[static_cast<std::size_t>(i)].storage = storage;
  interface_.data_outputs[static_cast<std::size_t>(i)].type = &type;
}

bool Block::resolve_generic_input(int i, const DataType& type) {
  return inputs_[static_cast<std::size_t>(i)].type == &type;
}
bool Block::resolve_generic_output(int i, const DataType& type) {
  return outputs_[static_cast<std::size_t>(i)].type == &type;
}

void Block::connect_data_input(int i, DataChannel* channel) {
  inputs_[static_cast<std::size_t>(i)].channel = channel;
}

DataChannel* Block::data_output_channel(int i) {
  OutputSlot& o = outputs_[static_cast<std::size_t>(i)];
  if (!o.channel) {
    o.channel = std::make_unique<DataChannel>(*o.type);
    // A destination that samples before the first publish sees the output's initial value.
    o.type->copy(o.channel->data(), o.storage);
  }
  return o.channel.get();
}

void Block::add_event_target(int event_output, const EventTarget& target, ConnectionSink* remote) {
  targets_[static_cast<std::size_t>(event_output)].push_back({target, remote});
}

int Block::event_output_fanout(int i) const {
  return static_cast<int>(targets_[static_cast<std::size_t>(i)].size());
}

void Block::finish_wiring() {
  std::vector<std::vector<Sample>> sampling(interface_.event_inputs.size());
  for (std::size_t e = 0; e < interface_.event_inputs.size(); ++e) {
    for (int d : interface_.event_inputs[e].with) {
      const InputSlot& in = inputs_[static_cast<std::size_t>(d)];
      if (in.channel) sampling[e].push_back({in.type, in.storage, in.channel});
    }
  }
  // An output WITH'd to no event is published with every event the block emits, so that
  // unassociated outputs (common in IDE-drawn networks) still reach their connections.
  std::vector<bool> associated(outputs_.size(), false);
  for (const auto& eo : interface_.event_outputs) {
    for (int d : eo.with) associated[static_cast<std::size_t>(d)] = true;
  }
  std::vector<std::vector<Publish>> publishing(interface_.event_outputs.size());
  for (std::size_t e = 0; e < interface_.event_outputs.size(); ++e) {
    std::vector<int> list = interface_.event_outputs[e].with;
    for (std::size_t d = 0; d < outputs_.size(); ++d) {
      if (!associated[d]) list.push_back(static_cast<int>(d));
    }
    for (int d : list) {
      OutputSlot& out = outputs_[static_cast<std::size_t>(d)];
      if (out.channel) publishing[e].push_back({out.type, out.storage, out.channel.get()});
    }
  }
  // Flatten: reserve first so that the pointers taken below stay valid.
  samples_.clear();
  publishes_.clear();
  flat_targets_.clear();
  std::size_t ns = 0, np = 0, nt = 0;
  for (const auto& v : sampling) ns += v.size();
  for (const auto& v : publishing) np += v.size();
  for (const auto& v : targets_) nt += v.size();
  samples_.reserve(ns);
  publishes_.reserve(np);
  flat_targets_.reserve(nt);
  in_wiring_.clear();
  for (const auto& v : sampling) {
    in_wiring_.push_back({samples_.data() + samples_.size(), static_cast<std::uint32_t>(v.size()),
                          event_user(static_cast<int>(in_wiring_.size()))});
    samples_.insert(samples_.end(), v.begin(), v.end());
  }
  out_wiring_.clear();
  for (std::size_t e = 0; e < publishing.size(); ++e) {
    out_wiring_.push_back({publishes_.data() + publishes_.size(),
                           static_cast<std::uint32_t>(publishing[e].size()),
                           static_cast<std::uint32_t>(targets_[e].size()),
                           flat_targets_.data() + flat_targets_.size()});
    publishes_.insert(publishes_.end(), publishing[e].begin(), publishing[e].end());
    flat_targets_.insert(flat_targets_.end(), targets_[e].begin(), targets_[e].end());
  }
  in_hot_ = in_wiring_.data();
  in_count_ = static_cast<std::uint32_t>(in_wiring_.size());
  out_hot_ = out_wiring_.data();
}

}  // namespace jb::rt
