#include "jointblocks/runtime/block.hpp"

#include <algorithm>
#include <new>

#include "jointblocks/runtime/implicit_conversion.hpp"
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
    if (m.convert && m.resource == nullptr) {
      convert_implicitly(type(), data_, target->type(), target->data());
      continue;
    }
    Value snapshot(type());
    type().copy(snapshot.data(), data_);
    if (m.convert) {
      m.resource->post([target, snapshot = std::move(snapshot)]() {
        convert_implicitly(*snapshot.type(), snapshot.data(), target->type(), target->data());
      });
      continue;
    }
    m.resource->post([target, snapshot = std::move(snapshot)]() {
      target->type().copy(target->data(), snapshot.data());
    });
  }
}

Block::Block() : cold_(std::make_unique<Cold>()) {}
Block::~Block() = default;

void Block::set_resource(Resource* r) {
  resource_ = r;
  routes_changed();
}

Block::DirectRoute Block::direct_route(int event_output) const {
  DirectRoute r;
  if (out_hot_ == nullptr || resource_ == nullptr) return r;
  const OutWiring& w = out_hot_[event_output];
  if (w.publish_count != 0 || w.remote_count != 0) return r;
  if (w.local_count == 0) {
    r.silent = true;
  } else if (w.local_count == 1) {
    r.queue = &resource_->queue_;
    r.target = w.local[0];
  }
  return r;
}

void Block::set_identity(std::string name, std::string type_name) {
  cold_->name = std::move(name);
  cold_->type_name = std::move(type_name);
}

int Block::declare_event_input(std::string name, std::vector<int> with) {
  cold_->interface.event_inputs.push_back({std::move(name), std::move(with)});
  return static_cast<int>(cold_->interface.event_inputs.size()) - 1;
}

int Block::declare_event_output(std::string name, std::vector<int> with) {
  cold_->interface.event_outputs.push_back({std::move(name), std::move(with)});
  cold_->targets.emplace_back();
  return static_cast<int>(cold_->interface.event_outputs.size()) - 1;
}

int Block::declare_data_input(std::string name, const DataType& type, void* storage,
                              std::string initial) {
  cold_->interface.data_inputs.push_back({std::move(name), &type, std::move(initial)});
  cold_->inputs.push_back({&type, storage, nullptr});
  return static_cast<int>(cold_->inputs.size()) - 1;
}

int Block::declare_data_output(std::string name, const DataType& type, void* storage,
                               std::string initial) {
  cold_->interface.data_outputs.push_back({std::move(name), &type, std::move(initial)});
  cold_->outputs.push_back({&type, storage, nullptr});
  return static_cast<int>(cold_->outputs.size()) - 1;
}

void Block::declare_adapter(std::string name, std::string adapter_type, bool plug) {
  (plug ? cold_->interface.plugs : cold_->interface.sockets)
      .push_back({std::move(name), std::move(adapter_type), plug});
}

void Block::set_input_storage(int i, const DataType& type, void* storage) {
  cold_->inputs[static_cast<std::size_t>(i)].type = &type;
  cold_->inputs[static_cast<std::size_t>(i)].storage = storage;
  cold_->interface.data_inputs[static_cast<std::size_t>(i)].type = &type;
}

void Block::set_output_storage(int i, const DataType& type, void* storage) {
  cold_->outputs[static_cast<std::size_t>(i)].type = &type;
  cold_->outputs[static_cast<std::size_t>(i)].storage = storage;
  cold_->interface.data_outputs[static_cast<std::size_t>(i)].type = &type;
}

bool Block::resolve_generic_input(int i, const DataType& type) {
  return cold_->inputs[static_cast<std::size_t>(i)].type == &type;
}
bool Block::resolve_generic_output(int i, const DataType& type) {
  return cold_->outputs[static_cast<std::size_t>(i)].type == &type;
}

void Block::connect_data_input(int i, DataChannel* channel) {
  cold_->inputs[static_cast<std::size_t>(i)].channel = channel;
}

DataChannel* Block::data_output_channel(int i) {
  OutputSlot& o = cold_->outputs[static_cast<std::size_t>(i)];
  if (!o.channel) {
    o.channel = std::make_unique<DataChannel>(*o.type);
    // A destination that samples before the first publish sees the output's initial value
    // (an output of no type yet, an ANY nothing typed, has none: it holds no storage).
    if (o.storage) o.type->copy(o.channel->data(), o.storage);
  }
  return o.channel.get();
}

void Block::add_event_target(int event_output, const EventTarget& target, ConnectionSink* remote) {
  cold_->targets[static_cast<std::size_t>(event_output)].push_back({target, remote});
  ++target.block->cold_->incoming_events;
}

void Block::add_remote_sink(int event_output, ConnectionSink* sink) {
  cold_->targets[static_cast<std::size_t>(event_output)].push_back({EventTarget{}, sink});
}

void Block::attach_emission_sink(int event_output, ConnectionSink* sink) {
  add_remote_sink(event_output, sink);
  finish_wiring();
}

void Block::detach_emission_sink(int event_output, const ConnectionSink* sink) {
  std::erase_if(cold_->targets[static_cast<std::size_t>(event_output)],
                [sink](const Target& t) { return t.remote == sink && !t.target.block; });
  finish_wiring();
}

int Block::event_output_fanout(int i) const {
  return static_cast<int>(cold_->targets[static_cast<std::size_t>(i)].size());
}

void Block::emit_with_data_or_remote(const OutWiring& w) {
  for (std::uint32_t k = 0; k < w.publish_count; ++k) {
    const Publish& p = w.publishes[k];
    p.copy.run();
    if (p.channel->has_mirrors()) p.channel->forward_to_mirrors();
  }
  EventQueue& q = resource_->queue_;
  for (std::uint32_t k = 0; k < w.local_count; ++k) q.push(w.local[k]);
  for (std::uint32_t k = 0; k < w.remote_count; ++k)
    w.remote[k].remote->deliver(w.remote[k].target);
}

void Block::finish_wiring() {
  std::vector<std::vector<Sample>> sampling(cold_->interface.event_inputs.size());
  for (std::size_t e = 0; e < cold_->interface.event_inputs.size(); ++e) {
    for (int d : cold_->interface.event_inputs[e].with) {
      const InputSlot& in = cold_->inputs[static_cast<std::size_t>(d)];
      // An input read in place (its storage is the channel's value) needs no sampling.
      if (in.channel && in.storage != in.channel->data())
        sampling[e].push_back({ValueCopy::of(*in.type, in.storage, in.channel->data())});
    }
  }
  // An output WITH'd to no event is published with every event the block emits, so that
  // unassociated outputs (common in IDE-drawn networks) still reach their connections.
  std::vector<bool> associated(cold_->outputs.size(), false);
  for (const auto& eo : cold_->interface.event_outputs) {
    for (int d : eo.with) associated[static_cast<std::size_t>(d)] = true;
  }
  std::vector<std::vector<Publish>> publishing(cold_->interface.event_outputs.size());
  for (std::size_t e = 0; e < cold_->interface.event_outputs.size(); ++e) {
    std::vector<int> list = cold_->interface.event_outputs[e].with;
    for (std::size_t d = 0; d < cold_->outputs.size(); ++d) {
      if (!associated[d]) list.push_back(static_cast<int>(d));
    }
    for (int d : list) {
      OutputSlot& out = cold_->outputs[static_cast<std::size_t>(d)];
      if (!out.channel || !out.storage) continue;  // no storage: an output of no type, no value
      if (out.storage == out.channel->data()) {
        // Written in place: nothing to copy, only its mirrors (if any) to be told.
        if (out.channel->has_mirrors())
          publishing[e].push_back(
              {ValueCopy{out.storage, out.storage, nullptr, 0}, out.channel.get()});
        continue;
      }
      publishing[e].push_back(
          {ValueCopy::of(*out.type, out.channel->data(), out.storage), out.channel.get()});
    }
  }
  // Flatten into one buffer.
  std::size_t ns = 0, np = 0, nl = 0, nr = 0;
  for (const auto& v : sampling) ns += v.size();
  for (const auto& v : publishing) np += v.size();
  for (const auto& v : cold_->targets) {
    for (const Target& t : v) (t.remote ? nr : nl) += 1;
  }
  const std::size_t nin = sampling.size(), nout = publishing.size();
  static_assert(sizeof(InWiring) % alignof(Sample) == 0 &&
                sizeof(OutWiring) % alignof(Sample) == 0);
  static_assert(sizeof(EventTarget) % alignof(Target) == 0);
  const std::size_t bytes = nin * sizeof(InWiring) + nout * sizeof(OutWiring) +
                            ns * sizeof(Sample) + np * sizeof(Publish) + nl * sizeof(EventTarget) +
                            nr * sizeof(Target);
  cold_->wiring = std::make_unique<std::byte[]>(std::max<std::size_t>(bytes, 1));
  std::byte* p = cold_->wiring.get();
  auto* in = reinterpret_cast<InWiring*>(p);
  p += nin * sizeof(InWiring);
  auto* out = reinterpret_cast<OutWiring*>(p);
  p += nout * sizeof(OutWiring);
  auto* samples = reinterpret_cast<Sample*>(p);
  p += ns * sizeof(Sample);
  auto* publishes = reinterpret_cast<Publish*>(p);
  p += np * sizeof(Publish);
  auto* locals = reinterpret_cast<EventTarget*>(p);
  p += nl * sizeof(EventTarget);
  auto* remotes = reinterpret_cast<Target*>(p);
  for (std::size_t e = 0; e < nin; ++e) {
    new (&in[e]) InWiring{samples, static_cast<std::uint32_t>(sampling[e].size()),
                          event_user(static_cast<int>(e))};
    for (const Sample& x : sampling[e]) new (samples++) Sample(x);
  }
  for (std::size_t e = 0; e < nout; ++e) {
    std::uint32_t l = 0, r = 0;
    for (const Target& t : cold_->targets[e]) (t.remote ? r : l) += 1;
    bool mirrored = false;
    for (const Publish& x : publishing[e]) mirrored = mirrored || x.channel->has_mirrors();
    new (&out[e]) OutWiring{publishes,
                            static_cast<std::uint32_t>(publishing[e].size()),
                            l,
                            locals,
                            remotes,
                            r,
                            r != 0 || mirrored,
                            r == 0 && !mirrored && publishing[e].empty() && l == 1};
    for (const Publish& x : publishing[e]) new (publishes++) Publish(x);
    // Local and remote targets keep their relative order within each group; the loader adds a
    // block's connections in file order, and the two groups go to different queues anyway.
    for (const Target& t : cold_->targets[e]) {
      if (t.remote) {
        new (remotes++) Target(t);
      } else {
        new (locals++) EventTarget(t.target);
      }
    }
  }
  in_hot_ = in;
  in_count_ = static_cast<std::uint32_t>(nin);
  out_hot_ = out;
  samples_ = ns != 0;
  routes_changed();
}

}  // namespace jb::rt
