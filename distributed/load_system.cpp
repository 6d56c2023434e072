// The one way jb loads a system to run it, and reads a duration given as text.
#include <arpa/inet.h>

#include <filesystem>

#include "jointblocks/blocks/fbdk_network.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/distributed/device_run.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::distributed {

using namespace jb::rt;

Result<std::unique_ptr<System>> load_system(const DeviceRunOptions& a, bool manual_clock,
                                            Transport* transport,
                                            std::shared_ptr<SystemServices> services) {
  SystemOptions opt;
  opt.transport = transport;
  opt.services = services ? std::move(services) : std::make_shared<SystemServices>();
  if (!a.fbdk_interface.empty()) {
    in_addr ignored{};
    if (::inet_pton(AF_INET, a.fbdk_interface.c_str(), &ignored) != 1)
      return Error{"--fbdk-interface: '" + a.fbdk_interface + "' is not an IPv4 address"};
    opt.services->get<jb::rt::fbdk::FbdkNetwork>().interface = a.fbdk_interface;
  }
  opt.application = a.app;
  opt.device = a.device;
  opt.foreign_devices = a.foreign_devices;
  for (const auto& d : a.type_dirs) opt.type_path.emplace_back(d);
  opt.prefer_type_files = a.prefer_type_files;
  // The joint modules' adapters and composites are always on the path, after the user's own.
  opt.type_path.push_back(jb::blocks::joint_types_dir());
  opt.registry = &jb::blocks::joint_block_registry();
  opt.manual_clock = manual_clock;
  if (std::filesystem::path(a.file).extension() == ".sys") {
    TypeLibrary types = jb::blocks::joint_type_library();
    auto spec = load_system_file(a.file, types);
    if (!spec) return spec.error();
    if (auto r = jb::blocks::check_chain_tasks(*spec); !r) return r.error();
  }
  return System::load(a.file, opt);
}

std::optional<std::chrono::nanoseconds> parse_duration(const std::string& text) {
  rt::Value v(*rt::find_builtin_type("TIME"));
  std::string literal = text;
  if (literal.find('#') == std::string::npos) literal = "T#" + literal;
  if (!v.type()->parse(literal, v.data()).empty()) return std::nullopt;
  return std::chrono::nanoseconds(v.as<rt::Time>().ns);
}

}  // namespace jb::distributed
