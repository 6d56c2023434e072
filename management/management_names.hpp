// What the management requests share inside jb_management: a port path split into its block and
// port, a type's interface (at CREATE, from a scratch build), and the type names QUERY lists.
#pragma once

#include <filesystem>
#include <functional>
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

/// The block of `fb` in a started resource (null if none).
rt::Block* running_block(const ManagedResource& res, const std::string& device,
                         const std::string& fb);
/// Runs `read` where the resource's blocks may be read: on its thread if it runs (waiting at
/// most a second), here if it is stopped. Empty if it did not answer.
std::string on_resource_thread(rt::Block& b, std::function<std::string()> read);

struct TypeNames {
  std::vector<std::string> blocks, adapters, data;
};
/// The C++ block types of `registry` and the type files on `type_path`, sorted (what `jb types`
/// lists).
TypeNames type_names(const rt::TypeRegistry& registry,
                     const std::vector<std::filesystem::path>& type_path);

}  // namespace jb::management
