#include "jointblocks/runtime/basic_block.hpp"

#include <algorithm>

namespace jb::rt {

BasicBlock::BasicBlock() : decl_(std::make_unique<Declaration>()) {}
BasicBlock::~BasicBlock() = default;

void BasicBlock::routes_changed() {
  for (EventOut* e : decl_->event_outputs) {
    const DirectRoute r = direct_route(static_cast<int>(e->index_));
    e->queue_ = r.queue;
    e->target_block_ = r.target.block;
    e->target_event_ = r.target.event;
    e->silent_ = r.silent;
  }
}

std::string BasicBlock::complete_declaration() {
  // event_inputs[k] and input_with[k] were pushed together by the k-th EventIn.
  for (std::size_t k = 0; k < decl_->event_inputs.size(); ++k) {
    const EventIn* e = decl_->event_inputs[k];
    auto& with = mutable_interface().event_inputs[static_cast<std::size_t>(e->index_)].with;
    for (const InPort* p : decl_->input_with[k]) {
      if (p->index() < 0)
        return "event " + interface().event_inputs[static_cast<std::size_t>(e->index_)].name +
               ": WITH names an undeclared input";
      with.push_back(p->index());
    }
  }
  for (std::size_t k = 0; k < decl_->event_outputs.size(); ++k) {
    const EventOut* e = decl_->event_outputs[k];
    auto& with = mutable_interface().event_outputs[static_cast<std::size_t>(e->index_)].with;
    for (const OutPort* p : decl_->output_with[k]) {
      if (p->index() < 0)
        return "event " + interface().event_outputs[static_cast<std::size_t>(e->index_)].name +
               ": WITH names an undeclared output";
      with.push_back(p->index());
    }
  }
  for (auto& [i, literal] : decl_->initial_inputs) {
    mutable_interface().data_inputs[static_cast<std::size_t>(i)].initial = literal;
    if (auto err = data_input_type(i).parse(literal, data_input_storage(i)); !err.empty()) {
      return "input " + interface().data_inputs[static_cast<std::size_t>(i)].name + ": " + err;
    }
  }
  for (auto& [i, literal] : decl_->initial_outputs) {
    mutable_interface().data_outputs[static_cast<std::size_t>(i)].initial = literal;
    if (auto err = data_output_type(i).parse(literal, data_output_storage(i)); !err.empty()) {
      return "output " + interface().data_outputs[static_cast<std::size_t>(i)].name + ": " + err;
    }
  }
  return {};
}

void BasicBlock::same_type(std::initializer_list<const InPort*> inputs,
                           std::initializer_list<const OutPort*> outputs) {
  same_type(std::span<const InPort* const>(inputs.begin(), inputs.size()),
            std::span<const OutPort* const>(outputs.begin(), outputs.size()));
}

void BasicBlock::same_type(std::span<const InPort* const> inputs,
                           std::span<const OutPort* const> outputs) {
  Declaration::TypeGroup g;
  for (const InPort* p : inputs) g.inputs.push_back(p->index());
  for (const OutPort* p : outputs) g.outputs.push_back(p->index());
  decl_->type_groups.push_back(std::move(g));
}

void BasicBlock::propagate_type(const DataType& type, int input, int output) {
  for (const Declaration::TypeGroup& g : decl_->type_groups) {
    const bool member =
        (input >= 0 && std::find(g.inputs.begin(), g.inputs.end(), input) != g.inputs.end()) ||
        (output >= 0 && std::find(g.outputs.begin(), g.outputs.end(), output) != g.outputs.end());
    if (!member) continue;
    for (int i : g.inputs) {
      if (i != input && decl_->any_inputs[static_cast<std::size_t>(i)] &&
          decl_->any_inputs[static_cast<std::size_t>(i)]->value_.empty()) {
        resolve_generic_input(i, type);
      }
    }
    for (int o : g.outputs) {
      if (o != output && decl_->any_outputs[static_cast<std::size_t>(o)] &&
          decl_->any_outputs[static_cast<std::size_t>(o)]->value_.empty()) {
        resolve_generic_output(o, type);
      }
    }
  }
}

bool BasicBlock::resolve_generic_input(int i, const DataType& type) {
  AnyIn* any = decl_->any_inputs[static_cast<std::size_t>(i)];
  if (any == nullptr) return Block::resolve_generic_input(i, type);
  if (any->value_.type() == &type) return true;
  if (!any->value_.empty()) return false;           // already fixed by another connection
  if (!any->generic_->accepts(type)) return false;  // an INT on F_AND's ANY_BIT, say
  any->value_ = Value(type);
  set_input_storage(i, type, any->value_.data());
  propagate_type(type, i, -1);
  return true;
}

bool BasicBlock::resolve_generic_output(int i, const DataType& type) {
  AnyOut* any = decl_->any_outputs[static_cast<std::size_t>(i)];
  if (any == nullptr) return Block::resolve_generic_output(i, type);
  if (any->value_.type() == &type) return true;
  if (!any->value_.empty()) return false;
  if (!any->generic_->accepts(type)) return false;
  any->value_ = Value(type);
  set_output_storage(i, type, any->value_.data());
  propagate_type(type, -1, i);
  return true;
}

}  // namespace jb::rt
