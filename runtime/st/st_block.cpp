// An ST function block: built from its type, and its events (the hot path is in
// st_block_class.hpp).
#include "jointblocks/common/log.hpp"
#include "st_block_class.hpp"

namespace jb::st {
namespace detail {

Result<bool> StBlock::build(const StType& declared) {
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

void StBlock::react(int event) {
  if (stopped_) return;  // by a fault
  if (simple_) {
    const auto* e = static_cast<const SimpleEvent*>(event_input_user(event));
    if (e == nullptr) return;  // not compiled: never wired to run (the build failed)
    if (e->algorithm >= 0 && !run(e->algorithm)) return;
    if (e->emits) emit(event);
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

void StBlock::stop_in(int a) {
  stop("algorithm " + algorithm_names_[static_cast<std::size_t>(a)] + ", line " +
       std::to_string(scratch_.line) + ": " + scratch_.message);
}

void StBlock::stop(const std::string& why) {
  // Once, then never again: the block is stopped (not the hot path any more).
  fault_ = why;
  stopped_ = true;
  for (SimpleEvent& e : simple_events()) e.fast = false;
  log::error(name() + " (" + name_for_faults_ + "): " + why + "; the block stops");
}

}  // namespace detail

Result<std::unique_ptr<rt::Block>> make_block(const StType& type) {
  auto b = std::make_unique<detail::StBlock>();
  if (auto r = b->build(type); !r) return r.error();
  return std::unique_ptr<rt::Block>(std::move(b));
}

const std::string* st_fault(const rt::Block& block) {
  const auto* b = dynamic_cast<const detail::StBlock*>(&block);
  return b ? &b->fault() : nullptr;
}

}  // namespace jb::st
