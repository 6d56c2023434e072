// The network a system deploys: its applications' blocks placed by the mappings (both IDE forms),
// its resources' own blocks and connections, filtered to one application or device.
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"
#include "parser.hpp"

#include <fstream>
#include <tuple>

namespace jb::rt {

using namespace xml;

namespace {

/// A system's network as it is put together: the mapping read first, then the applications'
/// blocks and connections, then each resource's own, then what does not run dropped. One
/// function per step; they share what the steps before found.
struct NetworkAssembly {
  const SystemSpec& sys;
  const std::string& application;
  const std::string& device;
  NetworkSpec out;
  std::map<std::string, std::string> placed;       ///< "App.FB" -> "Dev.Res"
  std::map<std::string, std::string> mapped_name;  ///< "Dev.Res.FB" -> "App.FB"
  std::set<std::string> unmapped;  ///< "App.FB" of a partly mapped application: not deployed
  std::set<std::string> present;   ///< every block that runs
  std::set<std::tuple<ConnectionKind, std::string, std::string>> seen;
  std::size_t app_connections = 0;  ///< the applications' connections come first

  Result<bool> read_mapping();
  Result<bool> add_applications();
  void add_resource_networks();
  void drop_connections_the_resources_carry();
  Result<bool> keep_connections_that_run();
};

Result<bool> NetworkAssembly::read_mapping() {
  // Mapped application blocks: "App.FB" -> "Dev.Res".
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
  return true;
}

Result<bool> NetworkAssembly::add_applications() {
  bool found_app = application.empty();
  bool found_dev = device.empty();
  for (const DeviceSpec& d : sys.devices) found_dev = found_dev || d.name == device;
  if (!found_dev) return Error{sys.file.string() + ": no device named '" + device + "'"};
  for (const ApplicationSpec& app : sys.applications) {
    if (!application.empty() && app.name != application) continue;
    found_app = true;
    // An application none of whose blocks is mapped is not deployed (as in the 4diac IDE);
    // of one that is partly mapped, what is mapped runs.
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
  app_connections = out.connections.size();
  for (const auto& b : out.blocks) present.insert(b.name);
  for (const auto& c : out.connections) seen.insert({c.kind, c.source, c.destination});
  return true;
}

void NetworkAssembly::add_resource_networks() {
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
}

void NetworkAssembly::drop_connections_the_resources_carry() {
  // An application connection between blocks in different resources whose destination the
  // resources wire explicitly (a SUBSCRIBE or SERVER in the resource, as 4diac users do) is
  // carried by that wiring: the IDE does not deploy such a connection, and neither do we.
  {
    std::set<std::string> resource_destinations;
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
}

Result<bool> NetworkAssembly::keep_connections_that_run() {
  // Drop connections whose ends are not running (another application or device).
  auto block_of = [&](const std::string& end) -> bool {
    for (auto pos = end.rfind('.'); pos != std::string::npos && pos > 0;
         pos = end.rfind('.', pos - 1)) {
      if (present.count(end.substr(0, pos))) return true;
      if (pos == 0) break;
    }
    return false;
  };
  if (application.empty() && device.empty())
    return true;  // nothing filtered: the builder checks every end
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
  return true;
}

}  // namespace

Result<NetworkSpec> system_network(const SystemSpec& sys, const std::string& application,
                                   const std::string& device) {
  NetworkAssembly a{sys, application, device, {}, {}, {}, {}, {}, {}, 0};
  if (auto r = a.read_mapping(); !r) return r.error();
  if (auto r = a.add_applications(); !r) return r.error();
  a.add_resource_networks();
  a.drop_connections_the_resources_carry();
  if (auto r = a.keep_connections_that_run(); !r) return r.error();
  return std::move(a.out);
}

}  // namespace jb::rt
