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
#include <string>
#include <vector>

#include "jointblocks/runtime/resource.hpp"

namespace jb::rt {

class BasicBlock;

/// The zero of a port's C++ type: Eigen's fixed-size types are not zeroed by `T{}`.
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
  int index() const { return index_; }

 private:
  friend class BasicBlock;
  int index_;
  std::vector<const InPort*> with_;
};

class EventOut {
 public:
  EventOut(BasicBlock& block, std::string name, std::initializer_list<const OutPort*> with = {});
  EventOut(BasicBlock& block, std::string name, std::vector<const OutPort*> with);
  int index() const { return index_; }
  /// Emits the event: publishes the WITH'd outputs, enqueues the connected inputs.
  void operator()() const;

 private:
  friend class BasicBlock;
  BasicBlock& block_;
  int index_;
  std::vector<const OutPort*> with_;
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
  T value_ = zero_value<T>();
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
  T value_ = zero_value<T>();
};

/// A generic data port (IEC ANY): its type is that of the connection; the value is a Value.
class AnyIn : public InPort {
 public:
  AnyIn(BasicBlock& block, std::string name, const DataType& generic);
  const Value& value() const { return value_; }

 private:
  friend class BasicBlock;
  Value value_;
};

class AnyOut : public OutPort {
 public:
  AnyOut(BasicBlock& block, std::string name, const DataType& generic);
  Value& value() { return value_; }
  const Value& value() const { return value_; }

 private:
  friend class BasicBlock;
  Value value_;
};

class BasicBlock : public Block {
 public:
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
  /// Internal events (timers, transports) numbered from internal_event_base().
  virtual void on_internal(int /*id*/) {}
  std::uint32_t internal_event_base() const {
    return static_cast<std::uint32_t>(event_inputs_.size());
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
  void* event_user(int event) override { return event_inputs_[static_cast<std::size_t>(event)]; }

  void on_event(int event) override {
    if (event < static_cast<int>(event_inputs_.size())) {
      on(*event_inputs_[static_cast<std::size_t>(event)]);
    } else {
      on_internal(event - static_cast<int>(event_inputs_.size()));
    }
  }

  std::vector<EventIn*> event_inputs_;
  std::vector<EventOut*> event_outputs_;
  std::vector<AnyIn*> any_inputs_;  ///< by data input index (null if not generic)
  std::vector<AnyOut*> any_outputs_;
  struct TypeGroup {
    std::vector<int> inputs;
    std::vector<int> outputs;
  };
  std::vector<TypeGroup> type_groups_;
  void propagate_type(const DataType& type, int input, int output);
  std::vector<std::pair<int, std::string>> initial_inputs_;
  std::vector<std::pair<int, std::string>> initial_outputs_;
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
      on_internal(event - static_cast<int>(event_inputs_.size()));
    }
  }
};

// ---- definitions ------------------------------------------------------------------------------

inline EventIn::EventIn(BasicBlock& block, std::string name,
                        std::initializer_list<const InPort*> with)
    : index_(block.declare_event_input(std::move(name))), with_(with) {
  block.event_inputs_.push_back(this);
}

inline EventIn::EventIn(BasicBlock& block, std::string name, std::vector<const InPort*> with)
    : index_(block.declare_event_input(std::move(name))), with_(std::move(with)) {
  block.event_inputs_.push_back(this);
}

inline EventOut::EventOut(BasicBlock& block, std::string name, std::vector<const OutPort*> with)
    : block_(block), index_(block.declare_event_output(std::move(name))), with_(std::move(with)) {
  block.event_outputs_.push_back(this);
}

inline EventOut::EventOut(BasicBlock& block, std::string name,
                          std::initializer_list<const OutPort*> with)
    : block_(block), index_(block.declare_event_output(std::move(name))), with_(with) {
  block.event_outputs_.push_back(this);
}

inline void EventOut::operator()() const {
  static_cast<Block&>(block_).emit(index_);
}

template <class T>
In<T>::In(BasicBlock& block, std::string name, std::string initial) {
  index_ = block.declare_data_input(std::move(name), type_of<T>(), &value_);
  block.any_inputs_.push_back(nullptr);
  if (!initial.empty()) block.initial_inputs_.emplace_back(index_, std::move(initial));
}

template <class T>
Out<T>::Out(BasicBlock& block, std::string name, std::string initial) {
  index_ = block.declare_data_output(std::move(name), type_of<T>(), &value_);
  block.any_outputs_.push_back(nullptr);
  if (!initial.empty()) block.initial_outputs_.emplace_back(index_, std::move(initial));
}

template <class T>
In<T>::In(BasicBlock& block, std::string name, const DataType& type, std::string initial) {
  index_ = block.declare_data_input(std::move(name), type, &value_);
  block.any_inputs_.push_back(nullptr);
  if (!initial.empty()) block.initial_inputs_.emplace_back(index_, std::move(initial));
}

template <class T>
Out<T>::Out(BasicBlock& block, std::string name, const DataType& type, std::string initial) {
  index_ = block.declare_data_output(std::move(name), type, &value_);
  block.any_outputs_.push_back(nullptr);
  if (!initial.empty()) block.initial_outputs_.emplace_back(index_, std::move(initial));
}

inline AnyIn::AnyIn(BasicBlock& block, std::string name, const DataType& generic) {
  index_ = block.declare_data_input(std::move(name), generic, nullptr);
  block.any_inputs_.push_back(this);
}

inline AnyOut::AnyOut(BasicBlock& block, std::string name, const DataType& generic) {
  index_ = block.declare_data_output(std::move(name), generic, nullptr);
  block.any_outputs_.push_back(this);
}

}  // namespace jb::rt
