// The builder of a network from its spec (build_network): its tree of nodes and its steps,
// shared by the files that define them (network.cpp: the blocks and their parameters;
// network_connections.cpp: connection ends and events; network_data.cpp: data connections and
// typing). Internal to the runtime.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "jointblocks/runtime/network.hpp"

namespace jb::rt::detail {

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

  Result<BuiltNetwork> build(const NetworkSpec& spec);

 private:
  Error error(const SourceLocation& where, const std::string& what) const {
    return Error{where.str() + ": " + what};
  }

  /// The device of a resource that runs in another process, or null.
  const std::string* remote_device(const Resource* r) const {
    auto it = placement_.remote_devices.find(r);
    return it == placement_.remote_devices.end() ? nullptr : &it->second;
  }

  Result<bool> instantiate(const NetworkSpec& net, Node* scope_owner, Resource* inherited);

  Result<bool> apply_parameters(Node& n);

  /// "A.P" -> node A, port P; "P" -> the scope owner's own interface port (inside a composite).
  /// Block names may hold dots at the top level ("App.FB" in a system), ports too ("Plug.EV"):
  /// the longest block name that prefixes the text wins.
  Result<End> parse_end(const std::string& text, Node* owner, const SourceLocation& where);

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

  Result<bool> collect_connections(const NetworkSpec& net, Node* owner);

  /// Is `e` a source of kind `k` (an output seen from outside, an interface input seen inside)?
  static int port_index(const End& e, ConnectionKind k, bool as_source);

  std::string describe(const End& e) const {
    return e.inner ? e.node->path + " (interface)." + e.port : e.node->path + "." + e.port;
  }

  Result<bool> check_end(const ScopedConnection& c, const End& e, bool as_source);

  static const DataType* data_type_at(const End& e, bool as_source);

  Result<bool> wire_data();

  /// A connection whose source converts implicitly to its destination's type (INT to DINT,
  /// UINT to REAL): the destination reads a channel of its own type, written from the source's
  /// on every publish. Between processes the wire carries the source's type and nothing
  /// converts it on the way yet: that is refused, naming the conversion block to use instead.
  Result<bool> connect_converting(const ScopedConnection& c, Node& src, int o, Node& dst, int input,
                                  const DataType& to);

  /// Connections between two generic ports, typed once one end is: an output from its block's
  /// inputs (F_ADD's OUT from IN1 and IN2, through a chain of generic blocks), an input from its
  /// siblings (a loop of generic blocks), and at last an output nothing else types by its
  /// class's default (F_LEN's ANY_INT OUT into an F_ADD: LINT; a C++ block's ANY output too).
  /// What not even that types is an error naming the connection.
  Result<bool> resolve_pending_links();

  /// Every generic port typed (an input left open like its siblings, else by its untyped
  /// literal's form: TRUE a BOOL, 2.5 an LREAL, 'a' a STRING; else its class's default), and
  /// the blocks whose code depends on their types compiled.
  Result<bool> finish_typing();

  /// Untyped literals on generic inputs, once wiring has typed the inputs, by their own
  /// connection or a sibling's (F_AND's IN1 connected to a BOOL types IN2 too). One still generic
  /// stays empty, as it would unset.
  Result<bool> apply_deferred_parameters();

  Result<bool> apply_composite_parameter(Node& composite, const std::string& port, Node& leaf,
                                         int input, const ScopedConnection& c);

  Result<bool> connect_channel(const ScopedConnection& c, Node& src, const std::string& out_port,
                               Node& dst, int input);

  Result<bool> wire_events();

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

}  // namespace jb::rt::detail
