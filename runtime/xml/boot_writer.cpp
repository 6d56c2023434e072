// One device of a system as a FORTE boot file: the requests the 4diac IDE sends when it deploys
// the device (its DeploymentExecutor's: per resource CREATE, its parameters, each FB's CREATE and
// WRITEs, the connections, START). Subapplications are flattened as the IDE deploys them: their
// blocks named `Sub.FB`, the connections through their pins joined end to end, a value given to
// a pin written to the inputs it reaches.
#include <functional>
#include <map>
#include <set>

#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::rt {

namespace {

/// A value as the IDE puts it in a WRITE: quotes and angle brackets as entities, `&` as it is
/// (its encodeXMLChars; jb::xml_escape, for the files this project writes, escapes `&` and not
/// `'`).
std::string ide_escaped(const std::string& v) {
  std::string out;
  for (char c : v) {
    switch (c) {
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

struct Leaf {
  std::string global;    ///< its path in the system network ("App.Sub.FB")
  std::string local;     ///< its name in its resource ("Sub.FB")
  std::string resource;  ///< "Device.Resource"
  std::string type;
  std::vector<ParameterSpec> parameters;
};

struct Flattening {
  const SystemSpec& sys;
  std::vector<Leaf> leaves;
  std::map<std::string, std::size_t> leaf_at;  ///< global name -> leaves index
  std::set<std::string> subapp_instances;      ///< global names: their ports are pins
  std::vector<ConnectionSpec> edges;           ///< global ends, pins included
  std::vector<std::pair<std::string, ParameterSpec>> pin_values;  ///< "Sub.PIN" -> value

  void add(const BlockSpec& b, const std::string& global, const std::string& local,
           const std::string& resource) {
    auto sub = sys.subapps.find(b.type);
    if (sub == sys.subapps.end()) {
      leaf_at[global] = leaves.size();
      leaves.push_back({global, local, resource, b.type, b.parameters});
      return;
    }
    subapp_instances.insert(global);
    for (const ParameterSpec& p : b.parameters) pin_values.push_back({global + "." + p.port, p});
    for (const BlockSpec& inner : sub->second->body.blocks)
      add(inner, global + "." + inner.name, local + "." + inner.name, resource);
    for (const ConnectionSpec& c : sub->second->body.connections) {
      ConnectionSpec q = c;
      q.source = global + "." + c.source;
      q.destination = global + "." + c.destination;
      edges.push_back(std::move(q));
    }
  }

  bool is_pin(const std::string& end) const {
    const auto dot = end.rfind('.');
    return dot != std::string::npos && subapp_instances.count(end.substr(0, dot));
  }

  /// The leaf ports an end reaches through pins (itself if it is a leaf's).
  void reach(const std::string& end, std::vector<std::pair<std::string, ConnectionKind>>& out,
             ConnectionKind kind, int depth = 0) const {
    if (!is_pin(end)) {
      out.push_back({end, kind});
      return;
    }
    if (depth > 64) return;  // a loop of pins leads nowhere
    for (const ConnectionSpec& e : edges) {
      if (e.source == end)
        reach(e.destination, out, kind == ConnectionKind::Auto ? e.kind : kind, depth + 1);
    }
  }

  /// "Global.PORT" of a leaf -> the leaf and ".PORT" (the longest leaf name in front).
  std::optional<std::pair<const Leaf*, std::string>> leaf_port(const std::string& end) const {
    for (auto dot = end.rfind('.'); dot != std::string::npos && dot > 0;
         dot = end.rfind('.', dot - 1)) {
      if (auto it = leaf_at.find(end.substr(0, dot)); it != leaf_at.end())
        return std::make_pair(&leaves[it->second], end.substr(dot));
    }
    return std::nullopt;
  }
};

}  // namespace

Result<std::string> boot_file_text(const SystemSpec& sys, const std::string& device,
                                   const std::set<std::string>& resources) {
  const DeviceSpec* dev = nullptr;
  for (const DeviceSpec& d : sys.devices) {
    if (d.name == device) dev = &d;
  }
  if (!dev) return Error{sys.file.string() + ": no device named '" + device + "'"};
  auto net = system_network(sys, "", "");
  if (!net) return net.error();
  Flattening f{sys, {}, {}, {}, {}, {}};
  for (const BlockSpec& b : net->blocks) {
    if (b.resource.rfind(device + ".", 0) != 0) continue;
    const std::string own = b.resource + ".";
    const std::string local =
        b.name.rfind(own, 0) == 0 ? b.name.substr(own.size()) : b.name.substr(b.name.find('.') + 1);
    f.add(b, b.name, local, b.resource);
  }
  for (const ConnectionSpec& c : net->connections) f.edges.push_back(c);
  // Pin values reach the inputs their pins lead to.
  for (const auto& [pin, p] : f.pin_values) {
    std::vector<std::pair<std::string, ConnectionKind>> ends;
    f.reach(pin, ends, ConnectionKind::Auto);
    for (const auto& [end, kind] : ends) {
      if (auto lp = f.leaf_port(end)) {
        Leaf& leaf = f.leaves[f.leaf_at.at(lp->first->global)];
        leaf.parameters.push_back({lp->second.substr(1), p.value, p.where});
      }
    }
  }
  // %NAME% in values: the 4diac IDE's virtual DNS beside the system file, as the IDE sends them.
  if (const auto dns_file = sys.file.parent_path() / "virtualDNS.dns";
      !sys.file.empty() && std::filesystem::exists(dns_file)) {
    auto dns = load_virtual_dns(dns_file);
    if (!dns) return dns.error();
    NetworkSpec values;
    for (const Leaf& l : f.leaves)
      values.blocks.push_back({l.global, l.type, l.parameters, {}, {}});
    if (auto r = substitute_dns(values, *dns); !r) return r.error();
    for (std::size_t i = 0; i < f.leaves.size(); ++i)
      f.leaves[i].parameters = values.blocks[i].parameters;
  }
  // Connections from a leaf's port to every leaf port it reaches, per resource.
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> wired;
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  for (const ConnectionSpec& c : f.edges) {
    if (f.is_pin(c.source)) continue;
    auto from = f.leaf_port(c.source);
    std::vector<std::pair<std::string, ConnectionKind>> ends;
    f.reach(c.destination, ends, c.kind);
    for (const auto& [end, kind] : ends) {
      auto to = f.leaf_port(end);
      if (!from && !to) continue;  // between other devices
      if (!from || !to || from->first->resource != to->first->resource) {
        // As the IDE deploys: a connection between resources (or devices) is not deployed;
        // PUBLISH/SUBSCRIBE or CLIENT/SERVER blocks carry such a link.
        log::warn(c.where.str() + ": " + c.source + " -> " + end +
                  " joins two resources: not deployed (a boot file's connections stay in one "
                  "resource; link resources with PUBLISH/SUBSCRIBE)");
        continue;
      }
      const std::string s = from->first->local + from->second, d = to->first->local + to->second;
      if (seen.insert({from->first->resource, s, d}).second)
        wired[from->first->resource].push_back({s, d});
    }
  }
  std::string out;
  int id = 0;
  auto line = [&](const std::string& dst, const std::string& body) {
    out += dst + ";<Request ID=\"" + std::to_string(id++) + "\" " + body + "\n";
  };
  for (const std::string& r : resources) {
    bool found = false;
    for (const ResourceSpec& x : dev->resources) found = found || x.name == r;
    if (!found)
      return Error{sys.file.string() + ": device '" + device + "' has no resource '" + r + "'"};
  }
  for (const ResourceSpec& r : dev->resources) {
    if (!resources.empty() && !resources.count(r.name)) continue;
    const std::string key = dev->name + "." + r.name;
    bool used = false;
    for (const Leaf& l : f.leaves) used = used || l.resource == key;
    if (!used) continue;
    line("", "Action=\"CREATE\"><FB Name=\"" + r.name + "\" Type=\"" + r.type + "\" /></Request>");
    for (const ParameterSpec& p : r.parameters)
      line("", "Action=\"WRITE\"><Connection Source=\"" + ide_escaped(p.value) +
                   "\" Destination=\"" + r.name + "." + p.port + "\" /></Request>");
    for (const Leaf& l : f.leaves) {
      if (l.resource != key) continue;
      // The resource type's own blocks (an EMB_RES's START) are not created: the resource has them.
      if (r.type == "EMB_RES" && l.local == "START" && l.type == "E_RESTART") continue;
      line(r.name,
           "Action=\"CREATE\"><FB Name=\"" + l.local + "\" Type=\"" + l.type + "\" /></Request>");
      for (const ParameterSpec& p : l.parameters)
        line(r.name, "Action=\"WRITE\"><Connection Source=\"" + ide_escaped(p.value) +
                         "\" Destination=\"" + l.local + "." + p.port + "\" /></Request>");
    }
    for (const auto& [s, d] : wired[key])
      line(r.name, "Action=\"CREATE\"><Connection Source=\"" + s + "\" Destination=\"" + d +
                       "\" /></Request>");
    line(r.name, "Action=\"START\"/>");
  }
  if (out.empty()) return Error{sys.file.string() + ": device '" + device + "' runs nothing"};
  return out;
}

}  // namespace jb::rt
