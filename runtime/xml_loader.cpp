#include "jointblocks/runtime/xml_loader.hpp"

#include "jointblocks/runtime/function_library.hpp"

#include "jointblocks/st/st_block.hpp"

#include <tinyxml2.h>

#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/limits.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <tuple>

namespace jb::rt {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

using DataTypeLookup = std::function<const DataType*(
    const std::string& name, const SourceLocation& where, std::string& error)>;

std::string attr(const XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// An int from the whole of `text` (no sign other than '-', no spaces, no trailing text).
std::optional<long long> whole_number(std::string_view text) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

std::string_view trim_view(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

/// ArraySize as the IDE writes it: "10" (old files) or "0..9" / "[0..9]" (newer ones): the
/// lower bound and the number of elements, each checked against kMaxArrayElements.
Result<std::pair<int, int>> array_bounds(std::string_view size) {
  if (size.size() >= 2 && size.front() == '[' && size.back() == ']')
    size = size.substr(1, size.size() - 2);
  long long lower = 0, count = 0;
  if (const auto dots = size.find(".."); dots != std::string_view::npos) {
    const auto lo = whole_number(size.substr(0, dots));
    const auto hi = whole_number(size.substr(dots + 2));
    if (!lo || !hi) return Error{"expected a count (10) or bounds (0..9)"};
    if (*hi < *lo) return Error{"the upper bound is below the lower bound"};
    lower = *lo;
    count = *hi - *lo + 1;
  } else {
    const auto n = whole_number(size);
    if (!n || *n <= 0) return Error{"is not a positive number"};
    count = *n;
  }
  if (count > kMaxArrayElements || lower < -kMaxArrayElements || lower > kMaxArrayElements)
    return Error{"more than " + std::to_string(kMaxArrayElements) +
                 " elements or bounds beyond +-" + std::to_string(kMaxArrayElements) +
                 ", the most this runtime allows"};
  return std::pair<int, int>{static_cast<int>(lower), static_cast<int>(count)};
}

class Parser {
 public:
  Parser(std::string file, DataTypeLookup lookup)
      : file_(std::move(file)), lookup_(std::move(lookup)) {}

  SourceLocation at(const XMLElement* e, const std::string& what = {}) const {
    std::string element = e->Name();
    if (const char* n = e->Attribute("Name")) element += " \"" + std::string(n) + "\"";
    if (!what.empty()) element = what;
    return SourceLocation{file_, e->GetLineNum(), element};
  }
  Error error(const XMLElement* e, const std::string& msg, const std::string& what = {}) const {
    return Error{at(e, what).str() + ": " + msg};
  }

  Result<bool> require_name(const XMLElement* e, std::string& out) const {
    out = attr(e, "Name");
    if (out.empty()) return error(e, "missing attribute Name");
    return true;
  }

  Result<const DataType*> data_type(const XMLElement* var) {
    const std::string type = attr(var, "Type");
    if (type.empty()) return error(var, "missing attribute Type");
    std::string err;
    const DataType* t = lookup_(type, at(var), err);
    if (!t) return error(var, err.empty() ? "unknown data type '" + type + "'" : err);
    const std::string written = attr(var, "ArraySize");
    std::string_view size = trim_view(written);
    if (size.empty()) return t;
    if (size.size() >= 2 && size.front() == '[' && size.back() == ']')
      size = size.substr(1, size.size() - 2);
    // Several dimensions ("0..1, 0..2", "2, 3") are an array of arrays, the last one innermost,
    // as ARRAY [0..1, 0..2] OF T is in Structured Text: m[i, j] is m[i][j].
    std::vector<std::string_view> dims;
    for (std::size_t from = 0;;) {
      const auto comma = size.find(',', from);
      dims.push_back(trim_view(size.substr(
          from, comma == std::string_view::npos ? std::string_view::npos : comma - from)));
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    if (dims.size() > kMaxArrayDimensions)
      return error(var, "ArraySize '" + written + "': more than " +
                            std::to_string(kMaxArrayDimensions) + " dimensions");
    for (auto d = dims.rbegin(); d != dims.rend(); ++d) {
      auto bounds = array_bounds(*d);
      if (!bounds) return error(var, "ArraySize '" + written + "': " + bounds.error().message);
      const auto [lower, n] = *bounds;
      if (t->size() * static_cast<std::size_t>(n) > kMaxValueBytes)
        return error(var, "ArraySize '" + written + "': " + std::to_string(n) + " x " + t->name() +
                              " is more than " + std::to_string(kMaxValueBytes) +
                              " bytes, the most a value may hold");
      const std::string key = "ARRAY [" + std::to_string(lower) + ".." +
                              std::to_string(lower + n - 1) + "] OF " + t->name();
      auto it = arrays_.find(key);
      if (it == arrays_.end())
        it = arrays_.emplace(key, std::shared_ptr<DataType>(DataType::make_array(key, t, lower, n)))
                 .first;
      t = it->second.get();
    }
    return t;
  }

  /// InterfaceList (FBType, AdapterType) or SubAppInterfaceList.
  Result<BlockInterface> interface(const XMLElement* list, bool subapp) {
    BlockInterface iface;
    if (!list) return iface;
    auto vars = [&](const char* section, std::vector<DataPortInfo>& out) -> Result<bool> {
      for (auto* sec = list->FirstChildElement(section); sec;
           sec = sec->NextSiblingElement(section)) {
        for (auto* v = sec->FirstChildElement("VarDeclaration"); v;
             v = v->NextSiblingElement("VarDeclaration")) {
          DataPortInfo p;
          if (auto r = require_name(v, p.name); !r) return r;
          auto t = data_type(v);
          if (!t) return t.error();
          p.type = *t;
          p.initial = attr(v, "InitialValue");
          const DataType* base = p.type;
          while (base->element()) base = base->element();
          // A port of a type defined nowhere keeps its initial value's text: the stand-in type
          // refuses values where the port is used, not where it is declared.
          if (!p.initial.empty() && !p.type->is_any() && !base->unresolved()) {
            Value probe(*p.type);
            if (auto err = p.type->parse(p.initial, probe.data()); !err.empty())
              return error(v, "InitialValue: " + err);
          }
          out.push_back(std::move(p));
        }
      }
      return true;
    };
    if (auto r = vars("InputVars", iface.data_inputs); !r) return r.error();
    if (auto r = vars("OutputVars", iface.data_outputs); !r) return r.error();
    auto events = [&](const char* section, const char* element, std::vector<EventPortInfo>& out,
                      const std::vector<DataPortInfo>& data) -> Result<bool> {
      for (auto* sec = list->FirstChildElement(section); sec;
           sec = sec->NextSiblingElement(section)) {
        for (auto* ev = sec->FirstChildElement(element); ev; ev = ev->NextSiblingElement(element)) {
          EventPortInfo p;
          if (auto r = require_name(ev, p.name); !r) return r;
          for (auto* w = ev->FirstChildElement("With"); w; w = w->NextSiblingElement("With")) {
            const std::string var = attr(w, "Var");
            auto it = std::find_if(data.begin(), data.end(),
                                   [&](const DataPortInfo& d) { return d.name == var; });
            if (it == data.end()) {
              // As the IDE takes it (its own io/IE.fbt has CNF WITH an 'IN' it never declares):
              // a WITH that names no port of the event's side means nothing, and is left out.
              log::warn(at(w).str() + ": event " + p.name + " is WITH '" + var +
                        "', which is not a " +
                        (&data == &iface.data_inputs ? "data input" : "data output") + ": ignored");
              continue;
            }
            p.with.push_back(static_cast<int>(it - data.begin()));
          }
          out.push_back(std::move(p));
        }
      }
      return true;
    };
    if (auto r = events(subapp ? "SubAppEventInputs" : "EventInputs",
                        subapp ? "SubAppEvent" : "Event", iface.event_inputs, iface.data_inputs);
        !r) {
      return r.error();
    }
    if (auto r = events(subapp ? "SubAppEventOutputs" : "EventOutputs",
                        subapp ? "SubAppEvent" : "Event", iface.event_outputs, iface.data_outputs);
        !r) {
      return r.error();
    }
    auto adapters = [&](const char* section, bool plug,
                        std::vector<AdapterPortInfo>& out) -> Result<bool> {
      for (auto* sec = list->FirstChildElement(section); sec;
           sec = sec->NextSiblingElement(section)) {
        for (auto* a = sec->FirstChildElement("AdapterDeclaration"); a;
             a = a->NextSiblingElement("AdapterDeclaration")) {
          AdapterPortInfo p;
          if (auto r = require_name(a, p.name); !r) return r;
          p.adapter_type = attr(a, "Type");
          p.plug = plug;
          if (p.adapter_type.empty()) return error(a, "missing attribute Type");
          out.push_back(std::move(p));
        }
      }
      return true;
    };
    if (auto r = adapters("Plugs", true, iface.plugs); !r) return r.error();
    if (auto r = adapters("Sockets", false, iface.sockets); !r) return r.error();
    return iface;
  }

  /// FBNetwork / SubAppNetwork. SubApps become composite types named `prefix.Name`.
  Result<NetworkSpec> network(const XMLElement* net, const std::string& prefix,
                              std::map<std::string, std::shared_ptr<CompositeType>>* subapps) {
    NetworkSpec spec;
    if (!net) return spec;
    for (auto* e = net->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "FB" || tag == "SubApp") {
        BlockSpec b;
        if (auto r = require_name(e, b.name); !r) return r.error();
        b.where = at(e);
        if (tag == "FB") {
          b.type = attr(e, "Type");
          if (b.type.empty()) return error(e, "missing attribute Type");
        } else if (!attr(e, "Type").empty() && !e->FirstChildElement("SubAppNetwork")) {
          b.type = attr(e, "Type");  // an instance of a subapplication type (.sub file)
        } else {
          if (!subapps) return error(e, "a SubApp is not allowed here");
          auto sub = std::make_shared<CompositeType>();
          sub->name = prefix + "." + b.name;
          sub->where = b.where;
          auto iface = interface(e->FirstChildElement("SubAppInterfaceList"), true);
          if (!iface) return iface.error();
          sub->interface = std::move(iface).value();
          auto body = network(e->FirstChildElement("SubAppNetwork"), sub->name, subapps);
          if (!body) return body.error();
          sub->body = std::move(body).value();
          b.type = sub->name;
          (*subapps)[sub->name] = sub;
        }
        for (auto* p = e->FirstChildElement("Parameter"); p;
             p = p->NextSiblingElement("Parameter")) {
          ParameterSpec ps;
          if (auto r = require_name(p, ps.port); !r) return r.error();
          if (!p->Attribute("Value")) return error(p, "missing attribute Value");
          ps.value = attr(p, "Value");
          ps.where = at(p, "Parameter \"" + b.name + "." + ps.port + "\"");
          b.parameters.push_back(std::move(ps));
        }
        spec.blocks.push_back(std::move(b));
      } else if (tag == "EventConnections" || tag == "DataConnections" ||
                 tag == "AdapterConnections") {
        const ConnectionKind kind = tag == "EventConnections"  ? ConnectionKind::Event
                                    : tag == "DataConnections" ? ConnectionKind::Data
                                                               : ConnectionKind::Adapter;
        for (auto* c = e->FirstChildElement("Connection"); c;
             c = c->NextSiblingElement("Connection")) {
          ConnectionSpec cs;
          cs.kind = kind;
          cs.source = attr(c, "Source");
          cs.destination = attr(c, "Destination");
          cs.where = at(c, "Connection \"" + cs.source + "\" -> \"" + cs.destination + "\"");
          if (cs.source.empty() || cs.destination.empty()) {
            // The IDE keeps a connection whose end was deleted as an error marker and never
            // deploys it: neither does this runtime.
            log::warn(cs.where.str() + ": a connection with no " +
                      (cs.source.empty() ? "source" : "destination") +
                      " (the IDE's error "
                      "marker): not deployed");
            continue;
          }
          spec.connections.push_back(std::move(cs));
        }
      }
      // Attribute, Comment, Group, ... : the runtime has no use for them.
    }
    return spec;
  }

  Result<TypeFile> type_file(const XMLElement* root) {
    TypeFile tf;
    tf.where = at(root);
    const std::string tag = root->Name();
    if (auto r = require_name(root, tf.name); !r) return r.error();
    if (tag == "DataType") {
      tf.kind = TypeFile::Kind::Data;
      const XMLElement* st = root->FirstChildElement("StructuredType");
      if (!st) return error(root, "only structured data types (StructuredType) are supported");
      std::vector<DataType::Field> fields;
      for (auto* v = st->FirstChildElement("VarDeclaration"); v;
           v = v->NextSiblingElement("VarDeclaration")) {
        auto t = data_type(v);
        if (!t) return t.error();
        const std::string initial = attr(v, "InitialValue");
        if (!initial.empty()) {
          Value probe(**t);
          if (auto err = (*t)->parse(initial, probe.data()); !err.empty())
            return error(v, "field " + attr(v, "Name") + ": " + err);
        }
        fields.push_back({attr(v, "Name"), *t, 0, initial});
      }
      tf.data_type = std::shared_ptr<DataType>(DataType::make_struct(tf.name, std::move(fields)));
      return tf;
    }
    if (tag != "FBType" && tag != "AdapterType" && tag != "SubAppType") {
      return error(root,
                   "expected FBType, AdapterType, SubAppType or DataType, found <" + tag + ">");
    }
    auto iface = interface(
        root->FirstChildElement(tag == "SubAppType" ? "SubAppInterfaceList" : "InterfaceList"),
        tag == "SubAppType");
    if (!iface) return iface.error();
    tf.interface = std::move(iface).value();
    if (tag == "AdapterType") {
      tf.kind = TypeFile::Kind::Adapter;
      tf.adapter = std::make_shared<AdapterType>(AdapterType{tf.name, tf.interface});
      return tf;
    }
    const XMLElement* net =
        root->FirstChildElement(tag == "SubAppType" ? "SubAppNetwork" : "FBNetwork");
    if (net) {
      tf.kind = tag == "SubAppType" ? TypeFile::Kind::SubApp : TypeFile::Kind::Composite;
      std::map<std::string, std::shared_ptr<CompositeType>> nested;
      auto body = network(net, tf.name, &nested);
      if (!body) return body.error();
      if (!nested.empty()) return error(net, "SubApps inside a type are not supported");
      tf.composite = std::make_shared<CompositeType>();
      tf.composite->name = tf.name;
      tf.composite->interface = tf.interface;
      tf.composite->body = std::move(body).value();
      tf.composite->where = tf.where;
    } else if (const XMLElement* basic = root->FirstChildElement("BasicFB")) {
      tf.kind = TypeFile::Kind::Basic;
      auto b = fb_body(basic, false);
      if (!b) return b.error();
      tf.body = std::move(*b);
    } else if (const XMLElement* simple = root->FirstChildElement("SimpleFB")) {
      tf.kind = TypeFile::Kind::Simple;
      auto b = fb_body(simple, true);
      if (!b) return b.error();
      tf.body = std::move(*b);
    } else {
      tf.kind = TypeFile::Kind::Service;
    }
    return tf;
  }

  /// A basic or simple FB's internal variables, algorithms and ECC (st/fb_body.hpp).
  Result<std::shared_ptr<const st::FbBody>> fb_body(const XMLElement* e, bool simple) {
    auto body = std::make_shared<st::FbBody>();
    body->simple = simple;
    if (const XMLElement* vars = e->FirstChildElement("InternalVars")) {
      for (auto* v = vars->FirstChildElement("VarDeclaration"); v;
           v = v->NextSiblingElement("VarDeclaration")) {
        auto t = data_type(v);
        if (!t) return t.error();
        body->internals.push_back({attr(v, "Name"), *t, attr(v, "InitialValue"), at(v)});
      }
    }
    for (auto* a = e->FirstChildElement("Algorithm"); a; a = a->NextSiblingElement("Algorithm")) {
      st::FbBody::Algorithm alg{attr(a, "Name"), {}, "ST", at(a)};
      // An algorithm in another language (LD, FBD, Other) loads: only running it is refused.
      if (const XMLElement* st = a->FirstChildElement("ST")) {
        if (const char* text = st->Attribute("Text"))
          alg.text = text;
        else if (const char* cdata = st->GetText())
          alg.text = cdata;
      } else if (const XMLElement* other = a->FirstChildElement()) {
        alg.language = other->Name();
      } else {
        alg.language = "no language";
      }
      body->algorithms.push_back(std::move(alg));
    }
    if (const XMLElement* ecc = e->FirstChildElement("ECC")) {
      for (auto* st = ecc->FirstChildElement("ECState"); st;
           st = st->NextSiblingElement("ECState")) {
        st::FbBody::State state{attr(st, "Name"), {}, at(st)};
        for (auto* a = st->FirstChildElement("ECAction"); a; a = a->NextSiblingElement("ECAction"))
          state.actions.push_back({attr(a, "Algorithm"), attr(a, "Output")});
        body->states.push_back(std::move(state));
      }
      for (auto* t = ecc->FirstChildElement("ECTransition"); t;
           t = t->NextSiblingElement("ECTransition"))
        body->transitions.push_back(
            {attr(t, "Source"), attr(t, "Destination"), attr(t, "Condition"), at(t)});
    }
    return std::shared_ptr<const st::FbBody>(std::move(body));
  }

  std::map<std::string, std::shared_ptr<DataType>> arrays_;

  /// What the file made, into the TypeFile that keeps it.
  Result<TypeFile> keep_arrays(Result<TypeFile> tf) {
    if (tf) {
      for (auto& [key, t] : arrays_) tf->arrays.push_back(t);
    }
    return tf;
  }

 private:
  std::string file_;
  DataTypeLookup lookup_;
};

Result<const XMLElement*> open(tinyxml2::XMLDocument& doc, const fs::path& path) {
  const tinyxml2::XMLError e = doc.LoadFile(path.string().c_str());
  if (e == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
      e == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
    return Error{path.string() + ": cannot open the file"};
  }
  if (e != tinyxml2::XML_SUCCESS) {
    return Error{path.string() + ":" + std::to_string(doc.ErrorLineNum()) +
                 ": not well-formed XML (" + doc.ErrorStr() + ")"};
  }
  const XMLElement* root = doc.RootElement();
  if (!root) return Error{path.string() + ": empty document"};
  return root;
}

Result<const XMLElement*> open_text(tinyxml2::XMLDocument& doc, std::string_view xml,
                                    const std::string& name) {
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    return Error{name + ":" + std::to_string(doc.ErrorLineNum()) + ": not well-formed XML (" +
                 doc.ErrorStr() + ")"};
  }
  const XMLElement* root = doc.RootElement();
  if (!root) return Error{name + ": empty document"};
  return root;
}

DataTypeLookup library_lookup(const TypeLibrary& types) {
  return [&types](const std::string& name, const SourceLocation&, std::string&) {
    return types.find_data_type(name);
  };
}

}  // namespace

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
  auto lib = library_function(b.type);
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

// ---- systems ------------------------------------------------------------------------------------

Result<SystemSpec> parse_system_root(const XMLElement* root, const fs::path& path,
                                     const TypeLibrary& types);

Result<SystemSpec> load_system_file(const fs::path& path, const TypeLibrary& types) {
  tinyxml2::XMLDocument doc;
  auto root_r = open(doc, path);
  if (!root_r) return root_r.error();
  return parse_system_root(*root_r, path, types);
}

Result<SystemSpec> parse_system(std::string_view xml, const fs::path& name,
                                const TypeLibrary& types) {
  tinyxml2::XMLDocument doc;
  auto root_r = open_text(doc, xml, name.string());
  if (!root_r) return root_r.error();
  return parse_system_root(*root_r, name, types);
}

Result<TypeFile> parse_type_file(std::string_view xml, const std::string& name,
                                 const TypeLibrary& types) {
  tinyxml2::XMLDocument doc;
  auto root = open_text(doc, xml, name);
  if (!root) return root.error();
  Parser p(name, library_lookup(types));
  return p.keep_arrays(p.type_file(*root));
}

Result<SystemSpec> parse_system_root(const XMLElement* root, const fs::path& path,
                                     const TypeLibrary& types) {
  SystemSpec sys;
  // A data type a subapplication's interface names is the library's, or a .dtp beside the
  // system (found as the IDE finds it: in the project's folders).
  TypeLoader dtp_loader({path.parent_path().empty() ? fs::path(".") : path.parent_path()});
  Parser p(path.string(),
           [&](const std::string& n, const SourceLocation& w, std::string& err) -> const DataType* {
             if (const DataType* t = types.find_data_type(n)) return t;
             if (const DataType* t = sys.data_types.find_data_type(n)) return t;
             if (path.parent_path().empty() && !fs::exists(path)) return nullptr;  // text only
             if (auto r = dtp_loader.resolve_data_type(n, w, sys.data_types); !r) {
               err = r.error().message;
               return nullptr;
             }
             return sys.data_types.find_data_type(n);
           });
  if (std::string(root->Name()) != "System") {
    return p.error(root, "expected a <System> element, found <" + std::string(root->Name()) + ">");
  }
  sys.file = path;
  sys.name = attr(root, "Name");
  std::set<std::string> app_names, device_names;
  for (auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "Application") {
      ApplicationSpec app;
      if (auto r = p.require_name(e, app.name); !r) return r.error();
      if (!app_names.insert(app.name).second)
        return p.error(e, "a second application named '" + app.name + "'");
      app.where = p.at(e);
      auto net = p.network(e->FirstChildElement("SubAppNetwork"), app.name, &sys.subapps);
      if (!net) return net.error();
      app.network = std::move(net).value();
      sys.applications.push_back(std::move(app));
    } else if (tag == "Device") {
      DeviceSpec dev;
      if (auto r = p.require_name(e, dev.name); !r) return r.error();
      if (!device_names.insert(dev.name).second)
        return p.error(e, "a second device named '" + dev.name + "'");
      dev.type = attr(e, "Type");
      dev.where = p.at(e);
      for (auto* prm = e->FirstChildElement("Parameter"); prm;
           prm = prm->NextSiblingElement("Parameter")) {
        dev.parameters.push_back({attr(prm, "Name"), attr(prm, "Value"), p.at(prm)});
      }
      std::set<std::string> res_names;
      for (auto* r = e->FirstChildElement("Resource"); r; r = r->NextSiblingElement("Resource")) {
        ResourceSpec res;
        if (auto rr = p.require_name(r, res.name); !rr) return rr.error();
        if (!res_names.insert(res.name).second)
          return p.error(r, "a second resource named '" + res.name + "' in device " + dev.name);
        res.type = attr(r, "Type");
        res.where = p.at(r);
        auto net =
            p.network(r->FirstChildElement("FBNetwork"), dev.name + "." + res.name, &sys.subapps);
        if (!net) return net.error();
        res.network = std::move(net).value();
        // An EMB_RES has a START block (E_RESTART) whether or not the file lists it.
        if (res.type == "EMB_RES" &&
            std::none_of(res.network.blocks.begin(), res.network.blocks.end(),
                         [](const BlockSpec& b) { return b.name == "START"; })) {
          res.network.blocks.push_back(BlockSpec{"START", "E_RESTART", {}, res.where, {}});
        }
        dev.resources.push_back(std::move(res));
      }
      sys.devices.push_back(std::move(dev));
    } else if (tag == "Mapping") {
      MappingSpec m{attr(e, "From"), attr(e, "To"),
                    p.at(e, "Mapping \"" + attr(e, "From") + "\" -> \"" + attr(e, "To") + "\"")};
      if (m.from.empty() || m.to.empty()) return p.error(e, "a Mapping needs From and To");
      sys.mappings.push_back(std::move(m));
    }
    // VersionInfo, Segment, Link, Attribute: not needed to run.
  }
  for (auto& [key, t] : p.arrays_) sys.arrays.push_back(t);
  return sys;
}

Result<std::map<std::string, std::string>> load_virtual_dns(const fs::path& path) {
  tinyxml2::XMLDocument doc;
  auto root = open(doc, path);
  if (!root) return root.error();
  // activeVirtualDNS="//@availableDNSCollections.N" selects the collection (default: the first).
  int active = 0;
  const std::string sel = attr(*root, "activeVirtualDNS");
  if (const auto dot = sel.rfind('.'); dot != std::string::npos) {
    const auto n = whole_number(std::string_view(sel).substr(dot + 1));
    if (!n || *n < 0)
      return Error{path.string() + ": activeVirtualDNS '" + sel + "' names no collection"};
    active = *n > 1'000'000 ? -1 : static_cast<int>(*n);  // beyond any file: selects none
  }
  std::map<std::string, std::string> out;
  int index = 0;
  for (auto* c = (*root)->FirstChildElement("availableDNSCollections"); c;
       c = c->NextSiblingElement("availableDNSCollections"), ++index) {
    if (index != active) continue;
    for (auto* e = c->FirstChildElement("virtualDNSEntries"); e;
         e = e->NextSiblingElement("virtualDNSEntries")) {
      out[attr(e, "name")] = attr(e, "value");
    }
  }
  return out;
}

Result<bool> substitute_dns(NetworkSpec& spec, const std::map<std::string, std::string>& dns) {
  for (auto& b : spec.blocks) {
    for (auto& p : b.parameters) {
      std::string v = p.value;
      for (std::size_t start = v.find('%'); start != std::string::npos; start = v.find('%')) {
        const auto end = v.find('%', start + 1);
        if (end == std::string::npos) break;
        const std::string name = v.substr(start + 1, end - start - 1);
        auto it = dns.find(name);
        if (it == dns.end())
          return Error{p.where.str() + ": %" + name + "% is not in the virtual DNS"};
        v.replace(start, end - start + 1, it->second);
      }
      p.value = v;
    }
  }
  return true;
}

Result<SystemSpec> load_boot_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open the file"};
  SystemSpec sys;
  sys.file = path;
  sys.name = path.stem().string();
  DeviceSpec dev;
  dev.name = path.stem().string();
  dev.where = SourceLocation{path.string(), 0, "device"};
  std::string line;
  int line_no = 0;
  auto find_resource = [&](const std::string& name) -> ResourceSpec* {
    for (auto& r : dev.resources) {
      if (r.name == name) return &r;
    }
    return nullptr;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto semi = line.find(';');
    const std::string at = path.string() + ":" + std::to_string(line_no);
    if (semi == std::string::npos) return Error{at + ": expected 'destination;<Request ...>'"};
    const std::string dest = line.substr(0, semi);
    tinyxml2::XMLDocument doc;
    const std::string xml = line.substr(semi + 1);
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement() ||
        std::string(doc.RootElement()->Name()) != "Request") {
      return Error{at + ": not a <Request> element"};
    }
    const XMLElement* req = doc.RootElement();
    const std::string action = attr(req, "Action");
    const XMLElement* fb = req->FirstChildElement("FB");
    const XMLElement* conn = req->FirstChildElement("Connection");
    const SourceLocation where{path.string(), line_no, "Request " + attr(req, "ID") + " " + action};
    if (action == "START") continue;  // everything starts together once built
    if (dest.empty()) {
      if (action != "CREATE" || !fb)
        return Error{where.str() + ": the device takes only CREATE FB (a resource)"};
      ResourceSpec r;
      r.name = attr(fb, "Name");
      r.type = attr(fb, "Type");
      r.where = where;
      if (r.name.empty()) return Error{where.str() + ": missing attribute Name"};
      if (find_resource(r.name))
        return Error{where.str() + ": a second resource named '" + r.name + "'"};
      if (r.type == "EMB_RES")
        r.network.blocks.push_back(BlockSpec{"START", "E_RESTART", {}, where, {}});
      dev.resources.push_back(std::move(r));
      continue;
    }
    ResourceSpec* res = find_resource(dest);
    if (!res) return Error{where.str() + ": no resource named '" + dest + "' (create it first)"};
    if (action == "CREATE" && fb) {
      BlockSpec b{attr(fb, "Name"), attr(fb, "Type"), {}, where, {}};
      if (b.name.empty() || b.type.empty()) return Error{where.str() + ": FB needs Name and Type"};
      res->network.blocks.push_back(std::move(b));
    } else if (action == "CREATE" && conn) {
      res->network.connections.push_back(ConnectionSpec{ConnectionKind::Auto, attr(conn, "Source"),
                                                        attr(conn, "Destination"), where});
    } else if (action == "WRITE" && conn) {
      const std::string d = attr(conn, "Destination");
      const auto dot = d.find('.');
      if (dot == std::string::npos) return Error{where.str() + ": WRITE needs Destination FB.PORT"};
      bool found = false;
      for (auto& b : res->network.blocks) {
        if (b.name == d.substr(0, dot)) {
          b.parameters.push_back(ParameterSpec{d.substr(dot + 1), attr(conn, "Source"), where});
          found = true;
        }
      }
      if (!found)
        return Error{where.str() + ": no block named '" + d.substr(0, dot) + "' in resource " +
                     dest};
    } else {
      return Error{where.str() + ": management command '" + action +
                   "' is not supported (CREATE, WRITE, START are)"};
    }
  }
  sys.devices.push_back(std::move(dev));
  return sys;
}

Result<NetworkSpec> system_network(const SystemSpec& sys, const std::string& application,
                                   const std::string& device) {
  NetworkSpec out;
  // Mapped application blocks: "App.FB" -> "Dev.Res".
  std::map<std::string, std::string> placed;       // "App.FB" -> "Dev.Res"
  std::map<std::string, std::string> mapped_name;  // "Dev.Res.FB" -> "App.FB"
  for (const MappingSpec& m : sys.mappings) {
    const auto d1 = m.to.find('.');
    const auto d2 = d1 == std::string::npos ? std::string::npos : m.to.find('.', d1 + 1);
    if (d1 == std::string::npos)
      return Error{m.where.str() + ": To must be Device.Resource or Device.Resource.FB"};
    if (d2 == std::string::npos) {
      // The IDE 3.x form: the block keeps its application path, which the resource's network
      // uses to name it ("App.FB.INIT").
      placed[m.from] = m.to;
      mapped_name[m.to + "." + m.from] = m.from;
      continue;
    }
    placed[m.from] = m.to.substr(0, d2);
    mapped_name[m.to] = m.from;
  }
  std::set<std::string> unmapped;  // "App.FB" of a partly mapped application: not deployed
  bool found_app = application.empty();
  bool found_dev = device.empty();
  for (const DeviceSpec& d : sys.devices) found_dev = found_dev || d.name == device;
  if (!found_dev) return Error{sys.file.string() + ": no device named '" + device + "'"};
  for (const ApplicationSpec& app : sys.applications) {
    if (!application.empty() && app.name != application) continue;
    found_app = true;
    // An application none of whose blocks is mapped is not deployed (as in the 4diac IDE);
    // one that is partly mapped is an error.
    bool any_mapped = false;
    for (const BlockSpec& b : app.network.blocks)
      any_mapped = any_mapped || placed.count(app.name + "." + b.name);
    if (!any_mapped && application.empty()) continue;
    for (const BlockSpec& b : app.network.blocks) {
      BlockSpec q = b;
      q.name = app.name + "." + b.name;
      auto it = placed.find(q.name);
      if (it == placed.end()) {
        // As the IDE deploys it: what is mapped runs, this does not (nor its connections).
        log::warn(b.where.str() + ": block '" + q.name +
                  "' is mapped to no resource: it is not deployed, nor are its connections");
        unmapped.insert(q.name);
        continue;
      }
      q.resource = it->second;
      if (!device.empty() && q.resource.substr(0, q.resource.find('.')) != device) continue;
      out.blocks.push_back(std::move(q));
    }
    for (const ConnectionSpec& c : app.network.connections) {
      ConnectionSpec q = c;
      q.source = app.name + "." + c.source;
      q.destination = app.name + "." + c.destination;
      auto block = [&](const std::string& end) {
        return app.name + "." + end.substr(0, end.find('.'));
      };
      if (unmapped.count(block(c.source)) || unmapped.count(block(c.destination))) continue;
      out.connections.push_back(std::move(q));
    }
  }
  if (!found_app) return Error{sys.file.string() + ": no application named '" + application + "'"};
  std::set<std::string> present;
  for (const auto& b : out.blocks) present.insert(b.name);
  std::set<std::tuple<ConnectionKind, std::string, std::string>> seen;
  for (const auto& c : out.connections) seen.insert({c.kind, c.source, c.destination});
  for (const DeviceSpec& d : sys.devices) {
    if (!device.empty() && d.name != device) continue;
    for (const ResourceSpec& r : d.resources) {
      const std::string prefix = d.name + "." + r.name;
      // Resource-local blocks are those the mapping did not put there.
      bool any_app_block = false;
      for (const BlockSpec& b : r.network.blocks) {
        if (mapped_name.count(prefix + "." + b.name)) {
          any_app_block = any_app_block || present.count(mapped_name.at(prefix + "." + b.name));
          continue;
        }
      }
      // With --app, a resource that holds none of the app's blocks does not run.
      if (!application.empty() && !any_app_block) continue;
      auto qualify = [&](const std::string& end) -> std::string {
        // The longest front of the end that names a mapped block ("FB" in the 2.x form,
        // "App.FB" in the 3.x one); else a block of the resource's own.
        for (auto dot = end.rfind('.'); dot != std::string::npos && dot > 0;
             dot = end.rfind('.', dot - 1)) {
          if (auto it = mapped_name.find(prefix + "." + end.substr(0, dot));
              it != mapped_name.end())
            return it->second + end.substr(dot);
        }
        return prefix + "." + end;
      };
      for (const BlockSpec& b : r.network.blocks) {
        if (mapped_name.count(prefix + "." + b.name)) continue;
        BlockSpec q = b;
        q.name = prefix + "." + b.name;
        q.resource = prefix;
        out.blocks.push_back(std::move(q));
        present.insert(prefix + "." + b.name);
      }
      for (const ConnectionSpec& c : r.network.connections) {
        ConnectionSpec q = c;
        q.source = qualify(c.source);
        q.destination = qualify(c.destination);
        // The IDE repeats an application's connection in the resource view when both ends are
        // mapped there: it is the same connection, not a second one.
        if (seen.count({q.kind, q.source, q.destination})) continue;
        seen.insert({q.kind, q.source, q.destination});
        out.connections.push_back(std::move(q));
      }
    }
  }
  // Drop connections whose ends are not running (another application or device).
  auto block_of = [&](const std::string& end) -> bool {
    for (auto pos = end.rfind('.'); pos != std::string::npos && pos > 0;
         pos = end.rfind('.', pos - 1)) {
      if (present.count(end.substr(0, pos))) return true;
      if (pos == 0) break;
    }
    return false;
  };
  // An application connection between blocks in different resources whose destination the
  // resources wire explicitly (a SUBSCRIBE or SERVER in the resource, as 4diac users do) is
  // carried by that wiring: the IDE does not deploy such a connection, and neither do we.
  {
    std::set<std::string> resource_destinations;
    std::size_t app_connections = 0;
    for (const ApplicationSpec& app : sys.applications) {
      if (application.empty() || app.name == application)
        app_connections += app.network.connections.size();
    }
    for (std::size_t i = app_connections; i < out.connections.size(); ++i) {
      const ConnectionSpec& c = out.connections[i];
      // A data input takes one source, so resource wiring into it always wins. An event input
      // may have several: only an event from a resource-local block (a SUBSCRIBE, a SERVER; not
      // the START block) stands for the application's cross-resource event.
      const bool from_local = present.count(c.source.substr(0, c.source.rfind('.'))) &&
                              !placed.count(c.source.substr(0, c.source.rfind('.')));
      const bool from_start = c.source.size() > 6 && c.source.find(".START.") != std::string::npos;
      if (c.kind == ConnectionKind::Data || (from_local && !from_start))
        resource_destinations.insert(c.destination);
    }
    auto resource_of = [&](const std::string& end) -> std::string {
      for (auto pos = end.rfind('.'); pos != std::string::npos && pos > 0;
           pos = end.rfind('.', pos - 1)) {
        if (auto it = placed.find(end.substr(0, pos)); it != placed.end()) return it->second;
      }
      return {};
    };
    std::vector<ConnectionSpec> kept;
    for (std::size_t i = 0; i < out.connections.size(); ++i) {
      const ConnectionSpec& c = out.connections[i];
      if (i < app_connections && resource_destinations.count(c.destination)) {
        const std::string rs = resource_of(c.source), rd = resource_of(c.destination);
        if (!rs.empty() && !rd.empty() && rs != rd) continue;
      }
      kept.push_back(c);
    }
    out.connections = std::move(kept);
  }
  if (application.empty() && device.empty())
    return out;  // nothing filtered: the builder checks every end
  std::vector<ConnectionSpec> kept;
  for (auto& c : out.connections) {
    const bool s_here = block_of(c.source), d_here = block_of(c.destination);
    if (s_here && d_here) {
      kept.push_back(std::move(c));
    } else if (!device.empty() && (s_here || d_here)) {
      // Never silently: a connection to another device needs a transport between processes.
      return Error{c.where.str() + ": crosses from device '" + device +
                   "' to another device; running one device alone needs the DDS transport for it"};
    }
  }
  out.connections = std::move(kept);
  return out;
}

}  // namespace jb::rt
