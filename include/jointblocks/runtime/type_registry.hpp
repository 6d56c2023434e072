// Block types by name: C++ block types register a factory; generic types (PUBLISH_3 and the
// like) register a family matched by prefix and number; composite types and adapter types come
// from .fbt / .adp files (see xml) or from C++ definitions.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/limits.hpp"

namespace jb::st {
struct StType;
}

namespace jb::rt {

class BasicBlock;

/// Makes a block of a registered type. `type_name` is the full name (e.g. "PUBLISH_3").
using BlockFactory = std::function<std::unique_ptr<Block>(const std::string& type_name)>;
/// Makes a block of a generic family from the numbers in its name: PUBLISH_3 -> {3},
/// CLIENT_1_2 -> {1, 2}. The registry has checked how many there are and their range.
using GenericFactory = std::function<std::unique_ptr<Block>(std::span<const int> counts)>;
/// Data types by name (the built-in ones, and a system's own from its .dtp files).
using DataTypeByName = std::function<const DataType*(std::string_view name)>;
/// Makes a block of a family configured by the rest of its name, as FORTE's generic blocks are:
/// `ARRAY2VALUES_3_INT` -> config "3_INT", `STRUCT_MUX_1Point` -> "1Point" (the IDE's deployment
/// writes the structure's name after "_1"). An Error says why the configuration does not fit.
using ConfiguredFactory = std::function<Result<std::unique_ptr<Block>>(
    std::string_view config, const DataTypeByName& data_types)>;
/// The Structured Text a type of the IEC 61131-3 library runs, from the numbers of its name
/// (none for a type of its own); null where the numbers do not make one.
using StTypeMaker = std::function<std::shared_ptr<const st::StType>(std::span<const int> counts)>;

struct BlockTypeInfo {
  std::string name;
  std::string comment;
  BlockFactory factory;
  bool generic = false;  ///< a family: name is a prefix followed by `numbers` numbers
  int numbers = 0;       ///< generic: how many `_n` follow the prefix
  GenericFactory generic_factory;
  bool configured = false;  ///< a family: name is a prefix, "_", then its configuration
  ConfiguredFactory configured_factory;
  /// Set where the type is an ST type (add_st_type): the loader runs that ST behind a library
  /// file of the same name that has no body of its own.
  StTypeMaker st_type;
};

class TypeRegistry {
 public:
  /// Registers a C++ block type.
  template <class T>
  void add(const std::string& name, std::string comment = {}) {
    add_factory(
        name, [](const std::string&) { return std::unique_ptr<Block>(new T()); },
        std::move(comment));
  }
  void add_factory(const std::string& name, BlockFactory factory, std::string comment = {});
  /// Registers a family of generic types `PREFIX_n` (numbers = 1) or `PREFIX_m_n` (numbers =
  /// 2), each number 0..kMaxGenericPorts.
  void add_generic(const std::string& prefix, int numbers, GenericFactory factory,
                   std::string comment = {});

  /// Registers a family `PREFIX_config` (ConfiguredFactory); `shape` names it in listings
  /// ("ARRAY2VALUES_n_TYPE").
  void add_configured(const std::string& prefix, std::string shape, ConfiguredFactory factory,
                      std::string comment = {});
  /// Registers a type that is Structured Text (an IEC 61131-3 function or FB): its blocks are
  /// made from `type`, and st_type() gives it to the loader.
  void add_st_type(const std::string& name, std::shared_ptr<const st::StType> type,
                   std::string comment = {});
  /// The same for a family PREFIX_n of ST types (ADD_3, AND_8): `make(n)`, n >= 1, gives the
  /// type of n inputs (a block of PREFIX_0 gets the type of one).
  void add_st_family(const std::string& prefix,
                     std::function<std::shared_ptr<const st::StType>(int n)> make,
                     std::string comment = {});
  bool contains(std::string_view name) const;
  /// Whether `name` is a type of its own or has as many numbers as a family of its prefix
  /// takes: 4diac's F_MUX_2_2 (an event multiplexer) is no F_MUX_n, and its file may define it.
  bool fits(std::string_view name) const;
  /// A new block of type `name`, with its declaration completed; Error if the name is unknown.
  Result<std::unique_ptr<Block>> create(const std::string& name) const;
  /// The same, for a configured family with the data types its configuration may name.
  Result<std::unique_ptr<Block>> create(const std::string& name,
                                        const DataTypeByName& data_types) const;
  /// Whether `name` is of a configured family (its data types then come from the caller).
  bool configured(std::string_view name) const;
  /// The configured family whose prefix is `name` itself (a STRUCT_MUX with no structure).
  const BlockTypeInfo* configured_family(std::string_view prefix) const {
    auto it = configured_.find(prefix);
    return it == configured_.end() ? nullptr : &it->second;
  }
  std::vector<const BlockTypeInfo*> types() const;
  /// The Structured Text of type `name` if it is an ST type (AND_5 too); null otherwise.
  std::shared_ptr<const st::StType> st_type(std::string_view name) const;

  /// Registers a named data type of a library's own (the joint blocks' VEC3): files and
  /// configured blocks find it by name (case-insensitive) beside the built-in ones. `type` must
  /// outlive the registry; it is the one object of that name (ports compare types by address).
  void add_data_type(const DataType& type);
  const DataType* data_type(std::string_view name) const;
  std::vector<const DataType*> data_types() const;

 private:
  /// The type of that name; for a generic family also the numbers of the name (or, in
  /// `error`, why they do not fit).
  const BlockTypeInfo* find(std::string_view name, std::vector<int>* counts = nullptr,
                            std::string* error = nullptr) const;
  std::map<std::string, BlockTypeInfo, std::less<>> types_;
  std::multimap<std::string, BlockTypeInfo, std::less<>> generics_;  ///< by prefix
  std::map<std::string, BlockTypeInfo, std::less<>> configured_;     ///< by prefix
  std::map<std::string, const DataType*, std::less<>> data_types_;   ///< by upper-case name
  /// The configured family `name` is of, and its configuration; null if none.
  const BlockTypeInfo* find_configured(std::string_view name, std::string_view* config) const;
};

}  // namespace jb::rt
