#include "jointblocks/st/st_block.hpp"

#include <algorithm>
#include <cctype>
#include <deque>
#include <map>
#include <optional>

#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/st/program.hpp"
#include "nodes.hpp"

namespace jb::st {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

int find_name(const std::vector<rt::EventPortInfo>& ports, const std::string& name) {
  for (std::size_t k = 0; k < ports.size(); ++k)
    if (upper(ports[k].name) == upper(name)) return static_cast<int>(k);
  return -1;
}

std::string located(const rt::SourceLocation& w, const std::string& what) {
  return w.file + ":" + std::to_string(w.line) + ": " + what;
}

/// A transition's condition split: its event (empty: none) and its guard (empty: none; "1" is
/// none).
struct SplitCondition {
  std::string event, guard;
};
SplitCondition split(const std::string& condition, const rt::BlockInterface& iface) {
  const std::string c = trim(condition);
  const auto open = c.find('[');
  if (open != std::string::npos && c.back() == ']') {
    const std::string head = trim(c.substr(0, open));
    if (find_name(iface.event_inputs, head) >= 0)
      return {head, trim(c.substr(open + 1, c.size() - open - 2))};
  }
  if (find_name(iface.event_inputs, c) >= 0) return {c, {}};
  // The older files' form, `EI&guard` (FORTE's own E_PERMIT: "EI&PERMIT"): an event input, then
  // '&' and the guard. Names are unique in an interface, so a leading event name is the event.
  if (const auto amp = c.find('&'); amp != std::string::npos) {
    const std::string head = trim(c.substr(0, amp));
    if (find_name(iface.event_inputs, head) >= 0) return {head, trim(c.substr(amp + 1))};
  }
  if (c == "1" || upper(c) == "TRUE") return {};
  return {{}, c};
}

/// The interface with its plugs' and sockets' ports added as "Name.Port": the names its ECC
/// and algorithms use (`ATimeOut.START`, `ATimeOut.DT`) and connections reach.
Result<rt::BlockInterface> with_adapter_ports(const StType& t) {
  rt::BlockInterface iface = t.interface;
  std::size_t k = 0;
  for (const auto* list : {&t.interface.plugs, &t.interface.sockets}) {
    for (const rt::AdapterPortInfo& a : *list) {
      if (k >= t.adapters.size() || !t.adapters[k] ||
          upper(t.adapters[k]->name) != upper(a.adapter_type))
        return Error{t.file + ": " + t.name + ": " + (a.plug ? "plug " : "socket ") + a.name +
                     ": its adapter type " + a.adapter_type + " is not known"};
      rt::add_adapter_ports(iface, a, *t.adapters[k++]);
    }
  }
  return iface;
}

}  // namespace

Result<bool> check_type(const StType& type) {
  auto expanded = with_adapter_ports(type);
  if (!expanded) return expanded.error();
  StType t = type;
  t.interface = std::move(*expanded);
  const FbBody& b = *t.body;
  for (const auto& a : b.algorithms)
    if (a.language != "ST")
      return Error{located(a.where, "algorithm " + a.name + " is in " + a.language +
                                        ": only Structured Text runs here")};
  auto algorithm = [&](const std::string& n) {
    return std::any_of(b.algorithms.begin(), b.algorithms.end(),
                       [&](const FbBody::Algorithm& a) { return upper(a.name) == upper(n); });
  };
  if (b.simple) {
    for (const auto& e : t.interface.event_inputs)
      if (!algorithm(e.name))
        return Error{t.file + ": " + t.name + ": the simple FB has no algorithm for its event " +
                     e.name};
    return true;
  }
  if (b.states.empty()) return Error{t.file + ": " + t.name + ": the ECC has no state"};
  std::map<std::string, int> index;
  for (std::size_t k = 0; k < b.states.size(); ++k) {
    if (!index.emplace(b.states[k].name, static_cast<int>(k)).second)
      return Error{located(b.states[k].where, "state '" + b.states[k].name + "' twice")};
    for (const auto& a : b.states[k].actions) {
      if (!a.algorithm.empty() && !algorithm(a.algorithm))
        return Error{located(b.states[k].where, "state '" + b.states[k].name + "': no algorithm '" +
                                                    a.algorithm + "'")};
      if (!a.output.empty() && find_name(t.interface.event_outputs, a.output) < 0)
        return Error{located(b.states[k].where, "state '" + b.states[k].name +
                                                    "': no event output '" + a.output + "'")};
    }
  }
  // Always-true transitions (no event, no guard) must not close a loop: it would never end.
  std::vector<std::vector<int>> always(b.states.size());
  for (const auto& tr : b.transitions) {
    for (const std::string* s : {&tr.source, &tr.destination})
      if (!index.count(*s)) return Error{located(tr.where, "no state '" + *s + "'")};
    const SplitCondition c = split(tr.condition, t.interface);
    if (c.event.empty() && c.guard.empty())
      always[static_cast<std::size_t>(index[tr.source])].push_back(index[tr.destination]);
  }
  std::vector<int> mark(b.states.size(), 0);  // 0 new, 1 on the path, 2 done
  std::vector<int> path;
  std::function<std::optional<std::string>(int)> visit = [&](int s) -> std::optional<std::string> {
    mark[static_cast<std::size_t>(s)] = 1;
    path.push_back(s);
    for (int d : always[static_cast<std::size_t>(s)]) {
      if (mark[static_cast<std::size_t>(d)] == 1) {
        std::string loop;
        auto from = std::find(path.begin(), path.end(), d);
        for (auto it = from; it != path.end(); ++it)
          loop += b.states[static_cast<std::size_t>(*it)].name + " -> ";
        return loop + b.states[static_cast<std::size_t>(d)].name;
      }
      if (mark[static_cast<std::size_t>(d)] == 0)
        if (auto l = visit(d)) return l;
    }
    path.pop_back();
    mark[static_cast<std::size_t>(s)] = 2;
    return std::nullopt;
  };
  for (std::size_t s = 0; s < b.states.size(); ++s)
    if (mark[s] == 0)
      if (auto l = visit(static_cast<int>(s)))
        return Error{t.file + ": " + t.name + ": the ECC's transitions " + *l +
                     " are always true: a loop that never ends"};
  return true;
}

namespace {

class StBlock final : public rt::Block {
 public:
  Result<bool> build(const StType& declared) {
    auto expanded = with_adapter_ports(declared);
    if (!expanded) return expanded.error();
    StType t = declared;
    t.interface = std::move(*expanded);
    for (const auto* list : {&t.interface.plugs, &t.interface.sockets})
      for (const rt::AdapterPortInfo& a : *list) declare_adapter(a.name, a.adapter_type, a.plug);
    const FbBody& body = *t.body;
    simple_ = body.simple;
    arrays_ = t.arrays;
    name_for_faults_ = t.name;
    // Ports and variables: storage per value (a deque keeps their addresses).
    Scope scope;
    auto add_value = [&](const rt::DataType& type, const std::string& initial,
                         const std::string& what) -> Result<void*> {
      values_.emplace_back(type);
      void* p = values_.back().data();
      if (!initial.empty()) {
        if (auto err = type.parse(initial, p); !err.empty())
          return Error{t.file + ": " + t.name + ": " + what + ": " + err};
      }
      return p;
    };
    for (const auto& in : t.interface.data_inputs) {
      auto p = add_value(*in.type, in.initial, "input " + in.name);
      if (!p) return p.error();
      declare_data_input(in.name, *in.type, *p, in.initial);
      scope.add(in.name, engine_kind(*in.type), *p, in.type);
    }
    for (const auto& out : t.interface.data_outputs) {
      auto p = add_value(*out.type, out.initial, "output " + out.name);
      if (!p) return p.error();
      declare_data_output(out.name, *out.type, *p, out.initial);
      scope.add(out.name, engine_kind(*out.type), *p, out.type);
    }
    for (const auto& v : body.internals) {
      auto p = add_value(*v.type, v.initial, "internal variable " + v.name);
      if (!p) return p.error();
      scope.add(v.name, engine_kind(*v.type), *p, v.type);
    }
    for (const auto& e : t.interface.event_inputs) declare_event_input(e.name, e.with);
    for (const auto& e : t.interface.event_outputs) declare_event_output(e.name, e.with);
    // Algorithms, compiled for this instance's storage.
    for (const auto& a : body.algorithms) {
      auto code = compile_algorithm(a.text, scope);
      if (!code)
        return Error{located(a.where, "algorithm " + a.name + ": " + code.error().message)};
      algorithms_.push_back(std::move(*code));
      algorithm_names_.push_back(a.name);
    }
    auto algorithm_index = [&](const std::string& n) {
      for (std::size_t k = 0; k < body.algorithms.size(); ++k)
        if (upper(body.algorithms[k].name) == upper(n)) return static_cast<int>(k);
      return -1;
    };
    if (simple_) {
      for (const auto& e : t.interface.event_inputs)
        event_algorithm_.push_back(algorithm_index(e.name));
      return true;
    }
    std::map<std::string, int> index;
    for (std::size_t k = 0; k < body.states.size(); ++k)
      index[body.states[k].name] = static_cast<int>(k);
    states_.resize(body.states.size());
    for (std::size_t k = 0; k < body.states.size(); ++k) {
      for (const auto& a : body.states[k].actions)
        states_[k].actions.push_back(
            {a.algorithm.empty() ? -1 : algorithm_index(a.algorithm),
             a.output.empty() ? -1 : find_name(t.interface.event_outputs, a.output)});
    }
    for (const auto& tr : body.transitions) {
      const SplitCondition c = split(tr.condition, t.interface);
      Transition x;
      x.destination = index.at(tr.destination);
      x.event = c.event.empty() ? -1 : find_name(t.interface.event_inputs, c.event);
      if (!c.guard.empty()) {
        auto g = compile_condition(c.guard, scope);
        if (!g)
          return Error{located(tr.where, "transition " + tr.source + " -> " + tr.destination +
                                             " [" + tr.condition + "]: " + g.error().message)};
        guards_.push_back(std::make_unique<Condition>(std::move(*g)));
        x.guard = guards_.back().get();
      }
      State& from = states_[static_cast<std::size_t>(index.at(tr.source))];
      from.eventless = from.eventless || x.event < 0;
      from.transitions.push_back(x);
    }
    flatten(t.interface.event_inputs.size());
    return true;
  }

  const std::string& fault() const { return fault_; }

 protected:
  void on_event(int event) override {
    if (!fault_.empty()) return;  // stopped by a fault
    if (simple_) {
      const int a = event_algorithm_[static_cast<std::size_t>(event)];
      if (a >= 0 && !run(a)) return;
      if (event < static_cast<int>(interface().event_outputs.size())) emit(event);
      return;
    }
    const Flat& f =
        flat_[static_cast<std::size_t>(state_) * event_count_ + static_cast<std::size_t>(event)];
    if (!f.known) [[unlikely]] {
      walk(event);
      return;
    }
    // What this event does from this state is known: no transition to evaluate.
    for (const Action& a : f.actions) {
      if (a.algorithm >= 0 && !run(a.algorithm)) [[unlikely]]
        return;
      if (a.output >= 0) emit(a.output);
    }
    state_ = f.end;
  }

 private:
  /// The ECC walked at run time: from a state and event whose path takes a guard (out of line:
  /// the flattened path above stays small).
  [[gnu::noinline]] void walk(int event) {
    bool pending = true;  // the event, until a transition takes it
    for (int steps = 0;; ++steps) {
      const State& s = states_[static_cast<std::size_t>(state_)];
      const Transition* taken = nullptr;
      // With the event taken, a state whose transitions all wait for an event is where the
      // ECC rests.
      if (!pending && !s.eventless) return;
      for (const Transition& t : s.transitions) {
        if (t.event >= 0 && !(pending && t.event == event)) continue;
        if (t.guard) {
          const bool holds = t.guard->eval(scratch_);
          if (!scratch_.message.empty()) [[unlikely]] {
            stop("a transition's guard: " + scratch_.message);
            return;
          }
          if (!holds) continue;
        }
        taken = &t;
        break;
      }
      if (!taken) return;
      if (steps >= kMaxTransitions) {
        stop("more than " + std::to_string(kMaxTransitions) +
             " transitions for one event (a loop of transitions?)");
        return;
      }
      if (taken->event >= 0) pending = false;
      state_ = taken->destination;
      for (const Action& a : states_[static_cast<std::size_t>(state_)].actions) {
        if (a.algorithm >= 0 && !run(a.algorithm)) return;
        if (a.output >= 0) emit(a.output);
      }
    }
  }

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
  void flatten(std::size_t events) {
    event_count_ = events;
    flat_.assign(states_.size() * events, Flat{});
    for (std::size_t s = 0; s < states_.size(); ++s) {
      for (std::size_t e = 0; e < events; ++e) {
        Flat f;
        int at = static_cast<int>(s);
        bool pending = true, guarded = false;
        int steps = 0;
        for (; steps <= kMaxTransitions; ++steps) {
          const State& st = states_[static_cast<std::size_t>(at)];
          if (!pending && !st.eventless) break;
          const Transition* taken = nullptr;
          for (const Transition& t : st.transitions) {
            if (t.event >= 0 && !(pending && t.event == static_cast<int>(e))) continue;
            if (t.guard)
              guarded = true;
            else
              taken = &t;
            break;
          }
          if (guarded || !taken) break;
          if (taken->event >= 0) pending = false;
          at = taken->destination;
          const auto& acts = states_[static_cast<std::size_t>(at)].actions;
          f.actions.insert(f.actions.end(), acts.begin(), acts.end());
        }
        // A guard on the way, or a loop past the limit: on_event walks it (and reports it).
        f.known = !guarded && steps <= kMaxTransitions;
        f.end = at;
        flat_[s * events + e] = std::move(f);
      }
    }
  }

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
  [[gnu::noinline, gnu::cold]] void stop_in(int a) {
    stop("algorithm " + algorithm_names_[static_cast<std::size_t>(a)] + ", line " +
         std::to_string(scratch_.line) + ": " + scratch_.message);
  }
  [[gnu::noinline, gnu::cold]] void stop(const std::string& why) {
    // Once, then never again: the block is stopped (not the hot path any more).
    fault_ = why;
    log::error(name() + " (" + name_for_faults_ + "): " + why + "; the block stops");
  }

  bool simple_ = false;
  std::string name_for_faults_;
  std::vector<std::shared_ptr<const rt::DataType>> arrays_;  ///< before values_: outlives them
  std::deque<rt::Value> values_;
  std::vector<Code> algorithms_;
  std::vector<std::string> algorithm_names_;
  std::vector<int> event_algorithm_;  ///< simple FB: per input event
  std::vector<State> states_;
  std::vector<std::unique_ptr<Condition>> guards_;
  std::vector<Flat> flat_;  ///< [state * event_count_ + event]
  std::size_t event_count_ = 0;
  Fault scratch_;  ///< where a run's fault goes (empty unless the block has stopped)
  int state_ = 0;
  std::string fault_;
};

}  // namespace

Result<std::unique_ptr<rt::Block>> make_block(const StType& type) {
  auto b = std::make_unique<StBlock>();
  if (auto r = b->build(type); !r) return r.error();
  return std::unique_ptr<rt::Block>(std::move(b));
}

const std::string* st_fault(const rt::Block& block) {
  const auto* b = dynamic_cast<const StBlock*>(&block);
  return b ? &b->fault() : nullptr;
}

}  // namespace jb::st
