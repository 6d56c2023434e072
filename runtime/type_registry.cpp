#include "jointblocks/runtime/type_registry.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>

#include "iec_literal.hpp"
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::rt {

void TypeRegistry::add_factory(const std::string& name, BlockFactory factory, std::string comment) {
  BlockTypeInfo info;
  info.name = name;
  info.comment = std::move(comment);
  info.factory = std::move(factory);
  types_[name] = std::move(info);
}

namespace {

/// A block of an ST type the registry holds: the type compiled when it was made (the library's
/// tests make every one), so a failure here is the registry's own bug, reported by create().
std::unique_ptr<Block> st_block(const st::StType& type) {
  auto b = st::make_block(type);
  return b ? std::move(b).value() : nullptr;
}

}  // namespace

void TypeRegistry::add_st_type(const std::string& name, std::shared_ptr<const st::StType> type,
                               std::string comment) {
  add_factory(
      name, [type](const std::string&) { return st_block(*type); }, std::move(comment));
  types_[name].st_type = [type](std::span<const int>) { return type; };
}

void TypeRegistry::add_st_family(const std::string& prefix,
                                 std::function<std::shared_ptr<const st::StType>(int n)> make,
                                 std::string comment) {
  add_generic(
      prefix, 1,
      [make](std::span<const int> n) -> std::unique_ptr<Block> {
        auto type = make(std::max(n[0], 1));
        return type ? st_block(*type) : nullptr;
      },
      std::move(comment));
  auto range = generics_.equal_range(prefix);
  for (auto it = range.first; it != range.second; ++it) {
    if (it->second.numbers != 1) continue;
    it->second.st_type = [make](std::span<const int> n) { return n[0] < 1 ? nullptr : make(n[0]); };
  }
}

std::shared_ptr<const st::StType> TypeRegistry::st_type(std::string_view name) const {
  std::vector<int> counts;
  const BlockTypeInfo* info = find(name, &counts);
  return info && info->st_type ? info->st_type(counts) : nullptr;
}

void TypeRegistry::add_generic(const std::string& prefix, int numbers, GenericFactory factory,
                               std::string comment) {
  std::string shown = prefix;
  for (int i = 0; i < numbers; ++i) shown += numbers == 1 ? "_n" : i == 0 ? "_m" : "_n";
  auto range = generics_.equal_range(prefix);
  for (auto it = range.first; it != range.second; ++it) {
    if (it->second.numbers == numbers) {
      generics_.erase(it);
      break;
    }
  }
  BlockTypeInfo info;
  info.name = shown;
  info.comment = std::move(comment);
  info.generic = true;
  info.numbers = numbers;
  info.generic_factory = std::move(factory);
  generics_.emplace(prefix, std::move(info));
}

void TypeRegistry::add_configured(const std::string& prefix, std::string shape,
                                  ConfiguredFactory factory, std::string comment) {
  BlockTypeInfo info;
  info.name = std::move(shape);
  info.comment = std::move(comment);
  info.configured = true;
  info.configured_factory = std::move(factory);
  configured_[prefix] = std::move(info);
}

const BlockTypeInfo* TypeRegistry::find_configured(std::string_view name,
                                                   std::string_view* config) const {
  for (auto us = name.find('_'); us != std::string_view::npos; us = name.find('_', us + 1)) {
    auto it = configured_.find(name.substr(0, us));
    if (it == configured_.end() || us + 1 >= name.size()) continue;
    if (config) *config = name.substr(us + 1);
    return &it->second;
  }
  return nullptr;
}

bool TypeRegistry::configured(std::string_view name) const {
  return !types_.count(name) && find_configured(name, nullptr) != nullptr;
}

namespace {

/// "_3" -> {3}, "_1_2" -> {1, 2}; nullopt if `rest` is not only "_digits" groups. A number past
/// kMaxGenericPorts is kept as kMaxGenericPorts + 1 (and refused by the caller).
std::optional<std::vector<int>> generic_numbers(std::string_view rest) {
  std::vector<int> found;
  while (!rest.empty()) {
    std::size_t end = 1;
    while (end < rest.size() && std::isdigit(static_cast<unsigned char>(rest[end]))) ++end;
    if (rest[0] != '_' || end == 1) return std::nullopt;
    int v = 0;
    const auto [ptr, ec] = std::from_chars(rest.data() + 1, rest.data() + end, v);
    found.push_back(ec != std::errc() || v > kMaxGenericPorts ? kMaxGenericPorts + 1 : v);
    rest.remove_prefix(end);
  }
  return found;
}

}  // namespace

const BlockTypeInfo* TypeRegistry::find(std::string_view name, std::vector<int>* counts,
                                        std::string* error) const {
  if (auto it = types_.find(name); it != types_.end()) return &it->second;
  // PREFIX_n or PREFIX_m_n: a registered prefix followed only by "_digits" groups, as many as
  // one of its families takes.
  for (auto us = name.find('_'); us != std::string_view::npos; us = name.find('_', us + 1)) {
    auto range = generics_.equal_range(name.substr(0, us));
    if (range.first == range.second) continue;
    const auto numbers = generic_numbers(name.substr(us));
    if (!numbers) continue;
    for (auto it = range.first; it != range.second; ++it) {
      if (static_cast<int>(numbers->size()) != it->second.numbers) continue;
      for (int v : *numbers) {
        if (v > kMaxGenericPorts) {
          if (error)
            *error = "'" + std::string(name) + "' asks for more than " +
                     std::to_string(kMaxGenericPorts) +
                     " ports, the most a generic block may have in this runtime";
          return nullptr;
        }
      }
      if (counts) *counts = *numbers;
      return &it->second;
    }
    if (error) {
      std::string shapes;
      for (auto it = range.first; it != range.second; ++it)
        shapes += (shapes.empty() ? "" : " or ") + it->second.name;
      *error = "'" + std::string(name) + "' does not fit " + shapes;
    }
    return nullptr;
  }
  return nullptr;
}

bool TypeRegistry::contains(std::string_view name) const {
  // A generic family's name with numbers that do not fit still belongs here: create() says why.
  std::string why;
  return find(name, nullptr, &why) != nullptr || !why.empty() || configured(name);
}

bool TypeRegistry::fits(std::string_view name) const {
  if (types_.count(name) || configured(name)) return true;
  for (auto us = name.find('_'); us != std::string_view::npos; us = name.find('_', us + 1)) {
    const auto numbers = generic_numbers(name.substr(us));
    if (!numbers) continue;
    auto range = generics_.equal_range(name.substr(0, us));
    for (auto it = range.first; it != range.second; ++it)
      if (static_cast<int>(numbers->size()) == it->second.numbers) return true;
  }
  return false;
}

Result<std::unique_ptr<Block>> TypeRegistry::create(const std::string& name) const {
  return create(name, [this](std::string_view n) {
    const DataType* t = find_builtin_type(n);
    return t ? t : data_type(n);
  });
}

void TypeRegistry::add_data_type(const DataType& type) {
  data_types_[literal::upper(type.name())] = &type;
}

const DataType* TypeRegistry::data_type(std::string_view name) const {
  auto it = data_types_.find(literal::upper(name));
  return it == data_types_.end() ? nullptr : it->second;
}

std::vector<const DataType*> TypeRegistry::data_types() const {
  std::vector<const DataType*> out;
  for (const auto& [n, t] : data_types_) out.push_back(t);
  return out;
}

Result<std::unique_ptr<Block>> TypeRegistry::create(const std::string& name,
                                                    const DataTypeByName& data_types) const {
  std::vector<int> counts;
  std::string why;
  std::unique_ptr<Block> b;
  std::string_view config;
  if (const BlockTypeInfo* info = find(name, &counts, &why)) {
    b = info->generic ? info->generic_factory(counts) : info->factory(name);
  } else if (const BlockTypeInfo* c = why.empty() ? find_configured(name, &config) : nullptr) {
    auto made = c->configured_factory(config, data_types);
    if (!made) return Error{"'" + name + "' (" + c->name + "): " + made.error().message};
    b = std::move(made).value();
  } else {
    return Error{why.empty() ? "unknown block type '" + name + "'" : why};
  }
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
  for (const auto& [n, t] : configured_) out.push_back(&t);
  return out;
}

}  // namespace jb::rt
