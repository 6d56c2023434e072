#include "jointblocks/runtime/remote_links.hpp"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <set>

#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/wire_format.hpp"

namespace jb::rt {

namespace {
constexpr std::size_t kSlots = 64;  ///< messages of one link a receiver holds before applying
}

/// One direction between this device and another: its transport channel and, inbound, where
/// the sequence stands.
struct RemoteLinks::Channel {
  std::string device;
  Transport::Outbound* out = nullptr;
  int senders = 0;        ///< outbound: resources of this device that send on it
  std::mutex send_mutex;  ///< outbound, with more than one sender
  Transport::Inbound* in = nullptr;
  std::size_t capacity = 4;
  std::uint64_t last_sequence = 0;  ///< inbound: the transport thread's only state
  /// Inbound, on the transport thread: the resources it holds while it applies one message's
  /// links (reserved for all it reaches: pushing allocates nothing).
  std::vector<Resource*> held;
  std::vector<Resource*> reached;  ///< inbound: the resources its links reach
  std::vector<Incoming*> links;    ///< inbound, by link number
};

/// What one resource sends one device during a burst of dispatch: its links' messages one after
/// the other in one transport message, sent when the burst ends (or when the next message would
/// not fit, or belongs to another cycle). A step that sends two neighbour messages the same way
/// (the kinematic and the dynamic forward recursion of FOLDED mode) so costs one message.
struct RemoteLinks::Batch final : BurstListener {
  Channel* channel = nullptr;
  LinkCounters* counters = nullptr;
  std::vector<std::byte> buffer;  ///< sized once: every link's largest message, one after another
  std::size_t used = 0;
  std::uint64_t cycle = 0;

  void burst_ended() override { flush(); }
  void flush() {
    if (used == 0) return;
    // Several resources of this device sending to that one share the channel's sequence: only
    // then is there a lock to take.
    std::unique_lock<std::mutex> lock(channel->send_mutex, std::defer_lock);
    if (channel->senders > 1) lock.lock();
    const bool sent = channel->out->send(std::span<const std::byte>(buffer.data(), used), cycle);
    (sent ? counters->sent : counters->send_failed).fetch_add(1, std::memory_order_relaxed);
    used = 0;
  }
};

/// The sending side of a link: a sink the source block's emit() calls after publishing.
struct RemoteLinks::Outgoing final : ConnectionSink {
  std::uint32_t id = 0;
  Block* src = nullptr;
  Batch* batch = nullptr;
  LinkCounters* counters = nullptr;
  std::vector<const DataChannel*> values;
  std::size_t capacity = 4;  ///< the link's largest message

  void deliver(const EventTarget&) override {
    Batch& b = *batch;
    const std::uint64_t k = src->resource()->cycle();
    if (b.used != 0 && (b.buffer.size() - b.used < capacity || b.cycle != k)) b.flush();
    b.cycle = k;
    const auto out = std::span<std::byte>(b.buffer).subspan(b.used);
    std::memcpy(out.data(), &id, 4);
    std::size_t used = 4;
    for (const DataChannel* v : values) {
      const std::size_t n = encode_value(v->type(), v->data(), out.subspan(used));
      if (n == 0) {
        counters->send_failed.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      used += n;
    }
    b.used += used;
    counters->link_messages.fetch_add(1, std::memory_order_relaxed);
  }
};

/// The receiving side of a link: validated on the transport thread, applied on each receiving
/// resource's thread.
struct RemoteLinks::Incoming {
  struct Value {
    const DataType* type;
    std::vector<std::pair<std::size_t, DataChannel*>> readers;  ///< resource index, mirror
  };
  struct Slot {
    std::vector<std::byte> bytes;
    std::size_t length = 0;
    std::uint64_t cycle = 0;
    std::atomic<int> pending{0};  ///< resources that have not applied it yet
  };
  std::vector<Value> values;
  std::vector<Resource*> resources;
  std::vector<std::pair<std::size_t, EventTarget>> targets;  ///< resource index, target
  std::vector<rt::Value> scratch;  ///< where a message is checked before it is used
  std::array<Slot, kSlots> slots;
  std::size_t next = 0;
  LinkCounters* counters = nullptr;
  bool run_inline = false;  ///< the transport's thread may run an idle resource's work

  /// On the transport thread: check the link's message (at the front of `bytes`) whole, then
  /// hand it to the resources. Returns its length (0: its end cannot be found).
  std::size_t receive(std::uint64_t cycle, std::span<const std::byte> bytes,
                      std::vector<Resource*>& held) {
    std::size_t used = 4;
    bool refused = false;
    for (std::size_t i = 0; i < values.size(); ++i) {
      Decoded d = decode_value(*values[i].type, bytes.subspan(used), scratch[i].data(), true);
      if (d.error == DecodeError::NotANumber) {
        // Refused, but its length is known: what follows it in the message still counts.
        if (!refused) counters->not_a_number.fetch_add(1, std::memory_order_relaxed);
        refused = true;
        d = decode_value(*values[i].type, bytes.subspan(used), scratch[i].data(), false);
      }
      if (d.error != DecodeError::None) {
        counters->malformed.fetch_add(1, std::memory_order_relaxed);
        return 0;
      }
      used += d.used;
    }
    if (refused) return used;
    const std::size_t s = next;
    Slot& slot = slots[s];
    if (slot.pending.load(std::memory_order_acquire) != 0 || used > slot.bytes.size()) {
      counters->overflow.fetch_add(1, std::memory_order_relaxed);
      return used;
    }
    next = (next + 1) % kSlots;
    std::memcpy(slot.bytes.data(), bytes.data(), used);
    slot.length = used;
    slot.cycle = cycle;
    slot.pending.store(static_cast<int>(resources.size()), std::memory_order_release);
    for (std::size_t k = 0; k < resources.size(); ++k) {
      Resource* r = resources[k];
      // Applied here on the transport's thread where the resource is idle (held until the whole
      // message is applied), else on the resource's thread.
      bool here = std::find(held.begin(), held.end(), r) != held.end();
      if (!here && run_inline && held.size() < held.capacity() && r->try_hold_here()) {
        held.push_back(r);
        here = true;
      }
      // Two words (slot and resource packed in one): the closure fits std::function's own
      // storage (16 bytes in libstdc++), so posting allocates nothing.
      const std::uint64_t sk = (static_cast<std::uint64_t>(s) << 32) | k;
      auto work = [this, sk] { apply(sk >> 32, sk & 0xffffffffu); };
      if (here)
        r->run_held(work);
      else
        r->post(work);
    }
    return used;
  }

  /// On resource `k`'s thread: write the values its blocks read, then enqueue its events.
  void apply(std::size_t s, std::size_t k) {
    Slot& slot = slots[s];
    Resource& r = *resources[k];
    bool use = true;
    if (slot.cycle != 0 && r.cycle() != 0) {
      if (slot.cycle < r.cycle()) {
        if (k == 0) counters->old_cycle.fetch_add(1, std::memory_order_relaxed);
        use = false;
      } else if (slot.cycle > r.cycle() + 1) {
        if (k == 0) counters->skipped_cycle.fetch_add(1, std::memory_order_relaxed);
        use = false;
      }
    }
    if (use) {
      if (slot.cycle > r.cycle()) r.set_cycle(slot.cycle);
      const auto bytes = std::span<const std::byte>(slot.bytes.data(), slot.length);
      std::size_t used = 4;
      for (const Value& v : values) {
        std::size_t n = 0;
        for (const auto& [index, mirror] : v.readers) {
          if (index == k) n = decode_value(*v.type, bytes.subspan(used), mirror->data()).used;
        }
        if (n == 0) n = decode_value(*v.type, bytes.subspan(used), scratch_for(v)).used;
        used += n;
      }
      for (const auto& [index, target] : targets) {
        if (index == k) r.enqueue(target);
      }
      if (k == 0) counters->received.fetch_add(1, std::memory_order_relaxed);
    }
    slot.pending.fetch_sub(1, std::memory_order_acq_rel);
  }

  /// A place to decode a value no blocks of resource k read (to step over it).
  void* scratch_for(const Value& v) {
    return scratch[static_cast<std::size_t>(&v - values.data())].data();
  }
};

RemoteLinks::RemoteLinks(std::string local_device) : local_(std::move(local_device)) {}
RemoteLinks::~RemoteLinks() = default;

std::vector<int> RemoteLinks::published_with(const Block& src, int event) {
  const BlockInterface& iface = src.interface();
  std::set<int> out(iface.event_outputs[static_cast<std::size_t>(event)].with.begin(),
                    iface.event_outputs[static_cast<std::size_t>(event)].with.end());
  std::vector<bool> associated(iface.data_outputs.size(), false);
  for (const auto& eo : iface.event_outputs)
    for (int d : eo.with) associated[static_cast<std::size_t>(d)] = true;
  for (std::size_t d = 0; d < associated.size(); ++d)
    if (!associated[d]) out.insert(static_cast<int>(d));
  return {out.begin(), out.end()};
}

void RemoteLinks::remote_reader(Block* src, int output, const std::string& device) {
  const auto& outs = src->interface().event_outputs;
  for (std::size_t e = 0; e < outs.size(); ++e) {
    const auto with = published_with(*src, static_cast<int>(e));
    if (std::find(with.begin(), with.end(), output) == with.end()) continue;
    Pending& p = pending_out_[{src->name(), static_cast<int>(e), device}];
    p.src = src;
    if (std::find(p.outputs.begin(), p.outputs.end(), output) == p.outputs.end())
      p.outputs.push_back(output);
  }
}

void RemoteLinks::remote_event(Block* src, int event, const std::string& device) {
  Pending& p = pending_out_[{src->name(), event, device}];
  p.src = src;
  p.event = true;
}

void RemoteLinks::local_reader(Block* src, int output, const std::string& device, Resource* r,
                               DataChannel* mirror) {
  const auto& outs = src->interface().event_outputs;
  for (std::size_t e = 0; e < outs.size(); ++e) {
    const auto with = published_with(*src, static_cast<int>(e));
    if (std::find(with.begin(), with.end(), output) == with.end()) continue;
    Pending& p = pending_in_[{src->name(), static_cast<int>(e), device}];
    p.src = src;
    p.src_device = device;
    if (std::find(p.outputs.begin(), p.outputs.end(), output) == p.outputs.end())
      p.outputs.push_back(output);
    p.readers.emplace_back(output, r, mirror);
  }
}

void RemoteLinks::local_event(Block* src, int event, const std::string& device, Resource* r,
                              const EventTarget& target) {
  Pending& p = pending_in_[{src->name(), event, device}];
  p.src = src;
  p.src_device = device;
  p.event = true;
  p.targets.emplace_back(r, target);
}

std::map<std::string, std::size_t> RemoteLinks::batch_capacities(
    const std::map<Key, Pending>& links) {
  // A channel carries at most what one source resource sends in one burst before it must send
  // (each of its links once); both ends compute it alike, from the same links.
  std::map<std::pair<std::string, const Resource*>, std::size_t> sums;
  for (const auto& [key, p] : links) {
    std::size_t bytes = 4;
    for (int out : p.outputs) bytes += wire_capacity(p.src->data_output_type(out));
    sums[{std::get<2>(key), p.src->resource()}] += bytes;
  }
  std::map<std::string, std::size_t> out;
  for (const auto& [at, bytes] : sums) out[at.first] = std::max(out[at.first], bytes);
  return out;
}

Result<bool> RemoteLinks::open(Transport& transport) {
  // Links numbered per device pair in key order: (source path, event output) within a device.
  for (auto& [key, p] : pending_out_) std::sort(p.outputs.begin(), p.outputs.end());
  for (auto& [key, p] : pending_in_) std::sort(p.outputs.begin(), p.outputs.end());
  form_outgoing();
  form_incoming(transport.receives_on_own_thread());
  // The sinks were added after the builder flattened the blocks' tables: flatten those again.
  std::set<Block*> senders;
  for (const auto& o : outgoing_) senders.insert(o->src);
  for (Block* b : senders) b->finish_wiring();
  return open_channels(transport);
}

void RemoteLinks::form_outgoing() {
  std::map<std::string, std::uint32_t> next_out;
  const auto out_capacity = batch_capacities(pending_out_);
  std::map<std::pair<std::string, Resource*>, Batch*> batches;
  for (auto& [key, p] : pending_out_) {
    const std::string& device = std::get<2>(key);
    auto o = std::make_unique<Outgoing>();
    o->id = next_out[device]++;
    o->src = p.src;
    o->counters = &counters_;
    std::size_t bytes = 4;
    for (int out : p.outputs) {
      o->values.push_back(p.src->data_output_channel(out));
      bytes += wire_capacity(p.src->data_output_type(out));
    }
    o->capacity = bytes;
    auto& ch = out_channels_[device];
    if (!ch) {
      ch = std::make_unique<Channel>();
      ch->device = device;
      ch->capacity = std::max<std::size_t>(4, out_capacity.at(device));
    }
    Batch*& batch = batches[{device, p.src->resource()}];
    if (!batch) {
      auto b = std::make_unique<Batch>();
      b->channel = ch.get();
      b->counters = &counters_;
      b->buffer.resize(ch->capacity);
      p.src->resource()->add_burst_listener(b.get());
      ++ch->senders;
      batch = b.get();
      batches_.push_back(std::move(b));
    }
    o->batch = batch;
    p.src->add_remote_sink(std::get<1>(key), o.get());
    outgoing_.push_back(std::move(o));
  }
}

void RemoteLinks::form_incoming(bool run_inline) {
  std::map<std::string, std::uint32_t> next_in;
  const auto in_capacity = batch_capacities(pending_in_);
  for (auto& [key, p] : pending_in_) {
    const std::string& device = std::get<2>(key);
    auto in = std::make_unique<Incoming>();
    in->counters = &counters_;
    auto resource_index = [&](Resource* r) {
      auto it = std::find(in->resources.begin(), in->resources.end(), r);
      if (it != in->resources.end()) return static_cast<std::size_t>(it - in->resources.begin());
      in->resources.push_back(r);
      return in->resources.size() - 1;
    };
    std::size_t bytes = 4;
    for (int out : p.outputs) {
      Incoming::Value v{&p.src->data_output_type(out), {}};
      for (const auto& [o, r, mirror] : p.readers) {
        if (o == out) v.readers.emplace_back(resource_index(r), mirror);
      }
      bytes += wire_capacity(*v.type);
      in->scratch.emplace_back(*v.type);
      in->values.push_back(std::move(v));
    }
    for (const auto& [r, t] : p.targets) in->targets.emplace_back(resource_index(r), t);
    in->run_inline = run_inline;
    if (in->resources.empty()) continue;  // read by nothing that runs here (cannot happen)
    for (auto& slot : in->slots) slot.bytes.resize(bytes);
    auto& ch = in_channels_[device];
    if (!ch) {
      ch = std::make_unique<Channel>();
      ch->device = device;
      ch->capacity = std::max<std::size_t>(4, in_capacity.at(device));
    }
    for (Resource* r : in->resources)
      if (std::find(ch->reached.begin(), ch->reached.end(), r) == ch->reached.end())
        ch->reached.push_back(r);
    const std::uint32_t id = next_in[device]++;
    if (ch->links.size() <= id) ch->links.resize(id + 1, nullptr);
    ch->links[id] = in.get();
    incoming_.push_back(std::move(in));
  }
}

Result<bool> RemoteLinks::open_channels(Transport& transport) {
  for (auto& [device, ch] : out_channels_) {
    auto o = transport.outbound(local_, device, ch->capacity);
    if (!o) return o.error();
    ch->out = *o;
  }
  for (auto& [device, ch] : in_channels_) {
    Channel* c = ch.get();
    c->held.reserve(c->reached.size());
    LinkCounters* counters = &counters_;
    auto on_message = [c, counters](std::uint64_t sequence, std::uint64_t cycle,
                                    std::span<const std::byte> bytes) {
      if (sequence <= c->last_sequence) {
        counters->stale.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      if (c->last_sequence != 0 && sequence > c->last_sequence + 1)
        counters->lost.fetch_add(sequence - c->last_sequence - 1, std::memory_order_relaxed);
      c->last_sequence = sequence;
      // One message or more, each a link's, one after the other (a Batch of the sender).
      std::size_t at = 0;
      while (at < bytes.size()) {
        std::uint32_t id = 0;
        if (bytes.size() - at < 4) {
          counters->malformed.fetch_add(1, std::memory_order_relaxed);
          break;
        }
        std::memcpy(&id, bytes.data() + at, 4);
        if (id >= c->links.size() || c->links[id] == nullptr) {
          counters->malformed.fetch_add(1, std::memory_order_relaxed);
          break;
        }
        const std::size_t n = c->links[id]->receive(cycle, bytes.subspan(at), c->held);
        if (n == 0) break;
        at += n;
      }
      for (Resource* r : c->held) r->end_hold();
      c->held.clear();
    };
    auto r = transport.inbound(device, local_, ch->capacity, on_message);
    if (!r) return r.error();
    c->in = *r;
  }
  return true;
}

std::vector<std::string> RemoteLinks::peers() const {
  std::set<std::string> out = unlinked_peers_;
  for (const auto& [d, ch] : out_channels_) out.insert(d);
  for (const auto& [d, ch] : in_channels_) out.insert(d);
  return {out.begin(), out.end()};
}

std::vector<std::string> RemoteLinks::unconnected() const {
  std::set<std::string> out;
  for (const auto& [d, ch] : out_channels_)
    if (!ch->out || !ch->out->connected()) out.insert(d);
  for (const auto& [d, ch] : in_channels_)
    if (!ch->in || !ch->in->connected()) out.insert(d);
  return {out.begin(), out.end()};
}

std::vector<std::string> RemoteLinks::describe() const {
  std::vector<std::string> out;
  for (const auto& [key, p] : pending_out_) {
    const auto& [path, event, device] = key;
    std::string names;
    for (int o : p.outputs)
      names += (names.empty() ? "" : ", ") +
               p.src->interface().data_outputs[static_cast<std::size_t>(o)].name;
    out.push_back(path + "." +
                  p.src->interface().event_outputs[static_cast<std::size_t>(event)].name + " -> " +
                  device + (p.event ? " (event" : " (data only") +
                  (names.empty() ? "" : "; " + names) + ")");
  }
  return out;
}

}  // namespace jb::rt
