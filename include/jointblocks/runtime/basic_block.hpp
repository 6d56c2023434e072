// Basic blocks authored in C++: ports are members, declared once with their names; WITH lists
// name the member ports. No macros, no generated code.
//
//   class E_PERMIT final : public BasicBlock {
//    public:
//     In<bool> PERMIT{*this, "PERMIT"};
//     EventIn EI{*this, "EI", {&PERMIT}};
//     EventOut EO{*this, "EO"};
//     void on(const EventIn&) override { if (*PERMIT) EO(); }
//   };
#pragma once

#include <cassert>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/runtime/event_queue.hpp"
#include "jointblocks/runtime/resource.hpp"

namespace jb::rt {

class BasicBlock;

/// A port value of a cache line or more starts on one (as a channel's value does).
template <class T>
inline constexpr std::size_t port_alignment = sizeof(T) >= kCacheLine ? kCacheLine : alignof(T);

/// The zero of a port's C++ type: a type with a static Zero() (Eigen's fixed-size ones, which
/// `T{}` leaves unset) gets that.
template <class T>
T zero_value() {
  if constexpr (requires { T::Zero(); }) {
    return T::Zero();
  } else {
    return T{};
  }
}

/// Common base of data input members (for WITH lists).
class InPort {
 public:
  int index() const { return index_; }

 protected:
  int index_ = -1;
};
class OutPort {
 public:
  int index() const { return index_; }

 protected:
  int index_ = -1;
};

class EventIn {
 public:
  EventIn(BasicBlock& block, std::string name, std::initializer_list<const InPort*> with = {});
  EventIn(BasicBlock& block, std::string name, std::vector<const InPort*> with);
  int index() const { return static_cast<int>(index_); }

 private:
  friend class BasicBlock;
  // Only the index: an EventIn lies among the block's hot members, its WITH list is kept with
  // the block's declaration.
  std::uint32_t index_;
};

class EventOut {
 public:
  EventOut(BasicBlock& block, std::string name, std::initializer_list<const OutPort*> with = {});
  EventOut(BasicBlock& block, std::string name, std::vector<const OutPort*> with);
  int index() const { return static_cast<int>(index_); }
  /// True when emitting is one push into this resource's queue (one local connection, no data):
  /// the route the last wiring or resource change gave it.
  bool direct() const { return queue_ != nullptr; }
  /// Emits the event: publishes the WITH'd outputs, enqueues the connected inputs.
  void operator()() const {
    // The common case (one connection in this resource, no data) is one push into the queue;
    // the rest (data, fan-out, other resources, nothing connected) goes through Block::emit.
    if (queue_ != nullptr) [[likely]] {
      queue_->push(EventTarget{target_block_, target_event_});
    } else if (!silent_) {
      emit_general();
    }
  }

 private:
  friend class BasicBlock;
  void emit_general() const;
  // The direct route (Block::DirectRoute), refreshed by BasicBlock::routes_changed().
  Block* target_block_ = nullptr;
  std::uint32_t target_event_ = 0;
  std::uint32_t index_;
  EventQueue* queue_ = nullptr;
  BasicBlock* block_;
  bool silent_ = false;
};

template <class T>
class In : public InPort {
 public:
  In(BasicBlock& block, std::string name, std::string initial = {});
  /// With an IEC type other than T's own (WSTRING in a std::string, say).
  In(BasicBlock& block, std::string name, const DataType& type, std::string initial);
  const T& operator*() const { return value_; }
  const T* operator->() const { return &value_; }
  operator const T&() const { return value_; }  // NOLINT(google-explicit-constructor)

 private:
  alignas(port_alignment<T>) T value_ = zero_value<T>();
};

template <class T>
class Out : public OutPort {
 public:
  Out(BasicBlock& block, std::string name, std::string initial = {});
  Out(BasicBlock& block, std::string name, const DataType& type, std::string initial);
  Out& operator=(const T& v) {
    value_ = v;
    return *this;
  }
  T& operator*() { return value_; }
  const T& operator*() const { return value_; }
  T* operator->() { return &value_; }
  operator const T&() const { return value_; }  // NOLINT(google-explicit-constructor)

 private:
  alignas(port_alignment<T>) T value_ = zero_value<T>();
};

/// A generic data port (IEC ANY): its type is that of the connection; the value is a Value.
class AnyIn : public InPort {
 public:
  AnyIn(BasicBlock& block, std::string name, const DataType& generic);
  const Value& value() const { return value_; }

 private:
  friend class BasicBlock;
  const DataType* generic_;  ///< what it may become (ANY_BIT, ANY_NUM, ...)
  Value value_;
};

class AnyOut : public OutPort {
 public:
  AnyOut(BasicBlock& block, std::string name, const DataType& generic);
  Value& value() { return value_; }
  const Value& value() const { return value_; }

 private:
  friend class BasicBlock;
  const DataType* generic_;
  Value value_;
};

class BasicBlock : public Block {
 public:
  BasicBlock();
  ~BasicBlock() override;
  /// Called once by the type registry after construction: resolves WITH lists and parses the
  /// declared initial values. Returns a message for a bad declaration (a programming error).
  std::string complete_declaration();
  bool resolve_generic_input(int i, const DataType& type) override;
  bool resolve_generic_output(int i, const DataType& type) override;

 protected:
  /// The reaction to an event input (data already sampled).
  virtual void on(const EventIn& event) = 0;
  /// Generic ports that always have one type (F_EQ's IN1 and IN2): typing one types all.
  void same_type(std::initializer_list<const InPort*> inputs,
                 std::initializer_list<const OutPort*> outputs = {});
  void same_type(std::span<const InPort* const> inputs, std::span<const OutPort* const> outputs);
  /// Internal events (timers, transports) numbered from internal_event_base().
  virtual void on_internal(int /*id*/) {}
  std::uint32_t internal_event_base() const {
    return static_cast<std::uint32_t>(decl_->event_inputs.size());
  }

 private:
  template <class T>
  friend class In;
  template <class T>
  friend class Out;
  friend class EventIn;
  friend class EventOut;
  friend class AnyIn;
  friend class AnyOut;

  template <class Derived>
  friend class Basic;
  void* event_user(int event) override {
    return decl_->event_inputs[static_cast<std::size_t>(event)];
  }
  void routes_changed() override;

  // The general form reads the declaration (Basic<Derived> reads the per-event table instead).
  void on_event(int event) override {
    const auto n = decl_->event_inputs.size();
    if (static_cast<std::size_t>(event) < n) {
      on(*decl_->event_inputs[static_cast<std::size_t>(event)]);
    } else {
      on_internal(event - static_cast<int>(n));
    }
  }

  /// The declaration the port members make, read when wiring (not by events).
  struct Declaration {
    std::vector<EventIn*> event_inputs;
    std::vector<std::vector<const InPort*>> input_with;  ///< per event input
    std::vector<EventOut*> event_outputs;
    std::vector<std::vector<const OutPort*>> output_with;  ///< per event output
    std::vector<AnyIn*> any_inputs;  ///< by data input index (null if not generic)
    std::vector<AnyOut*> any_outputs;
    struct TypeGroup {
      std::vector<int> inputs;
      std::vector<int> outputs;
    };
    std::vector<TypeGroup> type_groups;
    std::vector<std::pair<int, std::string>> initial_inputs;
    std::vector<std::pair<int, std::string>> initial_outputs;
  };
  std::unique_ptr<Declaration> decl_;
  void propagate_type(const DataType& type, int input, int output);
};

/// The same with one virtual call less per event: `class E_SPLIT final : public Basic<E_SPLIT>`
/// calls E_SPLIT::on directly (the event hot path's choice; BasicBlock works as well).
template <class Derived>
class Basic : public BasicBlock {
 private:
  void on_event(int event) final {
    if (static_cast<std::uint32_t>(event) < event_input_count()) [[likely]] {
      static_cast<Derived*>(this)->Derived::on(
          *static_cast<const EventIn*>(event_input_user(event)));
    } else {
      on_internal(event - static_cast<int>(event_input_count()));
    }
  }
};

// ---- definitions ------------------------------------------------------------------------------

inline EventIn::EventIn(BasicBlock& block, std::string name,
                        std::initializer_list<const InPort*> with)
    : index_(static_cast<std::uint32_t>(block.declare_event_input(std::move(name)))) {
  block.decl_->event_inputs.push_back(this);
  block.decl_->input_with.emplace_back(with);
}

inline EventIn::EventIn(BasicBlock& block, std::string name, std::vector<const InPort*> with)
    : index_(static_cast<std::uint32_t>(block.declare_event_input(std::move(name)))) {
  block.decl_->event_inputs.push_back(this);
  block.decl_->input_with.push_back(std::move(with));
}

inline EventOut::EventOut(BasicBlock& block, std::string name, std::vector<const OutPort*> with)
    : index_(static_cast<std::uint32_t>(block.declare_event_output(std::move(name)))),
      block_(&block) {
  block.decl_->event_outputs.push_back(this);
  block.decl_->output_with.push_back(std::move(with));
}

inline EventOut::EventOut(BasicBlock& block, std::string name,
                          std::initializer_list<const OutPort*> with)
    : index_(static_cast<std::uint32_t>(block.declare_event_output(std::move(name)))),
      block_(&block) {
  block.decl_->event_outputs.push_back(this);
  block.decl_->output_with.emplace_back(with);
}

inline void EventOut::emit_general() const {
  static_cast<Block*>(block_)->emit(static_cast<int>(index_));
}

template <class T>
In<T>::In(BasicBlock& block, std::string name, std::string initial) {
  index_ = block.declare_data_input(std::move(name), type_of<T>(), &value_);
  block.decl_->any_inputs.push_back(nullptr);
  if (!initial.empty()) block.decl_->initial_inputs.emplace_back(index_, std::move(initial));
}

template <class T>
Out<T>::Out(BasicBlock& block, std::string name, std::string initial) {
  index_ = block.declare_data_output(std::move(name), type_of<T>(), &value_);
  block.decl_->any_outputs.push_back(nullptr);
  if (!initial.empty()) block.decl_->initial_outputs.emplace_back(index_, std::move(initial));
}

template <class T>
In<T>::In(BasicBlock& block, std::string name, const DataType& type, std::string initial) {
  index_ = block.declare_data_input(std::move(name), type, &value_);
  block.decl_->any_inputs.push_back(nullptr);
  if (!initial.empty()) block.decl_->initial_inputs.emplace_back(index_, std::move(initial));
}

template <class T>
Out<T>::Out(BasicBlock& block, std::string name, const DataType& type, std::string initial) {
  index_ = block.declare_data_output(std::move(name), type, &value_);
  block.decl_->any_outputs.push_back(nullptr);
  if (!initial.empty()) block.decl_->initial_outputs.emplace_back(index_, std::move(initial));
}

inline AnyIn::AnyIn(BasicBlock& block, std::string name, const DataType& generic)
    : generic_(&generic) {
  index_ = block.declare_data_input(std::move(name), generic, nullptr);
  block.decl_->any_inputs.push_back(this);
}

inline AnyOut::AnyOut(BasicBlock& block, std::string name, const DataType& generic)
    : generic_(&generic) {
  index_ = block.declare_data_output(std::move(name), generic, nullptr);
  block.decl_->any_outputs.push_back(this);
}

}  // namespace jb::rt
