#include "jointblocks/runtime/network.hpp"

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

namespace {

struct Node {
  std::string path;
  Node* parent = nullptr;  ///< the composite instance whose body holds this node (null: top)
  const CompositeType* composite = nullptr;
  std::unique_ptr<Block> owned;
  Block* leaf = nullptr;
  Resource* resource = nullptr;
  const BlockSpec* spec = nullptr;
  std::map<std::string, Node*, std::less<>> children;  ///< composites: the body's blocks
  std::vector<const ParameterSpec*> parameters;
  /// A composite with plugs or sockets: its interface with each adapter's ports added as
  /// "Name.Port" (the way a leaf block declares them), so that connections reach them.
  std::unique_ptr<BlockInterface> expanded;

  const BlockInterface& interface() const {
    if (expanded) return *expanded;
    return composite ? composite->interface : leaf->interface();
  }
};

/// One end of a connection: a port of a node, or (inside a composite) the composite's own
/// interface port, which runs the other way.
struct End {
  Node* node = nullptr;
  std::string port;
  bool inner = false;  ///< true: `node` is the composite and this is its interface seen from inside
  bool operator<(const End& o) const {
    return std::tie(node, port, inner) < std::tie(o.node, o.port, o.inner);
  }
};

struct ScopedConnection {
  ConnectionKind kind;
  End source;
  End destination;
  const SourceLocation* where;
};

class Builder {
 public:
  Builder(const TypeLibrary& types, const Placement& placement)
      : types_(types), placement_(placement) {}

  Result<BuiltNetwork> build(const NetworkSpec& spec) {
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

 private:
  Error error(const SourceLocation& where, const std::string& what) const {
    return Error{where.str() + ": " + what};
  }

  /// The device of a resource that runs in another process, or null.
  const std::string* remote_device(const Resource* r) const {
    auto it = placement_.remote_devices.find(r);
    return it == placement_.remote_devices.end() ? nullptr : &it->second;
  }

  Result<bool> instantiate(const NetworkSpec& net, Node* scope_owner, Resource* inherited) {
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
        return error(b.where,
                     "block '" + b.name + "' is not mapped to any resource (add a Mapping)");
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

  Result<bool> apply_parameters(Node& n) {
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

  /// "A.P" -> node A, port P; "P" -> the scope owner's own interface port (inside a composite).
  /// Block names may hold dots at the top level ("App.FB" in a system), ports too ("Plug.EV"):
  /// the longest block name that prefixes the text wins.
  Result<End> parse_end(const std::string& text, Node* owner, const SourceLocation& where) {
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

  /// The adapter type and role of an adapter port at an end.
  const AdapterPortInfo* find_adapter(const End& e) const {
    const BlockInterface& iface = e.node->interface();
    for (const auto& p : iface.plugs) {
      if (p.name == e.port) return &p;
    }
    for (const auto& p : iface.sockets) {
      if (p.name == e.port) return &p;
    }
    return nullptr;
  }

  Result<bool> collect_connections(const NetworkSpec& net, Node* owner) {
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
      if (c.kind == ConnectionKind::Auto) {
        const ConnectionKind k = port_index(*s, ConnectionKind::Event, true) >= 0
                                     ? ConnectionKind::Event
                                     : ConnectionKind::Data;
        connections_.push_back({k, *s, *d, &c.where});
        continue;
      }
      if (c.kind != ConnectionKind::Adapter) {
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
        return error(c.where, "adapter types differ: " + c.source + " is " + sp->adapter_type +
                                  ", " + c.destination + " is " + dp->adapter_type);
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

  /// Is `e` a source of kind `k` (an output seen from outside, an interface input seen inside)?
  static int port_index(const End& e, ConnectionKind k, bool as_source) {
    const BlockInterface& iface = e.node->interface();
    const bool outward = as_source != e.inner;  // outside: a source is an output
    if (k == ConnectionKind::Event) {
      return outward ? iface.find_event_output(e.port) : iface.find_event_input(e.port);
    }
    return outward ? iface.find_data_output(e.port) : iface.find_data_input(e.port);
  }

  std::string describe(const End& e) const {
    return e.inner ? e.node->path + " (interface)." + e.port : e.node->path + "." + e.port;
  }

  Result<bool> check_end(const ScopedConnection& c, const End& e, bool as_source) {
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
    return error(
        *c.where,
        "no " + std::string(c.kind == ConnectionKind::Event ? "event" : "data") + " port '" +
            e.port + "' on " + (e.inner ? "the interface of " : "") + e.node->path + " (" +
            (e.node->composite ? e.node->composite->name : e.node->leaf->type_name()) + ")");
  }

  static const DataType* data_type_at(const End& e, bool as_source) {
    const BlockInterface& iface = e.node->interface();
    const bool outward = as_source != e.inner;
    const int i = outward ? iface.find_data_output(e.port) : iface.find_data_input(e.port);
    const auto& ports = outward ? iface.data_outputs : iface.data_inputs;
    if (e.node->leaf)
      return outward ? &e.node->leaf->data_output_type(i) : &e.node->leaf->data_input_type(i);
    return ports[static_cast<std::size_t>(i)].type;
  }

  Result<bool> wire_data() {
    std::map<End, const ScopedConnection*> source_of;
    for (const auto& c : connections_) {
      if (c.kind != ConnectionKind::Data) continue;
      if (auto r = check_end(c, c.source, true); !r) return r;
      if (auto r = check_end(c, c.destination, false); !r) return r;
      auto [it, fresh] = source_of.emplace(c.destination, &c);
      if (!fresh) {
        return error(*c.where, "data input " + describe(c.destination) +
                                   " already has a connection (from " +
                                   describe(it->second->source) + "); a data input takes one");
      }
    }
    // Resolve every leaf data input back to its origin.
    for (Node* n : leaves_) {
      const auto& ins = n->leaf->interface().data_inputs;
      for (std::size_t i = 0; i < ins.size(); ++i) {
        End at{n, ins[i].name, false};
        const ScopedConnection* first = nullptr;
        for (int hops = 0; hops < 256; ++hops) {
          auto it = source_of.find(at);
          if (it == source_of.end()) {
            // A composite's interface input with no connection outside: its parameter, if any.
            if (at.inner || !at.node->composite) break;
            break;
          }
          const ScopedConnection* c = it->second;
          if (!first) first = c;
          const End& s = c->source;
          if (s.node->leaf) {
            if (auto r = connect_channel(*c, *s.node, s.port, *n, static_cast<int>(i)); !r)
              return r;
            break;
          }
          if (!s.inner) {  // a composite's output, from outside: continue inside
            at = End{s.node, s.port, true};
            continue;
          }
          // A composite's interface input, from inside: continue outside, or take its parameter.
          const End outside{s.node, s.port, false};
          if (source_of.count(outside)) {
            at = outside;
            continue;
          }
          if (auto r = apply_composite_parameter(*s.node, s.port, *n, static_cast<int>(i), *c); !r)
            return r;
          break;
        }
      }
    }
    // Type-check every connection between leaf ports (composite pass-throughs are checked at the
    // leaves).
    return true;
  }

  /// A connection whose source converts implicitly to its destination's type (INT to DINT,
  /// UINT to REAL): the destination reads a channel of its own type, written from the source's
  /// on every publish. Between processes the wire carries the source's type and nothing
  /// converts it on the way yet: that is refused, naming the conversion block to use instead.
  Result<bool> connect_converting(const ScopedConnection& c, Node& src, int o, Node& dst, int input,
                                  const DataType& to) {
    const DataType& from = src.leaf->data_output_type(o);
    const bool src_remote = remote_device(src.resource), dst_remote = remote_device(dst.resource);
    if (src_remote && dst_remote) return true;  // both in another process: that one wires it
    if (src_remote || dst_remote)
      return error(*c.where, "an implicit conversion from " + from.name() + " to " + to.name() +
                                 " between processes is not supported yet: convert with F_" +
                                 from.name() + "_TO_" + to.name() + " on one side");
    DataChannel* ch = src.leaf->data_output_channel(o);
    auto converted = std::make_unique<DataChannel>(to);
    convert_implicitly(from, ch->data(), to, converted->data());
    ch->add_converting_mirror(src.resource == dst.resource ? nullptr : dst.resource,
                              converted.get());
    dst.leaf->connect_data_input(input, converted.get());
    mirrors_.emplace_back(dst.resource, std::move(converted));
    return true;
  }

  /// Connections between two generic ports, typed once one end is: an output from its block's
  /// inputs (F_ADD's OUT from IN1 and IN2, through a chain of generic blocks), an input from its
  /// siblings (a loop of generic blocks), and at last an output nothing else types by its
  /// class's default (F_LEN's ANY_INT OUT into an F_ADD: LINT; a C++ block's ANY output too).
  /// What not even that types is an error naming the connection.
  Result<bool> resolve_pending_links() {
    while (!pending_links_.empty()) {
      std::vector<PendingLink> open;
      bool progress = false;
      for (const PendingLink& l : std::exchange(pending_links_, {})) {
        const int o = l.src->leaf->interface().find_data_output(l.out_port);
        if (l.src->leaf->data_output_type(o).is_any() &&
            l.dst->leaf->data_input_type(l.input).is_any()) {
          open.push_back(l);
          continue;
        }
        if (auto r = connect_channel(*l.c, *l.src, l.out_port, *l.dst, l.input); !r) return r;
        progress = true;
      }
      pending_links_.insert(pending_links_.end(), open.begin(), open.end());
      if (progress || pending_links_.empty()) continue;
      for (Node* n : leaves_) progress = n->leaf->type_outputs_from_inputs() > 0 || progress;
      if (progress) continue;
      // A source none of whose inputs waits for a link: its open inputs are typed like their
      // siblings (F_ADD's IN2 := 1 beside a DINT IN1), and then its outputs can be.
      for (const PendingLink& l : pending_links_) {
        const bool waits = std::any_of(pending_links_.begin(), pending_links_.end(),
                                       [&](const PendingLink& o) { return o.dst == l.src; });
        if (waits) continue;
        l.src->leaf->type_inputs_from_siblings();
        progress = l.src->leaf->type_outputs_from_inputs() > 0 || progress;
      }
      if (progress) continue;
      for (const PendingLink& l : pending_links_) {
        l.dst->leaf->type_inputs_from_siblings();
        progress = !l.dst->leaf->data_input_type(l.input).is_any() || progress;
      }
      if (progress) continue;
      for (const PendingLink& l : pending_links_) {
        const int o = l.src->leaf->interface().find_data_output(l.out_port);
        const DataType& cls = l.src->leaf->data_output_type(o);
        progress = l.src->leaf->resolve_generic_output(o, st::generic_default(cls)) || progress;
      }
      if (progress) continue;
      const PendingLink& l = pending_links_.front();
      return error(*l.c->where, "both ends are generic (ANY): " + l.src->path + "." + l.out_port +
                                    " -> " + l.dst->path + "; connect a typed port to one of them");
    }
    return true;
  }

  /// Every generic port typed (an input left open like its siblings, else by its untyped
  /// literal's form: TRUE a BOOL, 2.5 an LREAL, 'a' a STRING; else its class's default), and
  /// the blocks whose code depends on their types compiled.
  Result<bool> finish_typing() {
    for (Node* n : leaves_) n->leaf->type_inputs_from_siblings();
    // Literals by their form: those that say their kind (TRUE, 2.5, 'a', T#1s) first, so that an
    // integer beside them takes their type (IN1 := 1 beside IN2 := 2.5: both LREAL); then the
    // integers, as their class's default.
    for (bool integers : {false, true}) {
      for (const DeferredParameter& d : deferred_parameters_) {
        const DataType& t = d.node->leaf->data_input_type(d.input);
        if (!t.is_any()) continue;
        if (const DataType* lt = st::literal_type(d.parameter->value, t, integers))
          d.node->leaf->resolve_generic_input(d.input, *lt);
      }
      if (!integers)
        for (Node* n : leaves_) n->leaf->type_inputs_from_siblings();
    }
    for (Node* n : leaves_) {
      auto r = n->leaf->finish_typing();
      if (!r) return error(n->spec ? n->spec->where : SourceLocation{}, r.error().message);
    }
    for (Node* n : leaves_) {
      auto r = n->leaf->place_inputs_in_connections();
      if (!r) return error(n->spec ? n->spec->where : SourceLocation{}, r.error().message);
    }
    return true;
  }

  /// Untyped literals on generic inputs, once wiring has typed the inputs, by their own
  /// connection or a sibling's (F_AND's IN1 connected to a BOOL types IN2 too). One still generic
  /// stays empty, as it would unset.
  Result<bool> apply_deferred_parameters() {
    for (const DeferredParameter& d : deferred_parameters_) {
      Block& b = *d.node->leaf;
      const DataType& t = b.data_input_type(d.input);
      if (t.is_any()) continue;
      // Read in place from its connection: every event replaces the value anyway, and the
      // channel is not the input's to write.
      const DataChannel* ch = b.input_channel(d.input);
      void* storage = b.data_input_storage(d.input);
      std::string err;
      if (ch == nullptr || ch->data() != storage) err = t.parse(d.parameter->value, storage);
      if (!err.empty()) {
        return error(d.parameter->where,
                     "parameter " + d.node->path + "." + d.parameter->port + ": " + err);
      }
    }
    return true;
  }

  Result<bool> apply_composite_parameter(Node& composite, const std::string& port, Node& leaf,
                                         int input, const ScopedConnection& c) {
    for (const ParameterSpec* p : composite.parameters) {
      if (p->port != port) continue;
      const DataType& t = leaf.leaf->data_input_type(input);
      if (auto err = t.parse(p->value, leaf.leaf->data_input_storage(input)); !err.empty()) {
        return error(p->where, "parameter " + composite.path + "." + port + ": " + err);
      }
      return true;
    }
    // The composite interface's initial value.
    const auto& ins = composite.composite->interface.data_inputs;
    const int ci = composite.composite->interface.find_data_input(port);
    if (ci >= 0 && !ins[static_cast<std::size_t>(ci)].initial.empty()) {
      const DataType& t = leaf.leaf->data_input_type(input);
      if (auto err = t.parse(ins[static_cast<std::size_t>(ci)].initial,
                             leaf.leaf->data_input_storage(input));
          !err.empty()) {
        return error(*c.where, "initial value of " + composite.path + "." + port + ": " + err);
      }
    }
    return true;
  }

  Result<bool> connect_channel(const ScopedConnection& c, Node& src, const std::string& out_port,
                               Node& dst, int input) {
    const int o = src.leaf->interface().find_data_output(out_port);
    const DataType* st = &src.leaf->data_output_type(o);
    const DataType* dt = &dst.leaf->data_input_type(input);
    if (st->is_any() && !dt->is_any()) src.leaf->type_outputs_from_inputs();  // its own first
    st = &src.leaf->data_output_type(o);
    if (st->is_any() && !dt->is_any()) {
      if (!src.leaf->resolve_generic_output(o, *dt))
        return error(*c.where, "generic output " + src.path + "." + out_port + " (" + st->name() +
                                   ") cannot be " + dt->name());
      st = dt;
    }
    if (dt->is_any() && !st->is_any()) {
      if (!dst.leaf->resolve_generic_input(input, *st)) {
        const std::string port =
            dst.path + "." +
            dst.leaf->interface().data_inputs[static_cast<std::size_t>(input)].name;
        if (!dt->accepts(*st)) {
          return error(*c.where, "generic input " + port + " (" + dt->name() + ") cannot take " +
                                     src.path + "." + out_port + "'s " + st->name());
        }
        return error(*c.where,
                     "generic input " + port + " already has another type than " + st->name());
      }
      dt = st;  // an untyped parameter on it is applied by apply_deferred_parameters()
    }
    if (st->is_any() && dt->is_any()) {
      // Typed later, from either end (resolve_pending_links): F_ADD -> F_ADD types itself.
      pending_links_.push_back({&c, &src, out_port, &dst, input});
      return true;
    }
    if (st != dt && same_type(*st, *dt)) dt = st;  // arrays of two files' ArraySize
    if (st != dt && st::converts_implicitly(*st, *dt))
      return connect_converting(c, src, o, dst, input, *dt);
    if (st != dt) {
      return error(*c.where,
                   "type mismatch: " + src.path + "." + out_port + " is " + st->name() + ", " +
                       dst.path + "." +
                       dst.leaf->interface().data_inputs[static_cast<std::size_t>(input)].name +
                       " is " + dt->name());
    }
    if (const auto* sd = remote_device(src.resource), *dd = remote_device(dst.resource); sd || dd) {
      // Another process's device at one end (or both: then that process wires it).
      if (sd && !dd) {
        auto mirror = std::make_unique<DataChannel>(*st);
        placement_.links->local_reader(src.leaf, o, *sd, dst.resource, mirror.get());
        dst.leaf->connect_data_input(input, mirror.get());
        mirrors_.emplace_back(dst.resource, std::move(mirror));
      } else if (dd && !sd) {
        src.leaf->data_output_channel(o);  // published on every event WITH it
        placement_.links->remote_reader(src.leaf, o, *dd);
      }
      return true;
    }
    DataChannel* ch = src.leaf->data_output_channel(o);
    if (src.resource == dst.resource) {
      dst.leaf->connect_data_input(input, ch);
    } else {
      auto mirror = std::make_unique<DataChannel>(*st);
      st->copy(mirror->data(), ch->data());
      ch->add_mirror(dst.resource, mirror.get());
      dst.leaf->connect_data_input(input, mirror.get());
      mirrors_.emplace_back(dst.resource, std::move(mirror));
    }
    return true;
  }

  Result<bool> wire_events() {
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
              if ((sd || dd) && d.node->leaf->event_carried_by_drive(ei)) continue;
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

  const TypeLibrary& types_;
  const Placement& placement_;
  std::unique_ptr<Node> top_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<Node*> leaves_;
  struct DeferredParameter {
    Node* node;
    int input;
    const ParameterSpec* parameter;
  };
  std::vector<DeferredParameter> deferred_parameters_;
  struct PendingLink {
    const ScopedConnection* c;
    Node* src;
    std::string out_port;
    Node* dst;
    int input;
  };
  std::vector<PendingLink> pending_links_;
  std::vector<std::pair<const NetworkSpec*, Node*>> pending_scopes_;
  std::vector<ScopedConnection> connections_;
  std::vector<std::pair<Resource*, std::unique_ptr<DataChannel>>> mirrors_;
  int depth_ = 0;
};

}  // namespace

Result<BuiltNetwork> build_network(const NetworkSpec& spec, const TypeLibrary& types,
                                   const Placement& placement) {
  Builder b(types, placement);
  return b.build(spec);
}

}  // namespace jb::rt
