// The builder's connections: their ends resolved through composites and adapters, checked, and
// the event connections wired (network_builder.hpp).
#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/implicit_conversion.hpp"
#include "jointblocks/runtime/remote_links.hpp"
#include "jointblocks/st/program.hpp"
#include "jointblocks/st/st_block.hpp"
#include "network_builder.hpp"

#include <algorithm>
#include <functional>
#include <set>

namespace jb::rt::detail {

Result<End> Builder::parse_end(const std::string& text, Node* owner, const SourceLocation& where) {
  for (auto pos = text.rfind('.'); pos != std::string::npos;
       pos = pos == 0 ? std::string::npos : text.rfind('.', pos - 1)) {
    auto it = owner->children.find(std::string_view(text).substr(0, pos));
    if (it != owner->children.end()) return End{it->second, text.substr(pos + 1), false};
    if (pos == 0) break;
  }
  if (owner != top_.get()) return End{owner, text, true};  // the composite's own interface port
  const auto dot = text.find('.');
  if (dot == std::string::npos)
    return error(where, "'" + text + "' names no block (expected Block.Port)");
  return error(where, "no block named '" + text.substr(0, text.rfind('.')) + "'");
}

Result<bool> Builder::collect_connections(const NetworkSpec& net, Node* owner) {
  std::set<std::tuple<ConnectionKind, std::string, std::string>> seen;
  for (const ConnectionSpec& c : net.connections) {
    // The IDE can write one connection twice (OPCUATests.sys holds 28 such): FORTE makes it
    // once, and so does this runtime, with a warning.
    if (!seen.insert({c.kind, c.source, c.destination}).second) {
      log::warn(c.where.str() + ": the same connection again: made once");
      continue;
    }
    auto s = parse_end(c.source, owner, c.where);
    if (!s) return s.error();
    auto d = parse_end(c.destination, owner, c.where);
    if (!d) return d.error();
    // A boot file does not say a connection's kind: the source port does (an adapter, an event
    // or a data port).
    const bool auto_adapter = c.kind == ConnectionKind::Auto && find_adapter(*s) != nullptr;
    if (c.kind == ConnectionKind::Auto && !auto_adapter) {
      const ConnectionKind k = port_index(*s, ConnectionKind::Event, true) >= 0
                                   ? ConnectionKind::Event
                                   : ConnectionKind::Data;
      connections_.push_back({k, *s, *d, &c.where});
      continue;
    }
    if (c.kind != ConnectionKind::Adapter && !auto_adapter) {
      connections_.push_back({c.kind, *s, *d, &c.where});
      continue;
    }
    // Expand the adapter connection into what it bundles. Inside a composite, its own adapter
    // port plays the other role.
    const AdapterPortInfo* sp = find_adapter(*s);
    const AdapterPortInfo* dp = find_adapter(*d);
    if (!sp) return error(c.where, "'" + c.source + "' is not a plug or socket");
    if (!dp) return error(c.where, "'" + c.destination + "' is not a plug or socket");
    if (sp->adapter_type != dp->adapter_type) {
      return error(c.where, "adapter types differ: " + c.source + " is " + sp->adapter_type + ", " +
                                c.destination + " is " + dp->adapter_type);
    }
    auto at = types_.adapters.find(sp->adapter_type);
    if (at == types_.adapters.end())
      return error(c.where, "unknown adapter type '" + sp->adapter_type + "'");
    const bool s_plug = sp->plug != s->inner;
    const bool d_plug = dp->plug != d->inner;
    if (s_plug == d_plug) return error(c.where, "an adapter connection joins a plug to a socket");
    const End& plug = s_plug ? *s : *d;
    const End& sock = s_plug ? *d : *s;
    const BlockInterface& a = at->second->interface;
    auto q = [](const End& e, const std::string& port) {
      return End{e.node, e.port + "." + port, e.inner};
    };
    for (const auto& e : a.event_outputs)
      connections_.push_back({ConnectionKind::Event, q(plug, e.name), q(sock, e.name), &c.where});
    for (const auto& e : a.event_inputs)
      connections_.push_back({ConnectionKind::Event, q(sock, e.name), q(plug, e.name), &c.where});
    for (const auto& e : a.data_outputs)
      connections_.push_back({ConnectionKind::Data, q(plug, e.name), q(sock, e.name), &c.where});
    for (const auto& e : a.data_inputs)
      connections_.push_back({ConnectionKind::Data, q(sock, e.name), q(plug, e.name), &c.where});
  }
  return true;
}

int Builder::port_index(const End& e, ConnectionKind k, bool as_source) {
  const BlockInterface& iface = e.node->interface();
  const bool outward = as_source != e.inner;  // outside: a source is an output
  if (k == ConnectionKind::Event) {
    return outward ? iface.find_event_output(e.port) : iface.find_event_input(e.port);
  }
  return outward ? iface.find_data_output(e.port) : iface.find_data_input(e.port);
}

Result<bool> Builder::check_end(const ScopedConnection& c, const End& e, bool as_source) {
  if (port_index(e, c.kind, as_source) >= 0) return true;
  const ConnectionKind other =
      c.kind == ConnectionKind::Event ? ConnectionKind::Data : ConnectionKind::Event;
  const std::string role = as_source ? "source" : "destination";
  if (port_index(e, other, as_source) >= 0) {
    return error(*c.where,
                 std::string(c.kind == ConnectionKind::Event ? "event connection to data port "
                                                             : "data connection to event port ") +
                     describe(e));
  }
  if (port_index(e, c.kind, !as_source) >= 0) {
    return error(*c.where,
                 describe(e) + " cannot be a connection's " + role + " (wrong direction)");
  }
  return error(*c.where,
               "no " + std::string(c.kind == ConnectionKind::Event ? "event" : "data") + " port '" +
                   e.port + "' on " + (e.inner ? "the interface of " : "") + e.node->path + " (" +
                   (e.node->composite ? e.node->composite->name : e.node->leaf->type_name()) + ")");
}

const DataType* Builder::data_type_at(const End& e, bool as_source) {
  const BlockInterface& iface = e.node->interface();
  const bool outward = as_source != e.inner;
  const int i = outward ? iface.find_data_output(e.port) : iface.find_data_input(e.port);
  const auto& ports = outward ? iface.data_outputs : iface.data_inputs;
  if (e.node->leaf)
    return outward ? &e.node->leaf->data_output_type(i) : &e.node->leaf->data_input_type(i);
  return ports[static_cast<std::size_t>(i)].type;
}

Result<bool> Builder::wire_events() {
  std::map<End, std::vector<const ScopedConnection*>> out_edges;
  for (const auto& c : connections_) {
    if (c.kind != ConnectionKind::Event) continue;
    if (auto r = check_end(c, c.source, true); !r) return r;
    if (auto r = check_end(c, c.destination, false); !r) return r;
    out_edges[c.source].push_back(&c);
  }
  for (Node* n : leaves_) {
    const auto& outs = n->leaf->interface().event_outputs;
    for (std::size_t o = 0; o < outs.size(); ++o) {
      std::set<End> seen;
      std::function<Result<bool>(const End&)> walk = [&](const End& from) -> Result<bool> {
        if (!seen.insert(from).second) return true;
        auto it = out_edges.find(from);
        if (it == out_edges.end()) return true;
        for (const ScopedConnection* c : it->second) {
          const End& d = c->destination;
          if (d.node->leaf) {
            const int ei = d.node->leaf->interface().find_event_input(d.port);
            const auto* sd = remote_device(n->resource);
            const auto* dd = remote_device(d.node->resource);
            if ((sd || dd) && d.node->leaf->event_carried_elsewhere(ei)) continue;
            if (sd && !dd) {
              placement_.links->local_event(
                  n->leaf, static_cast<int>(o), *sd, d.node->resource,
                  EventTarget{d.node->leaf, static_cast<std::uint32_t>(ei)});
              continue;
            }
            if (dd) {
              if (!sd) placement_.links->remote_event(n->leaf, static_cast<int>(o), *dd);
              continue;
            }
            ConnectionSink* remote =
                d.node->resource == n->resource ? nullptr : d.node->resource->inbox_sink();
            n->leaf->add_event_target(static_cast<int>(o),
                                      EventTarget{d.node->leaf, static_cast<std::uint32_t>(ei)},
                                      remote);
          } else if (!d.inner) {
            if (auto r = walk(End{d.node, d.port, true}); !r) return r;  // into a composite
          } else {
            if (auto r = walk(End{d.node, d.port, false}); !r) return r;  // out of a composite
          }
        }
        return true;
      };
      if (auto r = walk(End{n, outs[o].name, false}); !r) return r;
    }
  }
  return true;
}

}  // namespace jb::rt::detail
