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

#include "fb_type.hpp"

namespace jb::st {

namespace {

class StBlock final : public rt::Block {
 public:
  Result<bool> build(const StType& declared) {
    auto expanded = with_adapter_ports(declared);
    if (!expanded) return expanded.error();
    auto t = std::make_shared<StType>(declared);
    t->interface = std::move(*expanded);
    for (const auto* list : {&t->interface.plugs, &t->interface.sockets})
      for (const rt::AdapterPortInfo& a : *list) declare_adapter(a.name, a.adapter_type, a.plug);
    simple_ = t->body->simple;
    arrays_ = t->arrays;
    name_for_faults_ = t->name;
    // Ports: storage per value (a deque keeps their addresses). A generic port (ANY_NUM...) has
    // none until wiring types it (resolve_generic_*; docs/runtime.md, "Generic ports").
    bool generic = false;
    for (const auto& in : t->interface.data_inputs) {
      in_class_.push_back(in.type->is_any() ? in.type : nullptr);
      if (in.type->is_any()) {
        generic = true;
        declare_data_input(in.name, *in.type, nullptr, in.initial);
        continue;
      }
      auto p = add_value(*t, *in.type, in.initial, "input " + in.name);
      if (!p) return p.error();
      declare_data_input(in.name, *in.type, *p, in.initial);
    }
    for (const auto& out : t->interface.data_outputs) {
      out_class_.push_back(out.type->is_any() ? out.type : nullptr);
      if (out.type->is_any()) {
        generic = true;
        declare_data_output(out.name, *out.type, nullptr, out.initial);
        continue;
      }
      auto p = add_value(*t, *out.type, out.initial, "output " + out.name);
      if (!p) return p.error();
      declare_data_output(out.name, *out.type, *p, out.initial);
    }
    for (const auto& e : t->interface.event_inputs) declare_event_input(e.name, e.with);
    for (const auto& e : t->interface.event_outputs) declare_event_output(e.name, e.with);
    type_ = std::move(t);
    if (generic) return true;  // compiled by finish_typing(), once the ports have their types
    return compile();
  }

  bool resolve_generic_input(int i, const rt::DataType& type) override {
    const rt::DataType* cls = in_class_[static_cast<std::size_t>(i)];
    if (!cls || !data_input_type(i).is_any()) return Block::resolve_generic_input(i, type);
    if (!cls->accepts(type)) return false;
    const auto& port = interface().data_inputs[static_cast<std::size_t>(i)];
    auto p = add_value(*type_, type, port.initial, "input " + port.name);
    if (!p) return false;
    set_input_storage(i, type, *p);
    return true;
  }
  bool resolve_generic_output(int i, const rt::DataType& type) override {
    const rt::DataType* cls = out_class_[static_cast<std::size_t>(i)];
    if (!cls || !data_output_type(i).is_any()) return Block::resolve_generic_output(i, type);
    if (!cls->accepts(type)) return false;
    const auto& port = interface().data_outputs[static_cast<std::size_t>(i)];
    auto p = add_value(*type_, type, port.initial, "output " + port.name);
    if (!p) return false;
    set_output_storage(i, type, *p);
    return true;
  }

  int type_outputs_from_inputs() override {
    int typed = 0;
    for (std::size_t o = 0; o < out_class_.size(); ++o) {
      if (!out_class_[o] || !data_output_type(static_cast<int>(o)).is_any()) continue;
      const auto from = sources_of_output(o);
      if (from.empty()) continue;
      const rt::DataType* common = nullptr;
      bool open = false;
      for (int i : from) {
        const rt::DataType& it = data_input_type(i);
        if (it.is_any()) open = true;
        if (open) break;
        common = common ? wider_of(*common, it) : &it;
        if (!common) break;
      }
      if (open || !common) continue;  // wait for the inputs; a mix is finish_typing()'s error
      if (resolve_generic_output(static_cast<int>(o), *common)) ++typed;
    }
    return typed;
  }

  void type_inputs_from_siblings() override {
    if (type_->open_inputs) return;  // its inputs are each of its own type (APPEND_STRING)
    for (std::size_t i = 0; i < in_class_.size(); ++i) {
      if (!in_class_[i] || !data_input_type(static_cast<int>(i)).is_any()) continue;
      const rt::DataType* common = nullptr;
      for (std::size_t k = 0; k < in_class_.size(); ++k) {
        if (k == i || in_class_[k] != in_class_[i]) continue;
        const rt::DataType& kt = data_input_type(static_cast<int>(k));
        if (kt.is_any()) continue;
        common = common ? wider_of(*common, kt) : &kt;
        if (!common) break;
      }
      // None typed: an output this input gives its type to, typed from downstream (F_MUX_2's
      // OUT into a BOOL makes its open INs BOOL, as FORTE's one type for them all).
      for (std::size_t o = 0; !common && o < out_class_.size(); ++o) {
        if (!out_class_[o] || data_output_type(static_cast<int>(o)).is_any()) continue;
        const auto from = sources_of_output(o);
        if (std::find(from.begin(), from.end(), static_cast<int>(i)) != from.end())
          common = &data_output_type(static_cast<int>(o));
      }
      if (common) resolve_generic_input(static_cast<int>(i), *common);
    }
  }

  Result<bool> finish_typing() override {
    if (compiled_) return true;
    const auto& iface = interface();
    type_inputs_from_siblings();  // again: literals typed since may type their siblings
    for (std::size_t i = 0; i < in_class_.size(); ++i)
      if (in_class_[i] && data_input_type(static_cast<int>(i)).is_any())
        resolve_generic_input(static_cast<int>(i), type_->open_inputs
                                                       ? *type_->open_inputs
                                                       : generic_default(*in_class_[i]));
    if (type_->one_type_per_class) {
      for (std::size_t a = 0; a < in_class_.size(); ++a)
        for (std::size_t b = a + 1; b < in_class_.size(); ++b)
          if (in_class_[a] && in_class_[a] == in_class_[b])
            if (auto e = no_common_type(static_cast<int>(a), static_cast<int>(b))) return *e;
    }
    type_outputs_from_inputs();
    for (std::size_t o = 0; o < out_class_.size(); ++o) {
      if (!out_class_[o] || !data_output_type(static_cast<int>(o)).is_any()) continue;
      // Its inputs have no common type (BOOL and INT), or none gives it one (F_LEN's OUT).
      const auto from = sources_of_output(o);
      for (std::size_t a = 0; a < from.size(); ++a)
        for (std::size_t b = a + 1; b < from.size(); ++b)
          if (auto e = no_common_type(from[a], from[b])) return *e;
      resolve_generic_output(static_cast<int>(o), generic_default(*out_class_[o]));
    }
    // A port a type could not be given (its initial value is no literal of it): said, not run.
    for (std::size_t i = 0; i < in_class_.size(); ++i)
      if (in_class_[i] && data_input_type(static_cast<int>(i)).is_any())
        return Error{"block '" + name() + "' (" + type_name() + "): input " +
                     iface.data_inputs[i].name + " (" + in_class_[i]->name() +
                     ") takes no type: its initial value '" + iface.data_inputs[i].initial +
                     "' is a value of none it could have"};
    for (std::size_t o = 0; o < out_class_.size(); ++o)
      if (out_class_[o] && data_output_type(static_cast<int>(o)).is_any())
        return Error{"block '" + name() + "' (" + type_name() + "): output " +
                     iface.data_outputs[o].name + " (" + out_class_[o]->name() +
                     ") takes no type: its initial value '" + iface.data_outputs[o].initial +
                     "' is a value of none it could have"};
    if (auto r = compile(); !r) {
      std::string types;
      for (std::size_t i = 0; i < iface.data_inputs.size(); ++i)
        if (in_class_[i])
          types += " " + iface.data_inputs[i].name + ": " + iface.data_inputs[i].type->name() + ",";
      for (std::size_t o = 0; o < iface.data_outputs.size(); ++o)
        if (out_class_[o])
          types +=
              " " + iface.data_outputs[o].name + ": " + iface.data_outputs[o].type->name() + ",";
      if (!types.empty()) types.pop_back();
      return Error{"block '" + name() + "' (" + type_name() + ", typed" + types +
                   "): " + r.error().message};
    }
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
  std::vector<int> sources_of_output(std::size_t o) const {
    std::vector<int> same, inside;
    for (std::size_t i = 0; i < in_class_.size(); ++i) {
      if (!in_class_[i]) continue;
      if (in_class_[i] == out_class_[o])
        same.push_back(static_cast<int>(i));
      else if (class_within(*in_class_[i], *out_class_[o]))
        inside.push_back(static_cast<int>(i));
    }
    return same.empty() ? inside : same;
  }

  /// The error for inputs `a` and `b` if no implicit conversion joins their types.
  std::optional<Error> no_common_type(int a, int b) const {
    const rt::DataType& ta = data_input_type(a);
    const rt::DataType& tb = data_input_type(b);
    if (wider_of(ta, tb)) return std::nullopt;
    const auto& ins = interface().data_inputs;
    return Error{"block '" + name() + "' (" + type_name() +
                 "): " + ins[static_cast<std::size_t>(a)].name + " is " + ta.name() + " and " +
                 ins[static_cast<std::size_t>(b)].name + " is " + tb.name() +
                 ": no implicit conversion joins them (IEC 61131-3 widens only within a kind: "
                 "INT and DINT give DINT, INT and REAL give REAL); convert one"};
  }

  /// A built-in type's algorithm with its ports' types written in (StType::typed_template).
  std::string fill_in_types(const std::string& text) const {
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

  /// Types, once every port has one: the scope of the code, the algorithms compiled for this
  /// instance's storage, and (basic FBs) the ECC.
  Result<bool> compile() {
    compiled_ = true;
    const StType& t = *type_;
    const FbBody& body = *t.body;
    Scope scope;
    const auto& iface = interface();
    for (std::size_t i = 0; i < iface.data_inputs.size(); ++i) {
      const rt::DataType& dt = data_input_type(static_cast<int>(i));
      scope.add(iface.data_inputs[i].name, engine_kind(dt), data_input_storage(static_cast<int>(i)),
                &dt);
    }
    for (std::size_t o = 0; o < iface.data_outputs.size(); ++o) {
      const rt::DataType& dt = data_output_type(static_cast<int>(o));
      scope.add(iface.data_outputs[o].name, engine_kind(dt),
                data_output_storage(static_cast<int>(o)), &dt);
    }
    for (const auto& v : body.internals) {
      auto p = add_value(t, *v.type, v.initial, "internal variable " + v.name);
      if (!p) return p.error();
      scope.add(v.name, engine_kind(*v.type), *p, v.type);
    }
    // Algorithms, compiled for this instance's storage.
    for (const auto& a : body.algorithms) {
      auto code = compile_algorithm(t.typed_template ? fill_in_types(a.text) : a.text, scope);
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
  bool compiled_ = false;
  std::shared_ptr<const StType> type_;  ///< with its adapters' ports, as the instance declares it
  std::vector<const rt::DataType*> in_class_, out_class_;  ///< per port: its generic class or null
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
