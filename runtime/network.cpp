#include "jointblocks/runtime/network.hpp"

#include "network_builder.hpp"

#include "jointblocks/common/log.hpp"
#include "jointblocks/st/st_block.hpp"

#include "jointblocks/runtime/implicit_conversion.hpp"
#include "jointblocks/runtime/remote_links.hpp"
#include "jointblocks/st/program.hpp"

#include <algorithm>
#include <functional>
#include <set>
#include <tuple>
#include <utility>

namespace jb::rt {

std::string SourceLocation::str() const {
  std::string out = file.empty() ? std::string("<network>") : file;
  if (line > 0) out += ":" + std::to_string(line);
  if (!element.empty()) out += ": " + element;
  return out;
}

const DataType* TypeLibrary::find_data_type(std::string_view name) const {
  if (const DataType* t = find_builtin_type(name)) return t;
  if (const DataType* t = registry ? registry->data_type(name) : nullptr) return t;
  if (auto it = data_types.find(name); it != data_types.end()) return it->second.get();
  return nullptr;
}

Block* BuiltNetwork::find(std::string_view path) const {
  auto it = blocks.find(path);
  return it == blocks.end() ? nullptr : it->second;
}

void add_adapter_ports(BlockInterface& iface, const AdapterPortInfo& port,
                       const AdapterType& type) {
  const BlockInterface& a = type.interface;
  auto& ev_out = port.plug ? iface.event_outputs : iface.event_inputs;
  auto& ev_in = port.plug ? iface.event_inputs : iface.event_outputs;
  auto& da_out = port.plug ? iface.data_outputs : iface.data_inputs;
  auto& da_in = port.plug ? iface.data_inputs : iface.data_outputs;
  auto add = [&](const std::vector<EventPortInfo>& events, std::vector<EventPortInfo>& to,
                 const std::vector<DataPortInfo>& data, std::vector<DataPortInfo>& data_to) {
    const int base = static_cast<int>(data_to.size());
    for (const auto& d : data) {
      DataPortInfo q = d;
      q.name = port.name + "." + d.name;
      data_to.push_back(std::move(q));
    }
    for (const auto& e : events) {
      EventPortInfo q = e;
      q.name = port.name + "." + e.name;
      for (int& w : q.with) w += base;
      to.push_back(std::move(q));
    }
  };
  add(a.event_outputs, ev_out, a.data_outputs, da_out);
  add(a.event_inputs, ev_in, a.data_inputs, da_in);
}

namespace detail {

Result<BuiltNetwork> Builder::build(const NetworkSpec& spec) {
  top_ = std::make_unique<Node>();
  if (auto r = instantiate(spec, top_.get(), nullptr); !r) return r.error();
  for (auto& [c, owner] : pending_scopes_) {
    if (auto r = collect_connections(*c, owner); !r) return r.error();
  }
  if (auto r = wire_data(); !r) return r.error();
  if (auto r = resolve_pending_links(); !r) return r.error();
  if (auto r = finish_typing(); !r) return r.error();
  if (auto r = apply_deferred_parameters(); !r) return r.error();
  if (auto r = wire_events(); !r) return r.error();
  for (Node* n : leaves_) n->leaf->finish_wiring();
  // Success: hand everything to the resources.
  BuiltNetwork out;
  for (Node* n : leaves_) {
    out.blocks[n->path] = n->leaf;
    n->resource->adopt(std::move(n->owned));
  }
  for (auto& [r, ch] : mirrors_) r->adopt_channel(std::move(ch));
  return out;
}

Result<bool> Builder::instantiate(const NetworkSpec& net, Node* scope_owner, Resource* inherited) {
  std::map<std::string, Node*, std::less<>>& names = scope_owner->children;
  for (const BlockSpec& b : net.blocks) {
    if (b.name.empty() || (scope_owner != top_.get() && b.name.find('.') != std::string::npos)) {
      return error(b.where, "block name '" + b.name + "' is not a valid identifier");
    }
    if (names.count(b.name))
      return error(b.where, "a block named '" + b.name + "' already exists here");
    if (nodes_.size() >= kMaxBlocks)
      return error(b.where, "the network expands to more than " + std::to_string(kMaxBlocks) +
                                " blocks (composites inside composites), the most this runtime "
                                "builds");
    auto node = std::make_unique<Node>();
    Node* n = node.get();
    n->path = scope_owner == top_.get() ? b.name : scope_owner->path + "." + b.name;
    n->parent = scope_owner == top_.get() ? nullptr : scope_owner;
    n->spec = &b;
    for (const auto& p : b.parameters) n->parameters.push_back(&p);
    if (inherited) {
      n->resource = inherited;
    } else if (!b.resource.empty()) {
      auto it = placement_.resources.find(b.resource);
      if (it == placement_.resources.end()) {
        return error(b.where, "block '" + b.name + "' is mapped to '" + b.resource +
                                  "', which is not a resource here");
      }
      n->resource = it->second;
    } else if (placement_.default_resource) {
      n->resource = placement_.default_resource;
    } else {
      return error(b.where, "block '" + b.name + "' is not mapped to any resource (add a Mapping)");
    }
    names[b.name] = n;
    if (auto it = types_.composites.find(b.type); it != types_.composites.end()) {
      n->composite = it->second.get();
      const BlockInterface& ci = n->composite->interface;
      if (!ci.plugs.empty() || !ci.sockets.empty()) {
        n->expanded = std::make_unique<BlockInterface>(ci);
        for (const auto* list : {&ci.plugs, &ci.sockets}) {
          for (const AdapterPortInfo& a : *list) {
            auto at = types_.adapters.find(a.adapter_type);
            if (at == types_.adapters.end()) {
              return error(b.where, "block '" + b.name + "' (" + b.type +
                                        "): unknown adapter type '" + a.adapter_type + "' of " +
                                        a.name);
            }
            add_adapter_ports(*n->expanded, a, *at->second);
          }
        }
      }
      if (depth_ > kMaxCompositeDepth)
        return error(b.where, "composite types nest deeper than " +
                                  std::to_string(kMaxCompositeDepth) +
                                  " levels (a type containing itself?)");
      ++depth_;
      auto r = instantiate(n->composite->body, n, n->resource);
      --depth_;
      if (!r) return r.error();
    } else {
      Result<std::unique_ptr<Block>> created = Error{};
      if (auto st = types_.interpreted.find(b.type); st != types_.interpreted.end())
        created = st::make_block(*st->second);
      else
        created = types_.registry->create(
            b.type, [this](std::string_view t) { return types_.find_data_type(t); });
      if (!created) return error(b.where, "block '" + b.name + "': " + created.error().message);
      n->owned = std::move(created).value();
      n->leaf = n->owned.get();
      n->leaf->set_identity(n->path, b.type);
      leaves_.push_back(n);
      if (auto r = apply_parameters(*n); !r) return r.error();
    }
    nodes_.push_back(std::move(node));
  }
  pending_scopes_.emplace_back(&net, scope_owner);
  return true;
}

Result<bool> Builder::apply_parameters(Node& n) {
  for (const ParameterSpec* p : n.parameters) {
    const int i = n.leaf->interface().find_data_input(p->port);
    if (i < 0)
      return error(p->where, "block '" + n.path + "' (" + n.leaf->type_name() +
                                 ") has no data input '" + p->port + "'");
    const DataType& t = n.leaf->data_input_type(i);
    if (t.is_any()) {
      // A typed literal (DINT#26) gives a generic input its type; otherwise its connection will.
      const auto hash = p->value.find('#');
      const DataType* lt =
          hash == std::string::npos ? nullptr : find_builtin_type(p->value.substr(0, hash));
      if (lt == nullptr || lt->is_any()) {
        deferred_parameters_.push_back({&n, i, p});  // typed later: by a connection or sibling
        continue;
      }
      if (!n.leaf->resolve_generic_input(i, *lt)) {
        return error(p->where, "parameter " + n.path + "." + p->port + ": a " + lt->name() +
                                   " does not fit this generic input (" + t.name() + ")");
      }
      if (auto err = lt->parse(p->value, n.leaf->data_input_storage(i)); !err.empty()) {
        return error(p->where, "parameter " + n.path + "." + p->port + ": " + err);
      }
      continue;
    }
    if (auto err = t.parse(p->value, n.leaf->data_input_storage(i)); !err.empty()) {
      return error(p->where, "parameter " + n.path + "." + p->port + ": " + err);
    }
  }
  return true;
}

}  // namespace detail

Result<BuiltNetwork> build_network(const NetworkSpec& spec, const TypeLibrary& types,
                                   const Placement& placement) {
  if (!types.registry)
    return Error{
        "build_network: TypeLibrary::registry is not set (the runtime core has no "
        "block type of its own; jb::blocks::standard_registry() holds the standard ones)"};
  detail::Builder b(types, placement);
  return b.build(spec);
}

}  // namespace jb::rt
