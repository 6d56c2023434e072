// The 4diac IDE's XML read into specs (runtime/xml_loader.hpp): the parser of the elements every
// file kind shares (interfaces, networks, an FB type's body), used by the type loader
// (type_loader.cpp), the .sys reader (system_file.cpp) and the type-file entry points. Private to
// the runtime: it is no part of the installed headers.
#pragma once

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/limits.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::rt::xml {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

using DataTypeLookup = std::function<const DataType*(
    const std::string& name, const SourceLocation& where, std::string& error)>;

inline std::string attr(const XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

inline std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// An int from the whole of `text` (no sign other than '-', no spaces, no trailing text).
inline std::optional<long long> whole_number(std::string_view text) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

inline std::string_view trim_view(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

/// ArraySize as the IDE writes it: "10" (old files) or "0..9" / "[0..9]" (newer ones): the
/// lower bound and the number of elements, each checked against kMaxArrayElements.
inline Result<std::pair<int, int>> array_bounds(std::string_view size) {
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
          // The IDE keeps a STRUCT_MUX's or STRUCT_DEMUX's structure in an attribute and
          // deploys the type as FORTE names it: STRUCT_MUX_1<structure>.
          if (b.type == "STRUCT_MUX" || b.type == "STRUCT_DEMUX") {
            for (auto* a = e->FirstChildElement("Attribute"); a;
                 a = a->NextSiblingElement("Attribute"))
              if (attr(a, "Name") == "StructuredType" && !attr(a, "Value").empty())
                b.type += "_1" + attr(a, "Value");
          }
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

/// The root element of a file (an error names the file, and the line where the XML breaks).
Result<const XMLElement*> open(tinyxml2::XMLDocument& doc, const fs::path& path);
/// The same from text; `name` stands for the file in messages.
Result<const XMLElement*> open_text(tinyxml2::XMLDocument& doc, std::string_view xml,
                                    const std::string& name);
/// Data types by name from a library (no files searched).
DataTypeLookup library_lookup(const TypeLibrary& types);

}  // namespace jb::rt::xml
