// What the management requests share inside jb_management: a port path split into its block and
// port, a type's interface (at CREATE, from a scratch build), and the type names QUERY lists.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/management/managed_device.hpp"

namespace jb::management {

/// "Sub.FB.PORT" -> {"Sub.FB", "PORT"}; nothing if there is no '.'.
struct PortPath {
  std::string block, port;
};
std::optional<PortPath> split_port(std::string_view path);

/// The interface of a block `name` of `type`: a composite's own, or that of a block built in a
/// scratch resource that never runs. An error says why the type cannot be made (an unknown type).
Result<rt::BlockInterface> interface_of(const std::string& name, const std::string& type,
                                        rt::TypeLibrary& types,
                                        const ManagedDeviceOptions& options);

/// Whether `port` is one of the interface's event, data or adapter ports (`Adapter.Pin` too).
bool has_port(const rt::BlockInterface& iface, std::string_view port);

struct TypeNames {
  std::vector<std::string> blocks, adapters, data;
};
/// The C++ block types of `registry` and the type files on `type_path`, sorted (what `jb types`
/// lists).
TypeNames type_names(const rt::TypeRegistry& registry,
                     const std::vector<std::filesystem::path>& type_path);

}  // namespace jb::management
