// A .sys file read into a SystemSpec (applications, devices, resources, mappings), type files from
// text, and the IDE's virtual DNS.
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"
#include "parser.hpp"

#include <fstream>
#include <optional>
#include <tuple>

namespace jb::rt {

using namespace xml;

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
  std::optional<TypeLoader> dtp_loader;  // made at the first type not in the library
  Parser p(path.string(),
           [&](const std::string& n, const SourceLocation& w, std::string& err) -> const DataType* {
             if (const DataType* t = types.find_data_type(n)) return t;
             if (const DataType* t = sys.data_types.find_data_type(n)) return t;
             if (path.parent_path().empty() && !fs::exists(path)) return nullptr;  // text only
             if (!dtp_loader)
               dtp_loader.emplace(std::vector<fs::path>{
                   path.parent_path().empty() ? fs::path(".") : path.parent_path()});
             if (auto r = dtp_loader->resolve_data_type(n, w, sys.data_types); !r) {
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

}  // namespace jb::rt
