// The builder's data connections and typing: channels, implicit conversions, generic ports
// typed from either end, parameters of generic inputs, links to other processes
// (network_builder.hpp).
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

Result<bool> Builder::wire_data() {
  std::map<End, const ScopedConnection*> source_of;
  for (const auto& c : connections_) {
    if (c.kind != ConnectionKind::Data) continue;
    if (auto r = check_end(c, c.source, true); !r) return r;
    if (auto r = check_end(c, c.destination, false); !r) return r;
    auto [it, fresh] = source_of.emplace(c.destination, &c);
    if (!fresh) {
      return error(*c.where, "data input " + describe(c.destination) +
                                 " already has a connection (from " + describe(it->second->source) +
                                 "); a data input takes one");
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
          if (auto r = connect_channel(*c, *s.node, s.port, *n, static_cast<int>(i)); !r) return r;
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

Result<bool> Builder::connect_converting(const ScopedConnection& c, Node& src, int o, Node& dst,
                                         int input, const DataType& to) {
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
  ch->add_converting_mirror(src.resource == dst.resource ? nullptr : dst.resource, converted.get());
  dst.leaf->connect_data_input(input, converted.get());
  mirrors_.emplace_back(dst.resource, std::move(converted));
  return true;
}

Result<bool> Builder::resolve_pending_links() {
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
    // A literal that says its type (T#1s, 'a', 2.5, INT#5) on a generic input: that input is typed
    // from it, and its siblings then, before a generic source falls back to its default (a
    // SUBSCRIBE's RD_1 into F_EQ.IN1 beside IN2 := T#1s is a TIME, not a LINT).
    for (const DeferredParameter& d : deferred_parameters_) {
      if (!d.node->leaf->data_input_type(d.input).is_any()) continue;
      if (const DataType* lt =
              st::literal_type(d.parameter->value, d.node->leaf->data_input_type(d.input), false))
        progress = d.node->leaf->resolve_generic_input(d.input, *lt) || progress;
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

Result<bool> Builder::finish_typing() {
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

Result<bool> Builder::apply_deferred_parameters() {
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

Result<bool> Builder::apply_composite_parameter(Node& composite, const std::string& port,
                                                Node& leaf, int input, const ScopedConnection& c) {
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

Result<bool> Builder::connect_channel(const ScopedConnection& c, Node& src,
                                      const std::string& out_port, Node& dst, int input) {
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
          dst.path + "." + dst.leaf->interface().data_inputs[static_cast<std::size_t>(input)].name;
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

}  // namespace jb::rt::detail
