// The block an ST function block type makes (simple and basic FBs, the library functions):
// its declaration, shared by the files that define it (st_block.cpp: building it and its events;
// st_block_typing.cpp: generic ports and ports in place; st_block_compile.cpp: its code and ECC).
// Only the hot path is defined here, where the compiler sees it whole.
#pragma once

#include <algorithm>
#include <cctype>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fb_type.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/st/program.hpp"
#include "jointblocks/st/st_block.hpp"
#include "nodes.hpp"

namespace jb::st::detail {

class StBlock final : public rt::Block {
 public:
  Result<bool> build(const StType& declared);

  bool resolve_generic_input(int i, const rt::DataType& type) override;
  bool resolve_generic_output(int i, const rt::DataType& type) override;

  int type_outputs_from_inputs() override;

  void type_inputs_from_siblings() override;

  Result<bool> finish_typing() override;

  const std::string& fault() const { return fault_; }

 protected:
  void* event_user(int event) override {
    const auto e = static_cast<std::size_t>(event);
    return simple_ && e < simple_events_.size() ? &simple_events_[e] : nullptr;
  }

  void on_event(int event) override {
    // The library functions' case, a simple FB's one-statement algorithm, alone here: every
    // other path is a call apart, so that this one saves and restores almost nothing.
    if (stopped_ | !simple_) [[unlikely]] {
      react(event);
      return;
    }
    // What this event does, kept beside its sampling table (Block::event_user): no lookups.
    const auto* e = static_cast<const SimpleEvent*>(event_input_user(event));
    if (e == nullptr || e->only == nullptr) [[unlikely]] {
      react(event);
      return;
    }
    if (e->infallible) {
      e->only->exec(unused_ctx_);  // it neither reads nor writes it
    } else {
      Ctx c;
      c.fault = &scratch_;
      e->only->exec(c);
      if (c.failed) [[unlikely]] {
        stop_in(e->algorithm);
        return;
      }
    }
    if (e->route.queue != nullptr) [[likely]] {
      e->route.queue->push(e->route.target);
    } else if (e->emits) {
      emit(event);
    }
  }

  void routes_changed() override {
    for (std::size_t k = 0; k < simple_events_.size(); ++k) {
      SimpleEvent& e = simple_events_[k];
      e.route = e.emits ? direct_route(static_cast<int>(k)) : DirectRoute{};
    }
  }

 private:
  /// Every other event: of a stopped block (nothing), of a simple FB's longer algorithm or of
  /// none, of a basic FB (its ECC from the current state).
  [[gnu::noinline]] void react(int event);

  Result<void*> add_value(const StType& t, const rt::DataType& type, const std::string& initial,
                          const std::string& what) {
    values_.emplace_back(type);
    void* p = values_.back().data();
    if (!initial.empty()) {
      if (auto err = type.parse(initial, p); !err.empty())
        return Error{t.file + ": " + t.name + ": " + what + ": " + err};
    }
    return p;
  }

  /// The inputs a generic output takes its type from: those of its own class (F_ADD's IN1 and
  /// IN2 for OUT, all ANY_MAGNITUDE; F_MUX's INs, not K), else those whose class lies inside its
  /// class (F_MOD's ANY_INT inputs for its ANY_NUM OUT); none for F_LEN's ANY_INT OUT of an
  /// ANY_STRING.
  std::vector<int> sources_of_output(std::size_t o) const;

  /// The error for inputs `a` and `b` if no implicit conversion joins their types.
  std::optional<Error> no_common_type(int a, int b) const;

  /// A built-in type's algorithm with its ports' types written in (StType::typed_template).
  std::string fill_in_types(const std::string& text) const;

  /// Ports read or written in place of their connection's value, once the block is typed and
  /// compiled and its connections are made (docs/runtime.md, "Ports in place"), so that they
  /// cost no copy per event:
  /// - an input that every event input samples (is WITH): reading the channel when the code
  ///   runs reads what sampling would have copied, as the code runs only right after an event;
  /// - an output of a simple FB whose every algorithm is one statement that cannot fault, and
  ///   whose every event that runs one publishes it: the channel then holds, after each event,
  ///   what publishing would have put there. A channel with mirrors (other threads, converted
  ///   copies) keeps its publish.
  /// The code is compiled again for the new addresses; an input it writes stays in its own
  /// storage.
  Result<bool> place_ports_in_connections();

  /// Types, once every port has one: the scope of the code, the algorithms compiled for this
  /// instance's storage, and (basic FBs) the ECC. Again when ports are placed in connections.
  Result<bool> compile();

  /// The ECC walked at run time: from a state and event whose path takes a guard (out of line:
  /// the flattened path above stays small).
  [[gnu::noinline]] void walk(int event);

  struct Action {
    int algorithm, output;
  };
  struct Transition {
    int destination = 0;
    int event = -1;
    const Condition* guard = nullptr;  ///< in guards_
  };
  struct State {
    std::vector<Action> actions;
    std::vector<Transition> transitions;
    bool eventless = false;  ///< some transition needs no event
  };

  /// What an event does from a state when no guard decides it: the ECC's steps walked once at
  /// load time (the same rules as on_event), their actions in order and the state it rests in.
  struct Flat {
    bool known = false;
    std::vector<Action> actions;
    int end = 0;
  };
  void flatten(std::size_t events);

  bool run(int a) {
    // Code::run, here where the compiler can inline it into the event: one call fewer.
    Ctx c;
    c.fault = &scratch_;
    run_block(algorithms_[static_cast<std::size_t>(a)].statements(), c);
    if (!c.failed) [[likely]]
      return true;
    stop_in(a);
    return false;
  }
  [[gnu::noinline, gnu::cold]] void stop_in(int a);
  [[gnu::noinline, gnu::cold]] void stop(const std::string& why);

  // First, on the block's first cache line: what every event reads.
  bool simple_ = false;
  bool stopped_ = false;  ///< by a fault (`fault_` says which)
  bool compiled_ = false;
  std::shared_ptr<const StType> type_;  ///< with its adapters' ports, as the instance declares it
  std::vector<const rt::DataType*> in_class_, out_class_;  ///< per port: its generic class or null
  std::string name_for_faults_;
  std::vector<std::shared_ptr<const rt::DataType>> arrays_;  ///< before values_: outlives them
  std::deque<rt::Value> values_;
  std::vector<Code> algorithms_;
  std::vector<std::string> algorithm_names_;
  /// A simple FB's reaction to one input event: its algorithm (-1: none), the algorithm's one
  /// statement if it has only one, and whether the event output of the same index follows.
  struct SimpleEvent {
    const Statement* only = nullptr;
    int algorithm = -1;
    bool emits = false;
    bool infallible = false;  ///< `only` cannot fault: no fault context to make or check
    DirectRoute route;        ///< the emitted event as one push, if it is one (routes_changed)
  };
  std::vector<SimpleEvent> simple_events_;  ///< per input event; stable once compiled
  std::vector<bool> read_in_place_;         ///< per data input: its storage is its channel's
  std::vector<State> states_;
  std::vector<std::unique_ptr<Condition>> guards_;
  std::vector<Flat> flat_;  ///< [state * event_count_ + event]
  std::size_t event_count_ = 0;
  Fault scratch_;   ///< where a run's fault goes (empty unless the block has stopped)
  Ctx unused_ctx_;  ///< passed to a statement that cannot fault
  int state_ = 0;
  std::string fault_;
};

}  // namespace jb::st::detail
