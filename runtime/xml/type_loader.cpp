// Types by name: a type file found on the type path, loaded once, and what it needs (adapters, data
// types, composites' bodies); the C++ registry first, or an ST type behind a library file.
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"
#include "parser.hpp"

#include <fstream>
#include <tuple>

namespace jb::rt {

using namespace xml;

Result<TypeFile> load_type_file(const fs::path& path, const TypeLibrary& types) {
  tinyxml2::XMLDocument doc;
  auto root = open(doc, path);
  if (!root) return root.error();
  Parser p(path.string(), library_lookup(types));
  return p.keep_arrays(p.type_file(*root));
}

// ---- TypeLoader ---------------------------------------------------------------------------------

TypeLoader::TypeLoader(std::vector<fs::path> search_path) : search_path_(std::move(search_path)) {
  for (const auto& dir : search_path_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (auto it = fs::recursive_directory_iterator(
             dir, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) break;
      if (it->is_regular_file(ec))
        index_.emplace(lower(it->path().filename().string()), it->path());
    }
  }
}

fs::path TypeLoader::find(const std::string& name, const char* extension) const {
  auto it = index_.find(lower(name + extension));
  return it == index_.end() ? fs::path() : it->second;
}

Result<bool> TypeLoader::resolve_data_type(const std::string& name, const SourceLocation& where,
                                           TypeLibrary& types) {
  if (types.find_data_type(name)) return true;
  const fs::path file = find(name, ".dtp");
  if (file.empty()) return Error{where.str() + ": unknown data type '" + name + "'"};
  data_stack_.push_back(name);
  auto tf = load_file(file, types);
  data_stack_.pop_back();
  if (!tf) return tf.error();
  if (!tf->data_type) return Error{file.string() + ": not a data type"};
  types.data_types[name] = tf->data_type;
  return true;
}

Result<TypeFile> TypeLoader::load_file(const fs::path& file, TypeLibrary& types) {
  tinyxml2::XMLDocument doc;
  auto root = open(doc, file);
  if (!root) return root.error();
  Parser p(file.string(),
           [&](const std::string& n, const SourceLocation& w, std::string& err) -> const DataType* {
             if (std::find(data_stack_.begin(), data_stack_.end(), n) != data_stack_.end()) {
               err = "data type '" + n + "' contains itself";
               return nullptr;
             }
             if (auto r = resolve_data_type(n, w, types); !r) {
               if (!find(n, ".dtp").empty()) {
                 err = r.error().message;  // its file is there but wrong: that is the error
                 return nullptr;
               }
               // Defined nowhere on the path: the port gets a named stand-in type, so the
               // interface loads; giving that port a value or a connection is the error.
               log::warn(w.str() + ": data type '" + n + "' is defined nowhere on the type path " +
                         "(no " + n + ".dtp); ports of that type refuse values and connections");
               types.data_types[n] = std::shared_ptr<DataType>(DataType::make_unresolved(n));
             }
             return types.find_data_type(n);
           });
  auto tf = p.keep_arrays(p.type_file(*root));
  if (tf) types.owned.insert(types.owned.end(), tf->arrays.begin(), tf->arrays.end());
  return tf;
}

Result<bool> TypeLoader::resolve_adapter(const std::string& name, const SourceLocation& where,
                                         TypeLibrary& types) {
  if (types.adapters.count(name)) return true;
  const fs::path file = find(name, ".adp");
  if (file.empty())
    return Error{where.str() + ": unknown adapter type '" + name + "' (no " + name +
                 ".adp on the type path)"};
  auto tf = load_file(file, types);
  if (!tf) return tf.error();
  if (!tf->adapter) return Error{file.string() + ": not an adapter type"};
  types.adapters[name] = tf->adapter;
  return true;
}

Result<std::shared_ptr<const st::StType>> TypeLoader::st_type(const TypeFile& tf,
                                                              const fs::path& file,
                                                              TypeLibrary& types) {
  auto type = std::make_shared<st::StType>(
      st::StType{tf.name, file.string(), tf.interface, tf.body, tf.arrays});
  for (const auto* list : {&tf.interface.plugs, &tf.interface.sockets}) {
    for (const AdapterPortInfo& a : *list) {
      if (auto r = resolve_adapter(a.adapter_type, tf.where, types); !r) return r.error();
      type->adapters.push_back(types.adapters.at(a.adapter_type));
    }
  }
  if (auto r = st::check_type(*type); !r) return r.error();
  return std::shared_ptr<const st::StType>(std::move(type));
}

Result<bool> TypeLoader::library_function_behind_file(const BlockSpec& b, TypeLibrary& types) {
  // A library file with no body of its own (2.x's FB_CTU.fbt, an interface FORTE implements in
  // C++) and a built-in function of its name: the built-in's ST runs behind the file's own
  // interface, so that a library generation whose WITH lists differ keeps its own.
  auto lib = types.registry->st_type(b.type);
  if (!lib) return false;
  const fs::path file = find(b.type, ".fbt");
  if (file.empty()) return false;
  auto tf = load_file(file, types);
  if (!tf || tf->composite || tf->body) return false;
  auto t = std::make_shared<st::StType>(*lib);
  t->interface = tf->interface;
  t->file = file.string();
  t->arrays = tf->arrays;
  if (auto r = st::check_type(*t); !r)
    return Error{b.where.str() + ": block '" + b.name + "': " + r.error().message};
  types.interpreted.emplace(b.type, std::move(t));
  return true;
}

Result<bool> TypeLoader::resolve(const NetworkSpec& spec, TypeLibrary& types) {
  if (!types.registry)
    return Error{
        "TypeLibrary::registry is not set: the runtime core has no block type of its "
        "own (jb::blocks::standard_registry() holds the standard ones)"};
  for (const BlockSpec& b : spec.blocks) {
    if (auto r = resolve_block(b, types); !r) return r;
  }
  return true;
}

Result<bool> TypeLoader::resolve_block(const BlockSpec& b, TypeLibrary& types) {
  auto composite = types.composites.find(b.type);
  if (composite == types.composites.end()) {
    if (types.interpreted.count(b.type)) return true;
    if (prefer_files_ && types.registry->contains(b.type)) {
      // Asked to: a basic or simple FB's file of this name runs instead of the C++ type.
      // One that cannot run (it does not load, or is no ST) leaves the C++ type, with a warning.
      if (const fs::path file = find(b.type, ".fbt"); !file.empty()) {
        auto tf = load_file(file, types);
        if (tf && !tf->composite && tf->body) {
          if (auto type = st_type(*tf, file, types); type) {
            types.interpreted.emplace(b.type, std::move(*type));
            return true;
          } else {
            log::warn(b.where.str() + ": block '" + b.name + "': " + type.error().message +
                      "; the C++ " + b.type + " runs instead");
          }
        } else {
          log::warn(b.where.str() + ": block '" + b.name + "': " + file.string() +
                    (tf ? " is no basic or simple FB" : ": " + tf.error().message) + "; the C++ " +
                    b.type + " runs instead");
        }
      }
    }
    if (auto r = library_function_behind_file(b, types); !r || *r) return r;
    if (const BlockTypeInfo* f = types.registry->configured_family(b.type))
      return Error{b.where.str() + ": block '" + b.name + "': " + b.type +
                   " takes its configuration in its type name, " + f->name + " (" + f->comment +
                   "); for STRUCT_MUX and STRUCT_DEMUX the IDE writes it from the attribute "
                   "StructuredType"};
    if (types.registry->configured(b.type)) {
      // Made once here to load the data types its configuration names (a structure's .dtp).
      std::string missing;
      auto made = types.registry->create(b.type, [&](std::string_view n) -> const DataType* {
        const std::string name(n);
        if (auto r = resolve_data_type(name, b.where, types); !r && missing.empty())
          missing = r.error().message;
        return types.find_data_type(name);
      });
      if (!made)
        return Error{b.where.str() + ": block '" + b.name + "': " + made.error().message +
                     (missing.empty() ? "" : " (" + missing + ")")};
      return true;
    }
    if (types.registry->contains(b.type) &&
        (types.registry->fits(b.type) || find(b.type, ".fbt").empty())) {
      // Adapters a C++ block declares.
      auto made = types.registry->create(b.type);
      if (!made) return Error{b.where.str() + ": block '" + b.name + "': " + made.error().message};
      for (const auto* list : {&(*made)->interface().plugs, &(*made)->interface().sockets}) {
        for (const auto& a : *list) {
          if (auto r = resolve_adapter(a.adapter_type, b.where, types); !r) return r;
        }
      }
      return true;
    }
    fs::path file = find(b.type, ".fbt");
    if (file.empty()) file = find(b.type, ".sub");
    if (file.empty()) {
      return Error{b.where.str() + ": block '" + b.name + "': unknown block type '" + b.type +
                   "' (not built in, and no " + b.type + ".fbt or .sub on the type path)"};
    }
    auto tf = load_file(file, types);
    if (!tf) return tf.error();
    if (!tf->composite && tf->body) {
      // A basic or simple FB: the Structured Text engine runs it (a C++ type of the same name
      // was found first, above).
      auto type = st_type(*tf, file, types);
      if (!type) return Error{b.where.str() + ": block '" + b.name + "': " + type.error().message};
      types.interpreted.emplace(b.type, std::move(*type));
      return true;
    }
    if (!tf->composite) {
      const char* kind = tf->kind == TypeFile::Kind::Basic    ? "a basic FB"
                         : tf->kind == TypeFile::Kind::Simple ? "a simple FB"
                                                              : "a service interface FB";
      return Error{b.where.str() + ": block '" + b.name + "': type '" + b.type + "' (" +
                   file.string() + ") is " + kind + " with no C++ implementation in this runtime"};
    }
    composite = types.composites.emplace(b.type, tf->composite).first;
  }
  // A composite's adapters and body, once per type; a type inside itself is an error (it would
  // expand forever).
  if (resolved_.count(b.type)) return true;
  if (auto it = std::find(composite_stack_.begin(), composite_stack_.end(), b.type);
      it != composite_stack_.end() || composite_stack_.size() >= kMaxCompositeDepth) {
    std::string chain;
    for (auto i = it == composite_stack_.end() ? composite_stack_.begin() : it;
         i != composite_stack_.end(); ++i)
      chain += *i + " -> ";
    return Error{b.where.str() + ": block '" + b.name + "': composite type '" + b.type +
                 (it != composite_stack_.end()
                      ? "' contains itself (" + chain + b.type + ")"
                      : "' nests deeper than " + std::to_string(kMaxCompositeDepth) + " levels")};
  }
  const CompositeType& c = *composite->second;
  for (const auto* list : {&c.interface.plugs, &c.interface.sockets}) {
    for (const auto& a : *list) {
      if (auto r = resolve_adapter(a.adapter_type, c.where, types); !r) return r;
    }
  }
  composite_stack_.push_back(b.type);
  auto r = resolve(c.body, types);
  composite_stack_.pop_back();
  if (!r) return r;
  resolved_.insert(b.type);
  return true;
}

}  // namespace jb::rt
