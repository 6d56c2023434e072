// A function block instance: its interface (event and data ports, WITH associations, adapters)
// and the runtime wiring the loader resolves to indices at connect time.
//
// Semantics (IEC 61499-1 as FORTE runs it; docs/runtime.md): an event input arriving samples the
// data inputs WITH'd to it from their connections, then the block reacts; an event output emitted
// publishes the data outputs WITH'd to it into their connections and enqueues every connected
// event input in the receiving resource's FIFO. Connections hold values: a block never reads
// another block's memory.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/data_type.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::rt {

class Block;
class Resource;
class DataChannel;

/// One entry of a resource's event queue: an event input of a block.
struct EventTarget {
  Block* block = nullptr;
  std::uint32_t event = 0;
};

/// Receives what crosses a connection when the far end is elsewhere (another resource's thread,
/// another process): the one narrow interface the distribution layer implements.
class ConnectionSink {
 public:
  virtual ~ConnectionSink() = default;
  /// An event for `target`, with the data channels of the event's WITH'd inputs already written.
  virtual void deliver(const EventTarget& target) = 0;
};

/// The value of one data connection (one per connected data output, shared by its fan-out).
/// The source writes it when it emits an event WITH the output; each destination copies it into
/// its input when an event WITH that input arrives.
class DataChannel {
 public:
  explicit DataChannel(const DataType& type) : value_(type), data_(value_.data()) {}
  const DataType& type() const { return *value_.type(); }
  void* data() { return data_; }
  const void* data() const { return data_; }
  /// Keeps the value at `storage` from now on (its current value copied there): the output
  /// port that writes it, so that the connection is the port itself (StBlock's outputs in
  /// place). Before anything reads data(): the builder does it while typing, before inputs are
  /// placed and tables are built. `storage` lives as long as the channel (its block owns both).
  void relocate(void* storage) {
    type().copy(storage, data_);
    data_ = storage;
  }

  /// A copy of this channel read on another thread: each publish is carried there as a value
  /// (posted to that resource ahead of the event it goes with), never shared.
  void add_mirror(Resource* resource, DataChannel* mirror) {
    mirrors_.push_back({resource, mirror});
  }
  /// A channel of another type this one's value is converted into on every publish (an
  /// implicit conversion on a connection: implicit_conversion.hpp); `resource` null: in this
  /// resource, at once (no allocation), else carried to that resource's thread as a mirror is.
  void add_converting_mirror(Resource* resource, DataChannel* mirror) {
    mirrors_.push_back({resource, mirror, true});
  }
  bool has_mirrors() const { return !mirrors_.empty(); }
  void forward_to_mirrors() const;

 private:
  struct Mirror {
    Resource* resource;
    DataChannel* channel;
    bool convert = false;
  };
  Value value_;
  void* data_;  ///< value_'s, or the storage it was relocated to
  std::vector<Mirror> mirrors_;
};

/// Declared ports (shared by the interface export, the loader and the harness).
struct EventPortInfo {
  std::string name;
  std::vector<int>
      with;  ///< indices of the data inputs (for inputs) or outputs it samples/publishes
  std::string type = "Event";
};

struct DataPortInfo {
  std::string name;
  const DataType* type = nullptr;  ///< ANY for a generic port until connected
  std::string initial;             ///< initial value literal (empty: the type's zero)
  int array_size = 0;  ///< >0: the port is an ARRAY of `type` (IEC VarDeclaration ArraySize)
};

/// A plug or socket: a named group of the block's ports, `Name.Port`, typed by an adapter type.
struct AdapterPortInfo {
  std::string name;
  std::string adapter_type;
  bool plug = true;
};

struct BlockInterface {
  std::vector<EventPortInfo> event_inputs;
  std::vector<EventPortInfo> event_outputs;
  std::vector<DataPortInfo> data_inputs;
  std::vector<DataPortInfo> data_outputs;
  std::vector<AdapterPortInfo> plugs;
  std::vector<AdapterPortInfo> sockets;

  int find_event_input(std::string_view name) const;
  int find_event_output(std::string_view name) const;
  int find_data_input(std::string_view name) const;
  int find_data_output(std::string_view name) const;
};

class EventQueue;

/// Blocks start on a cache line: an event reads a block's first line or two and nothing else of
/// it, and blocks created one after another lie at a constant stride the prefetcher follows.
class alignas(kCacheLine) Block {
 public:
  Block();
  virtual ~Block();
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  const std::string& name() const { return cold_->name; }
  const std::string& type_name() const { return cold_->type_name; }
  const BlockInterface& interface() const { return cold_->interface; }
  Resource* resource() const { return resource_; }

  // ---- the hot path -------------------------------------------------------------------------
  /// An event arrives (the resource's dispatch calls this): sample WITH'd inputs, then react.
  void receive_event(std::uint32_t event) {
    if (samples_ && event < in_count_) {
      const InWiring& w = in_hot_[event];
      for (std::uint32_t k = 0; k < w.count; ++k) w.samples[k].copy.run();
    }
    on_event(static_cast<int>(event));
  }
  /// The same with a hook between sampling and running (a resource's DispatchObserver).
  template <class Hook>
  void receive_event_hooked(std::uint32_t event, Hook&& after_sampling) {
    if (samples_ && event < in_count_) {
      const InWiring& w = in_hot_[event];
      for (std::uint32_t k = 0; k < w.count; ++k) w.samples[k].copy.run();
    }
    after_sampling();
    on_event(static_cast<int>(event));
  }

  // ---- wiring, done once by the loader --------------------------------------------------------
  void set_identity(std::string name, std::string type_name);
  void set_resource(Resource* r);
  /// Connects data input `i` to a channel (fan-in is an error the loader reports before this).
  void connect_data_input(int i, DataChannel* channel);
  /// The channel of data output `i`, created on first use.
  DataChannel* data_output_channel(int i);
  void add_event_target(int event_output, const EventTarget& target, ConnectionSink* remote);
  /// A sink called on every emission of `event_output` (after its outputs are published), with
  /// no target of its own: how a link to another process rides on the block's events.
  void add_remote_sink(int event_output, ConnectionSink* sink);
  /// Once the network runs: a sink told of every emission of `event_output` from now on (a
  /// watch's counter), or no longer. Each re-wires the block, allocating: call it on the block's
  /// resource thread between two events, never on the event path. An output with no such sink
  /// emits as it did before.
  void attach_emission_sink(int event_output, ConnectionSink* sink);
  void detach_emission_sink(int event_output, const ConnectionSink* sink);
  /// Whether an event into input `event` from a device in another process is already carried by
  /// a channel of the block's own, so that no link between the processes carries it (both ends
  /// decide alike: every process builds the whole network). The runtime knows no such channel;
  /// a library's block says which of its inputs one carries (the joint blocks' SIM_CONTROL: its
  /// TORQUE, which a joint in another process raises through the drive's server).
  virtual bool event_carried_elsewhere(int /*event*/) const { return false; }
  /// Whether the block, as its parameters stand once the network is built, talks to devices by
  /// an address the system does not map to a device (a PUBLISH over FORTE's IP layer reaches
  /// whoever listens on its port). A device run cannot tell which of its peers it then depends
  /// on, so it waits for, watches and ends with every device of the system.
  virtual bool talks_to_unnamed_devices() const { return false; }
  /// Fixes the type of a generic (ANY) data port from what it is connected to.
  virtual bool resolve_generic_input(int i, const DataType& type);
  virtual bool resolve_generic_output(int i, const DataType& type);
  /// Generic outputs typed from the inputs already typed (F_ADD's OUT from IN1 and IN2), so
  /// that a chain of generic blocks types itself; how many were typed now.
  virtual int type_outputs_from_inputs() { return 0; }
  /// Generic inputs nothing connects typed like their siblings of the same class (F_ADD's IN2
  /// left open takes IN1's type); called once every connection is made.
  virtual void type_inputs_from_siblings() {}
  /// The end of typing, before events are wired: every generic port still open takes a type
  /// (its class's default) and a block whose code depends on its ports' types compiles it. An
  /// error names the block and the types that do not go together.
  virtual Result<bool> finish_typing() { return true; }
  /// Once every block is typed (so that every connection's value has its final place): a block
  /// whose code may read an input straight from its connection does so from now on (docs/
  /// runtime.md, "Ports in place"). An error is a code that no longer compiles.
  virtual Result<bool> place_inputs_in_connections() { return true; }
  /// Builds the sampling tables; called once after all connections are made.
  void finish_wiring();
  bool input_connected(int i) const {
    return cold_->inputs[static_cast<std::size_t>(i)].channel != nullptr;
  }
  int event_output_fanout(int i) const;
  /// How many event connections arrive at this block (a block no event reaches never runs).
  int incoming_event_connections() const { return cold_->incoming_events; }

  /// Raw access for the loader (parameters) and the harness.
  void* data_input_storage(int i) const {
    return cold_->inputs[static_cast<std::size_t>(i)].storage;
  }
  void* data_output_storage(int i) const {
    return cold_->outputs[static_cast<std::size_t>(i)].storage;
  }
  /// The channel data input `i` samples, and the one data output `o` publishes into (null: not
  /// connected). A block whose code may read an input in place, or write an output in place,
  /// makes the channel's value its port's storage (set_*_storage): that port then costs no copy
  /// on the hot path (finish_wiring() leaves it out).
  DataChannel* input_channel(int i) const {
    return cold_->inputs[static_cast<std::size_t>(i)].channel;
  }
  DataChannel* output_channel(int o) const {
    return cold_->outputs[static_cast<std::size_t>(o)].channel.get();
  }
  const DataType& data_input_type(int i) const {
    return *cold_->inputs[static_cast<std::size_t>(i)].type;
  }
  const DataType& data_output_type(int i) const {
    return *cold_->outputs[static_cast<std::size_t>(i)].type;
  }

  /// Called once when the resource starts (before any event) and when it stops.
  virtual void on_start() {}
  virtual void on_stop() {}

 protected:
  /// The block's reaction to event input `event` (its data inputs already sampled).
  virtual void on_event(int event) = 0;
  /// Emits event output `event`: publishes its WITH'd outputs and enqueues its connections.
  [[gnu::always_inline]] inline void emit(int event);

  // Interface declaration, used by the constructors of block types.
  int declare_event_input(std::string name, std::vector<int> with = {});
  int declare_event_output(std::string name, std::vector<int> with = {});
  int declare_data_input(std::string name, const DataType& type, void* storage,
                         std::string initial = {});
  int declare_data_output(std::string name, const DataType& type, void* storage,
                          std::string initial = {});
  void declare_adapter(std::string name, std::string adapter_type, bool plug);
  void set_input_storage(int i, const DataType& type, void* storage);
  void set_output_storage(int i, const DataType& type, void* storage);
  BlockInterface& mutable_interface() { return cold_->interface; }

  /// Per event input, what the block type wants back with it on the hot path.
  virtual void* event_user(int /*event*/) { return nullptr; }
  void* event_input_user(int event) const { return in_hot_[event].user; }
  std::uint32_t event_input_count() const { return in_count_; }

  /// An event output that publishes nothing and has exactly one connection, in this block's
  /// resource, can be emitted by pushing one entry into `queue`: a block type may keep that next
  /// to its port (BasicBlock's EventOut does) instead of going through emit().
  struct DirectRoute {
    EventQueue* queue = nullptr;  ///< null: emit() (data, fan-out, other resources) or `silent`
    EventTarget target;
    bool silent = false;  ///< connected to nothing and publishing nothing: emitting does nothing
  };
  DirectRoute direct_route(int event_output) const;
  /// Called when the wiring or the resource changes (after finish_wiring(), set_resource()).
  virtual void routes_changed() {}

 private:
  friend class Resource;
  friend class EventOut;
  struct InWiring;
  struct OutWiring;
  struct Sample;

  // The fields every event touches, on the first cache line with the vtable pointer; the rest of
  // the block (names, interface, wiring-time tables) lives behind `cold_`.
  Resource* resource_ = nullptr;
  const InWiring* in_hot_ = nullptr;
  const OutWiring* out_hot_ = nullptr;
  std::uint32_t in_count_ = 0;
  bool samples_ = false;  ///< some event input samples a connected data input

  struct InputSlot {
    const DataType* type = nullptr;
    void* storage = nullptr;
    DataChannel* channel = nullptr;
  };
  struct OutputSlot {
    const DataType* type = nullptr;
    void* storage = nullptr;
    std::unique_ptr<DataChannel> channel;
  };
  /// One value copied on the hot path, resolved at wiring time: a plain value of 1, 2, 4 or 8
  /// bytes is copied by a move the compiler inlines (a call to memcpy costs more than the
  /// event), anything else by its type.
  struct ValueCopy {
    void* dst;
    const void* src;
    const DataType* general;  ///< null: a plain value of `size` bytes
    std::uint32_t size;
    [[gnu::always_inline]] void run() const {
      if (general != nullptr) [[unlikely]] {
        general->copy(dst, src);
        return;
      }
      switch (size) {
        case 1:
          std::memcpy(dst, src, 1);
          break;
        case 2:
          std::memcpy(dst, src, 2);
          break;
        case 4:
          std::memcpy(dst, src, 4);
          break;
        case 8:
          std::memcpy(dst, src, 8);
          break;
        default:
          std::memcpy(dst, src, size);
          break;
      }
    }
    static ValueCopy of(const DataType& type, void* dst, const void* src) {
      const bool plain = type.trivially_copyable() && type.size() <= 8;
      return {dst, src, plain ? nullptr : &type, static_cast<std::uint32_t>(type.size())};
    }
  };
  /// A data input sampled from its connection's channel.
  struct Sample {
    ValueCopy copy;  ///< channel -> input
  };
  /// A data output published into its connection's channel.
  struct Publish {
    ValueCopy copy;        ///< output -> channel
    DataChannel* channel;  ///< for its mirrors (other threads, converted copies)
  };
  struct Target {
    EventTarget target;
    ConnectionSink* remote;  ///< null: the same resource's queue
  };
  struct InWiring {
    const Sample* samples;
    std::uint32_t count;
    void* user;  ///< what the block type keeps per event input (BasicBlock: its EventIn)
  };
  struct OutWiring {
    const Publish* publishes;
    std::uint32_t publish_count;
    std::uint32_t local_count;  ///< targets in this block's resource: straight into its queue
    const EventTarget* local;
    const Target* remote;  ///< targets elsewhere, through their sinks
    std::uint32_t remote_count;
    /// Something beyond copies and pushes: a target elsewhere, or a channel with mirrors.
    bool general;
    /// Nothing to publish and one target, in this resource: one push (the common case, and a
    /// function block's whose outputs are written in place).
    bool single;
  };
  /// What no event reads: the declaration, and the wiring as the loader declares it.
  struct Cold {
    std::string name;
    std::string type_name;
    BlockInterface interface;
    int incoming_events = 0;
    std::vector<InputSlot> inputs;
    std::vector<OutputSlot> outputs;
    std::vector<std::vector<Target>> targets;  ///< per event output, while wiring
    /// One allocation holding, in this order: InWiring[inputs], OutWiring[outputs], then the
    /// Sample, Publish and Target arrays they point into (flattened by finish_wiring()).
    std::unique_ptr<std::byte[]> wiring;
  };
  std::unique_ptr<Cold> cold_;

  void emit_with_data_or_remote(const OutWiring& w);
};

}  // namespace jb::rt
