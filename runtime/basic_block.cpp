#include "jointblocks/runtime/basic_block.hpp"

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

bool BasicBlock::resolve_generic_input(int i, const DataType& type) {
  AnyIn* any = any_inputs_[static_cast<std::size_t>(i)];
  if (any == nullptr) return Block::resolve_generic_input(i, type);
  if (any->value_.type() == &type) return true;
  if (!any->value_.empty()) return false;  // already fixed by another connection
  any->value_ = Value(type);
  set_input_storage(i, type, any->value_.data());
  return true;
}

bool BasicBlock::resolve_generic_output(int i, const DataType& type) {
  AnyOut* any = any_outputs_[static_cast<std::size_t>(i)];
  if (any == nullptr) return Block::resolve_generic_output(i, type);
  if (any->value_.type() == &type) return true;
  if (!any->value_.empty()) return false;
  any->value_ = Value(type);
  set_output_storage(i, type, any->value_.data());
  return true;
}

}  // namespace jb::rt
