// Block networks as IEC 61499 writes them: blocks by name and type with parameters, and
// connections between "Block.Port" names. A NetworkSpec is what the XML loader (or C++ code)
// produces; build_network() resolves it to leaf blocks in resources, with every port resolved to
// an index at connect time. Composite blocks and subapplications are flattened (their interface
// ports are pass-throughs), adapter connections are expanded into the event and data
// connections they bundle. Nothing is built if anything is wrong: every error names the file,
// line and element.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::st {
struct StType;
}

namespace jb::rt {

struct SourceLocation {
  std::string file;
  int line = 0;
  std::string element;  ///< e.g. `FB "Counter"` or `Connection "A.EO" -> "B.EI"`
  std::string str() const;
};

enum class ConnectionKind : std::uint8_t {
  Event,
  Data,
  Adapter,
  Auto,  ///< event or data, decided by the source port (FORTE boot files do not say)
};

struct ParameterSpec {
  std::string port;
  std::string value;  ///< IEC literal
  SourceLocation where;
};

struct BlockSpec {
  std::string name;
  std::string type;
  std::vector<ParameterSpec> parameters;
  SourceLocation where;
  std::string resource;  ///< "Device.Resource" the block is mapped to (empty inside composites)
};

struct ConnectionSpec {
  ConnectionKind kind = ConnectionKind::Event;
  std::string source;
  std::string destination;
  SourceLocation where;
};

struct NetworkSpec {
  std::vector<BlockSpec> blocks;
  std::vector<ConnectionSpec> connections;
};

/// An adapter type (.adp): its events and data as seen from the plug; the socket mirrors them.
struct AdapterType {
  std::string name;
  BlockInterface interface;  ///< only event and data ports
};

/// Adds the ports of an adapter to an interface as "Name.Port" (how a leaf block declares them,
/// and how connections reach them): a plug has the adapter's own directions, a socket the mirror
/// image. WITH associations are moved to the ports' new places.
void add_adapter_ports(BlockInterface& iface, const AdapterPortInfo& port, const AdapterType& type);

/// A composite type (.fbt with an FBNetwork, a SubApp, or a C++ definition). Its interface
/// ports are referred to by bare names inside `body`.
struct CompositeType {
  std::string name;
  BlockInterface interface;
  NetworkSpec body;
  SourceLocation where;
};

/// The types a network may use beyond the C++ registry.
struct TypeLibrary {
  const TypeRegistry* registry = nullptr;  ///< the C++ block types (required)
  /// Basic and simple FBs from their .fbt, run by the Structured Text engine.
  std::map<std::string, std::shared_ptr<const st::StType>, std::less<>> interpreted;
  std::map<std::string, std::shared_ptr<const CompositeType>, std::less<>> composites;
  std::map<std::string, std::shared_ptr<const AdapterType>, std::less<>> adapters;
  std::map<std::string, std::shared_ptr<const DataType>, std::less<>> data_types;
  /// Types the loader made that no name finds (arrays from ArraySize): kept as long as the ports
  /// that point to them.
  std::vector<std::shared_ptr<const DataType>> owned;
  const DataType* find_data_type(std::string_view name) const;
};

/// Where each top-level block runs: a resource per mapping name "Device.Resource".
class RemoteLinks;

struct Placement {
  std::map<std::string, Resource*, std::less<>> resources;
  Resource* default_resource = nullptr;  ///< for blocks without a mapping (null: an error)
  /// Resources of devices that run in other processes, by the device's name: their blocks are
  /// built (so that types and the shape of every message are known) but never run, and each
  /// connection between one of them and a block of this process is reported to `links` instead
  /// of being wired. Both null/empty: everything runs here.
  std::map<const Resource*, std::string> remote_devices;
  RemoteLinks* links = nullptr;
};

/// The result of a build: the leaf blocks (owned by their resources) by instance path.
struct BuiltNetwork {
  std::map<std::string, Block*, std::less<>> blocks;
  Block* find(std::string_view path) const;
};

/// Builds `spec` into the resources of `placement`. Atomic: on error nothing is adopted.
Result<BuiltNetwork> build_network(const NetworkSpec& spec, const TypeLibrary& types,
                                   const Placement& placement);

}  // namespace jb::rt
