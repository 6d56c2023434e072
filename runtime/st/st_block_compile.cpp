// An ST function block's code: its algorithms compiled for the instance's storage, and a
// basic FB's ECC, flattened at load time and walked where a guard decides.
#include "st_block_class.hpp"

namespace jb::st {
namespace detail {

std::string StBlock::fill_in_types(const std::string& text) const {
  std::string out;
  std::size_t at = 0;
  for (auto open = text.find("${"); open != std::string::npos; open = text.find("${", at)) {
    const auto close = text.find('}', open);
    if (close == std::string::npos) break;  // not a template: left as written
    const auto colon = text.find(':', open);
    out += text.substr(at, open - at);
    at = close + 1;
    const std::string what = text.substr(open + 2, colon - open - 2);
    const std::string port = text.substr(colon + 1, close - colon - 1);
    const int i = interface().find_data_input(port);
    const std::string type = i >= 0 ? data_input_type(i).name() : "?";
    if (what == "T")
      out += type;
    else if (type == "STRING")
      out += port;
    else
      out += type + "_TO_STRING(" + port + ")";
  }
  return out + text.substr(at);
}

Result<bool> StBlock::compile() {
  compiled_ = true;
  algorithms_.clear();
  algorithm_names_.clear();
  clear_simple_events();
  states_.clear();
  guards_.clear();
  const StType& t = *type_;
  const FbBody& body = *t.body;
  Scope scope;
  const auto& iface = interface();
  read_in_place_.resize(iface.data_inputs.size(), false);
  for (std::size_t i = 0; i < iface.data_inputs.size(); ++i) {
    const rt::DataType& dt = data_input_type(static_cast<int>(i));
    scope.add(iface.data_inputs[i].name, engine_kind(dt), data_input_storage(static_cast<int>(i)),
              &dt, read_in_place_[i]);
  }
  for (std::size_t o = 0; o < iface.data_outputs.size(); ++o) {
    const rt::DataType& dt = data_output_type(static_cast<int>(o));
    scope.add(iface.data_outputs[o].name, engine_kind(dt), data_output_storage(static_cast<int>(o)),
              &dt);
  }
  for (const auto& v : body.internals) {
    auto p = add_value(t, *v.type, v.initial, "internal variable " + v.name);
    if (!p) return p.error();
    scope.add(v.name, engine_kind(*v.type), *p, v.type);
  }
  // Algorithms, compiled for this instance's storage.
  for (const auto& a : body.algorithms) {
    auto code = compile_algorithm(t.typed_template ? fill_in_types(a.text) : a.text, scope);
    if (!code) return Error{located(a.where, "algorithm " + a.name + ": " + code.error().message)};
    algorithms_.push_back(std::move(*code));
    algorithm_names_.push_back(a.name);
  }
  auto algorithm_index = [&](const std::string& n) {
    for (std::size_t k = 0; k < body.algorithms.size(); ++k)
      if (upper(body.algorithms[k].name) == upper(n)) return static_cast<int>(k);
    return -1;
  };
  if (simple_) {
    for (std::size_t e = 0; e < t.interface.event_inputs.size(); ++e) {
      SimpleEvent x;
      x.algorithm = algorithm_index(t.interface.event_inputs[e].name);
      // A one-statement algorithm (every library function's) runs without the block loop.
      if (x.algorithm >= 0) {
        const auto& code = algorithms_[static_cast<std::size_t>(x.algorithm)].statements();
        if (code.size() == 1) x.only = code.front().get();
        x.infallible = x.only != nullptr && x.only->infallible();
        if (x.only == nullptr || !x.only->kernel(x.kernel)) x.kernel = Kernel{};
      }
      x.emits = e < t.interface.event_outputs.size();
      add_simple_event(x);
    }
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
        return Error{located(tr.where, "transition " + tr.source + " -> " + tr.destination + " [" +
                                           tr.condition + "]: " + g.error().message)};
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

void StBlock::walk(int event) {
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

void StBlock::flatten(std::size_t events) {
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

}  // namespace detail

}  // namespace jb::st
