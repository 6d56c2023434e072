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
#include <span>
#include <string>
#include <vector>

#include "fb_type.hpp"
#include "jointblocks/runtime/event_queue.hpp"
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
    return simple_ && e < event_inputs_ ? &simple_events()[e] : nullptr;
  }

  void on_event(int event) override {
    // The library functions' case alone here: a simple FB with one input event (kept in the
    // block itself), its one statement that cannot fault, one event pushed into an empty
    // queue. Every other case is a call apart (react), so that this one saves nothing. The
    // push first: the event it queues runs after this one returns, the statement done by then,
    // and the statement is then a tail call.
    if (event == 0 && first_event_.fast &&
        first_event_.queue->push_if_empty({first_event_.target_block, first_event_.target_event}))
        [[likely]] {
      first_event_.kernel.run(first_event_.kernel);
      return;
    }
    react(event);
  }

  void routes_changed() override {
    for (std::size_t k = 0; k < event_inputs_; ++k) {
      SimpleEvent& e = simple_events()[k];
      e.route = e.emits ? direct_route(static_cast<int>(k)) : DirectRoute{};
      e.queue = e.route.queue;
      e.target_block = e.route.target.block;
      e.target_event = e.route.target.event;
      e.fast = !stopped_ && e.kernel.run != nullptr && e.route.queue != nullptr;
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

  /// Ports that are their connection's value (docs/runtime.md, "Ports in place"), so that they
  /// cost no copy per event:
  /// - an output of a simple FB whose every algorithm is one statement that cannot fault, and
  ///   whose every event that runs one publishes it, once the block is typed and compiled: its
  ///   connection keeps its value in the port's storage (DataChannel::relocate), where after
  ///   each event publishing would have put the same. A channel with mirrors (other threads,
  ///   converted copies) keeps its publish;
  /// - then, every block typed, an input that every event input samples (is WITH) is read from
  ///   its connection: reading it when the code runs reads what sampling would have copied, as
  ///   the code runs only right after an event. The code is compiled again for the new
  ///   addresses; an input it writes keeps its own storage.
  void place_outputs_in_connections();
  /// Before the code is compiled: the first plain ports no connection feeds (outputs, then
  /// inputs with no connection: parameters) moved into near_, the block's own first line.
  void move_ports_near();
  Result<bool> place_inputs_in_connections() override;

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

  /// A simple FB's reaction to one input event: its algorithm (-1: none), the algorithm's one
  /// statement if it has only one, and whether the event output of the same index follows.
  struct SimpleEvent {
    // What on_event's own case reads, first: 56 bytes, the block's second cache line.
    Kernel kernel;                      ///< `only`'s, if it has that form (kernel.run null if not)
    rt::EventQueue* queue = nullptr;    ///< the route's (DirectRoute), if the event is one push
    rt::Block* target_block = nullptr;  ///< and where it goes
    std::uint32_t target_event = 0;
    /// `only` as a Kernel, then one push, and the block runs (routes_changed, stop).
    bool fast = false;
    DirectRoute route;  ///< the emitted event's route (routes_changed)
    const Statement* only = nullptr;
    int algorithm = -1;
    bool emits = false;
    bool infallible = false;  ///< `only` cannot fault (its outputs may be in place)
  };
  // First, right after the block's own fields, on the two lines an event reads: the first few
  // plain values, and the SimpleEvent of a block with one input event (every library function).
  /// The first plain values of 8 bytes or less of ports no connection feeds (an output, an
  /// input with a parameter: F_ADD's OUT and IN2 := 1), on the block's first line; the rest are
  /// in values_.
  static constexpr std::size_t kNear = 2;
  std::uint64_t near_[kNear] = {};
  SimpleEvent first_event_;  ///< the only one of a block with one input event
  std::size_t near_used_ = 0;
  std::vector<SimpleEvent> more_events_;  ///< a block with several input events: all of them
  std::size_t event_inputs_ = 0;          ///< how many SimpleEvents there are
  std::span<SimpleEvent> simple_events() {
    return {event_inputs_ == 1 ? &first_event_ : more_events_.data(), event_inputs_};
  }
  std::span<const SimpleEvent> simple_events() const {
    return {event_inputs_ == 1 ? &first_event_ : more_events_.data(), event_inputs_};
  }
  void add_simple_event(const SimpleEvent& e) {
    if (event_inputs_ == 0) {
      first_event_ = e;
    } else {
      if (event_inputs_ == 1) {
        more_events_.push_back(first_event_);
        first_event_ = SimpleEvent{};  // no longer read (simple_events() are more_events_)
      }
      more_events_.push_back(e);
    }
    ++event_inputs_;
  }
  void clear_simple_events() {
    event_inputs_ = 0;
    more_events_.clear();
  }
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
  std::vector<bool> read_in_place_;  ///< per data input: its storage is its channel's
  std::vector<State> states_;
  std::vector<std::unique_ptr<Condition>> guards_;
  std::vector<Flat> flat_;  ///< [state * event_count_ + event]
  std::size_t event_count_ = 0;
  Fault scratch_;  ///< where a run's fault goes (empty unless the block has stopped)
  int state_ = 0;
  std::string fault_;
};

}  // namespace jb::st::detail
