#include "jointblocks/runtime/type_registry.hpp"

#include <cctype>

#include "jointblocks/runtime/basic_block.hpp"

namespace jb::rt {

void register_standard_event_blocks(TypeRegistry& r);  // blocks/iec61499

void TypeRegistry::add_factory(const std::string& name, BlockFactory factory, std::string comment) {
  types_[name] = BlockTypeInfo{name, std::move(comment), std::move(factory), false};
}

void TypeRegistry::add_generic(const std::string& prefix, BlockFactory factory,
                               std::string comment) {
  generics_[prefix] = BlockTypeInfo{prefix, std::move(comment), std::move(factory), true};
}

const BlockTypeInfo* TypeRegistry::find(std::string_view name) const {
  if (auto it = types_.find(name); it != types_.end()) return &it->second;
  // PREFIX_n: strip the trailing number.
  const auto us = name.rfind('_');
  if (us != std::string_view::npos && us + 1 < name.size()) {
    bool digits = true;
    for (char c : name.substr(us + 1))
      digits = digits && std::isdigit(static_cast<unsigned char>(c));
    if (digits) {
      if (auto it = generics_.find(name.substr(0, us)); it != generics_.end()) return &it->second;
    }
  }
  return nullptr;
}

bool TypeRegistry::contains(std::string_view name) const {
  return find(name) != nullptr;
}

Result<std::unique_ptr<Block>> TypeRegistry::create(const std::string& name) const {
  const BlockTypeInfo* info = find(name);
  if (!info) return Error{"unknown block type '" + name + "'"};
  std::unique_ptr<Block> b = info->factory(name);
  if (!b) return Error{"block type '" + name + "' could not be created"};
  b->set_identity(name, name);
  if (auto* basic = dynamic_cast<BasicBlock*>(b.get())) {
    if (auto err = basic->complete_declaration(); !err.empty()) {
      return Error{"block type '" + name + "' is declared wrongly: " + err};
    }
  }
  return b;
}

std::vector<const BlockTypeInfo*> TypeRegistry::types() const {
  std::vector<const BlockTypeInfo*> out;
  for (const auto& [n, t] : types_) out.push_back(&t);
  for (const auto& [n, t] : generics_) out.push_back(&t);
  return out;
}

TypeRegistry& builtin_registry() {
  static TypeRegistry* r = [] {
    auto* reg = new TypeRegistry();
    register_standard_event_blocks(*reg);
    return reg;
  }();
  return *r;
}

}  // namespace jb::rt
