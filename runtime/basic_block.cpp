#include "jointblocks/runtime/basic_block.hpp"

#include <algorithm>

namespace jb::rt {

std::string BasicBlock::complete_declaration() {
  for (EventIn* e : event_inputs_) {
    auto& with = mutable_interface().event_inputs[static_cast<std::size_t>(e->index_)].with;
    for (const InPort* p : e->with_) {
      if (p->index() < 0)
        return "event " + interface().event_inputs[static_cast<std::size_t>(e->index_)].name +
               ": WITH names an undeclared input";
      with.push_back(p->index());
    }
  }
  for (EventOut* e : event_outputs_) {
    auto& with = mutable_interface().event_outputs[static_cast<std::size_t>(e->index_)].with;
    for (const OutPort* p : e->with_) {
      if (p->index() < 0)
        return "event " + interface().event_outputs[static_cast<std::size_t>(e->index_)].name +
               ": WITH names an undeclared output";
      with.push_back(p->index());
    }
  }
  for (auto& [i, literal] : initial_inputs_) {
    mutable_interface().data_inputs[static_cast<std::size_t>(i)].initial = literal;
    if (auto err = data_input_type(i).parse(literal, data_input_storage(i)); !err.empty()) {
      return "input " + interface().data_inputs[static_cast<std::size_t>(i)].name + ": " + err;
    }
  }
  for (auto& [i, literal] : initial_outputs_) {
    mutable_interface().data_outputs[static_cast<std::size_t>(i)].initial = literal;
    if (auto err = data_output_type(i).parse(literal, data_output_storage(i)); !err.empty()) {
      return "output " + interface().data_outputs[static_cast<std::size_t>(i)].name + ": " + err;
    }
  }
  return {};
}

void BasicBlock::same_type(std::initializer_list<const InPort*> inputs,
                           std::initializer_list<const OutPort*> outputs) {
  TypeGroup g;
  for (const InPort* p : inputs) g.inputs.push_back(p->index());
  for (const OutPort* p : outputs) g.outputs.push_back(p->index());
  type_groups_.push_back(std::move(g));
}

void BasicBlock::propagate_type(const DataType& type, int input, int output) {
  for (const TypeGroup& g : type_groups_) {
    const bool member =
        (input >= 0 && std::find(g.inputs.begin(), g.inputs.end(), input) != g.inputs.end()) ||
        (output >= 0 && std::find(g.outputs.begin(), g.outputs.end(), output) != g.outputs.end());
    if (!member) continue;
    for (int i : g.inputs) {
      if (i != input && any_inputs_[static_cast<std::size_t>(i)] &&
          any_inputs_[static_cast<std::size_t>(i)]->value_.empty()) {
        resolve_generic_input(i, type);
      }
    }
    for (int o : g.outputs) {
      if (o != output && any_outputs_[static_cast<std::size_t>(o)] &&
          any_outputs_[static_cast<std::size_t>(o)]->value_.empty()) {
        resolve_generic_output(o, type);
      }
    }
  }
}

bool BasicBlock::resolve_generic_input(int i, const DataType& type) {
  AnyIn* any = any_inputs_[static_cast<std::size_t>(i)];
  if (any == nullptr) return Block::resolve_generic_input(i, type);
  if (any->value_.type() == &type) return true;
  if (!any->value_.empty()) return false;  // already fixed by another connection
  any->value_ = Value(type);
  set_input_storage(i, type, any->value_.data());
  propagate_type(type, i, -1);
  return true;
}

bool BasicBlock::resolve_generic_output(int i, const DataType& type) {
  AnyOut* any = any_outputs_[static_cast<std::size_t>(i)];
  if (any == nullptr) return Block::resolve_generic_output(i, type);
  if (any->value_.type() == &type) return true;
  if (!any->value_.empty()) return false;
  any->value_ = Value(type);
  set_output_storage(i, type, any->value_.data());
  propagate_type(type, -1, i);
  return true;
}

}  // namespace jb::rt
