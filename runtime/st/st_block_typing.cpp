// An ST function block's ports: generic ones typed from their connections, siblings and class
// (docs/runtime.md, "Generic ports"), and ports placed in their connections (docs/runtime.md,
// "Ports in place").
#include "st_block_class.hpp"

namespace jb::st {
namespace detail {

bool StBlock::resolve_generic_input(int i, const rt::DataType& type) {
  const rt::DataType* cls = in_class_[static_cast<std::size_t>(i)];
  if (!cls || !data_input_type(i).is_any()) return Block::resolve_generic_input(i, type);
  if (!cls->accepts(type)) return false;
  const auto& port = interface().data_inputs[static_cast<std::size_t>(i)];
  auto p = add_value(*type_, type, port.initial, "input " + port.name);
  if (!p) return false;
  set_input_storage(i, type, *p);
  return true;
}

bool StBlock::resolve_generic_output(int i, const rt::DataType& type) {
  const rt::DataType* cls = out_class_[static_cast<std::size_t>(i)];
  if (!cls || !data_output_type(i).is_any()) return Block::resolve_generic_output(i, type);
  if (!cls->accepts(type)) return false;
  const auto& port = interface().data_outputs[static_cast<std::size_t>(i)];
  auto p = add_value(*type_, type, port.initial, "output " + port.name);
  if (!p) return false;
  set_output_storage(i, type, *p);
  return true;
}

int StBlock::type_outputs_from_inputs() {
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

void StBlock::type_inputs_from_siblings() {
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

Result<bool> StBlock::finish_typing() {
  if (compiled_) {
    place_outputs_in_connections();
    return true;
  }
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
  move_ports_near();
  if (auto r = compile(); !r) {
    std::string types;
    for (std::size_t i = 0; i < iface.data_inputs.size(); ++i)
      if (in_class_[i])
        types += " " + iface.data_inputs[i].name + ": " + iface.data_inputs[i].type->name() + ",";
    for (std::size_t o = 0; o < iface.data_outputs.size(); ++o)
      if (out_class_[o])
        types += " " + iface.data_outputs[o].name + ": " + iface.data_outputs[o].type->name() + ",";
    if (!types.empty()) types.pop_back();
    return Error{"block '" + name() + "' (" + type_name() + ", typed" + types +
                 "): " + r.error().message};
  }
  place_outputs_in_connections();
  return true;
}

std::vector<int> StBlock::sources_of_output(std::size_t o) const {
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

std::optional<Error> StBlock::no_common_type(int a, int b) const {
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

namespace {
bool with(const rt::EventPortInfo& e, int d) {
  return std::find(e.with.begin(), e.with.end(), d) != e.with.end();
}
}  // namespace

void StBlock::move_ports_near() {
  const auto& iface = interface();
  auto fits = [&](const rt::DataType& t) {
    return near_used_ < kNear && t.trivially_copyable() && t.size() <= sizeof(near_[0]);
  };
  for (int o = 0; o < static_cast<int>(iface.data_outputs.size()); ++o) {
    const rt::DataType& t = data_output_type(o);
    if (!fits(t)) continue;
    void* p = &near_[near_used_++];
    t.copy(p, data_output_storage(o));
    set_output_storage(o, t, p);
  }
  for (int i = 0; i < static_cast<int>(iface.data_inputs.size()); ++i) {
    const rt::DataType& t = data_input_type(i);
    if (input_connected(i) || !fits(t)) continue;
    void* p = &near_[near_used_++];
    t.copy(p, data_input_storage(i));
    set_input_storage(i, t, p);
  }
}

void StBlock::place_outputs_in_connections() {
  const auto& iface = interface();
  if (!simple_ || !iface.plugs.empty() || !iface.sockets.empty()) return;
  for (int o = 0; o < static_cast<int>(iface.data_outputs.size()); ++o) {
    rt::DataChannel* ch = output_channel(o);
    if (!ch || ch->has_mirrors() || &ch->type() != &data_output_type(o) ||
        ch->data() == data_output_storage(o))
      continue;
    const bool associated = std::any_of(iface.event_outputs.begin(), iface.event_outputs.end(),
                                        [&](const rt::EventPortInfo& e) { return with(e, o); });
    bool published = true;
    for (std::size_t e = 0; e < event_inputs_ && published; ++e) {
      const SimpleEvent& x = simple_events()[e];
      if (x.algorithm < 0) continue;  // the output unchanged: the channel holds it already
      published = x.only != nullptr && x.only->infallible() && x.emits &&
                  (!associated || with(iface.event_outputs[e], o));
    }
    // The connection's value is the port's own storage from now on.
    if (published) ch->relocate(data_output_storage(o));
  }
}

Result<bool> StBlock::place_inputs_in_connections() {
  const auto& iface = interface();
  if (!compiled_ || !iface.plugs.empty() || !iface.sockets.empty() || iface.event_inputs.empty())
    return true;
  std::vector<std::pair<int, void*>> inputs;  // and their own storage
  for (int i = 0; i < static_cast<int>(iface.data_inputs.size()); ++i) {
    const rt::DataChannel* ch = input_channel(i);
    if (!ch || &ch->type() != &data_input_type(i) || ch->data() == data_input_storage(i)) continue;
    if (std::all_of(iface.event_inputs.begin(), iface.event_inputs.end(),
                    [&](const rt::EventPortInfo& e) { return with(e, i); }))
      inputs.emplace_back(i, data_input_storage(i));
  }
  if (inputs.empty()) return true;
  for (const auto& [i, own] : inputs) {
    set_input_storage(i, data_input_type(i), input_channel(i)->data());
    read_in_place_[static_cast<std::size_t>(i)] = true;
  }
  if (compile()) return true;
  for (const auto& [i, own] : inputs) {  // the code writes one of them
    set_input_storage(i, data_input_type(i), own);
    read_in_place_[static_cast<std::size_t>(i)] = false;
  }
  return compile();
}

}  // namespace detail

}  // namespace jb::st
