#include "check_command.hpp"

#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/transport.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace jb::rt;

/// A transport that carries nothing: what `jb check` builds each device's links on, to list them.
class ListingTransport final : public Transport {
 public:
  struct Out final : Outbound {
    bool send(std::span<const std::byte>, std::uint64_t) override { return true; }
    int matched() const override { return 1; }
  };
  struct In final : Inbound {
    int matched() const override { return 1; }
  };
  Result<Outbound*> outbound(const std::string&, const std::string&, std::size_t) override {
    return &out_;
  }
  Result<Inbound*> inbound(const std::string&, const std::string&, std::size_t, Receive) override {
    return &in_;
  }
  Result<Outbound*> topic_writer(const std::string&, std::size_t) override { return &out_; }
  Result<Inbound*> topic_reader(const std::string&, std::size_t, Receive) override { return &in_; }

 private:
  Out out_;
  In in_;
};

/// What crosses between the devices of a file: each device's outgoing links, one line each.
Result<std::vector<std::string>> carried_connections(const RunArgs& a) {
  TypeLibrary types = jb::blocks::joint_type_library();
  auto spec = load_system_file(a.file, types);
  if (!spec) return spec.error();
  std::vector<std::string> out;
  if (spec->devices.size() < 2) return out;
  for (const DeviceSpec& d : spec->devices) {
    ListingTransport t;
    RunArgs one = a;
    one.device = d.name;
    auto sys = load(one, true, &t);
    if (!sys) return sys.error();
    if (!(*sys)->links()) continue;
    for (const auto& line : (*sys)->links()->describe()) out.push_back(d.name + ": " + line);
  }
  return out;
}

/// A file of several applications whose whole does not load: each application on its own, as
/// `--app` would run it (an error in one keeps no other from running). 0 with a line for each:
/// the file is read; what does not load here is said, as a warning. -1: not such a file.
int check_each_application(const RunArgs& a, const std::string& whole_error) {
  if (!a.app.empty() || !a.device.empty() || fs::path(a.file).extension() != ".sys") return -1;
  TypeLibrary types = jb::blocks::joint_type_library();
  auto spec = load_system_file(a.file, types);
  if (!spec || spec->applications.size() < 2) return -1;
  std::cout << a.file << ": the whole does not load (" << whole_error
            << "); each application on its own:\n";
  std::size_t ok = 0;
  for (const ApplicationSpec& app : spec->applications) {
    RunArgs one = a;
    one.app = app.name;
    auto sys = load(one, true);
    if (sys) {
      ++ok;
      std::cout << "  application " << app.name << ": ok (" << (*sys)->block_count()
                << " blocks in " << (*sys)->resources().size() << " resources)\n";
    } else {
      std::cout << "  warning: application " << app.name
                << " does not load here: " << sys.error().message << '\n';
    }
  }
  std::cout << "  " << ok << " of " << spec->applications.size() << " applications load\n";
  return 0;
}

}  // namespace

int check(const RunArgs& a) {
  auto sys = load(a, true);
  if (!sys) {
    if (const int each = check_each_application(a, sys.error().message); each >= 0) return each;
    std::cerr << "jb check: " << sys.error().message << '\n';
    return kExitBadInput;
  }
  SystemOptions opt;
  opt.application = a.app;
  for (const auto& d : a.type_dirs) opt.type_path.emplace_back(d);
  opt.prefer_type_files = a.prefer_type_files;
  opt.type_path.push_back(jb::blocks::joint_types_dir());
  opt.registry = &jb::blocks::joint_block_registry();
  auto unmapped =
      a.device.empty() ? System::check_unmapped(a.file, opt) : Result<MappingCheck>(MappingCheck{});
  if (!unmapped) {
    std::cerr << "jb check: " << unmapped.error().message << '\n';
    return kExitBadInput;
  }
  if (unmapped->applications > 0 && unmapped->unmapped.size() == unmapped->applications) {
    std::cout << a.file << ": ok, but no application is mapped to a device, so nothing of them "
              << "would run (add Mapping elements: the 4diac IDE's system configuration does)\n";
  } else {
    std::cout << a.file << ": ok (" << (*sys)->block_count() << " blocks in "
              << (*sys)->resources().size() << " resources)\n";
  }
  for (const UnmappedApplication& u : unmapped->unmapped) {
    std::cout << "  application " << u.name << ": " << u.blocks << " blocks and " << u.connections
              << " connections check out; mapped to no device\n";
  }
  // A communication block whose ID names a protocol this runtime does not speak loads, and its
  // INIT will fail: said here, so that nothing seems to communicate that does not.
  for (const auto& [path, b] : (*sys)->blocks()) {
    const int id = b->interface().find_data_input("ID");
    if (id < 0 || b->data_input_type(id).kind() != jb::rt::TypeKind::Wstring) continue;
    const auto& text = *static_cast<const std::string*>(b->data_input_storage(id));
    if (const std::string p = jb::rt::unsupported_protocol(text); !p.empty())
      std::cout << "  warning: " << path << " (" << b->type_name() << "): ID " << text
                << " names protocol '" << p
                << "', which this runtime does not speak: its INIT will fail (QO = FALSE)\n";
  }
  if (a.device.empty() && fs::path(a.file).extension() != ".fboot") {
    auto carried = carried_connections(a);
    if (!carried) {
      std::cerr << "jb check: " << carried.error().message << '\n';
      return kExitBadInput;
    }
    if (!carried->empty()) {
      std::cout << "  carried between devices when each runs in its own process ("
                << carried->size() << " links):\n";
      for (const auto& line : *carried) std::cout << "    " << line << '\n';
    }
  }
  return 0;
}

}  // namespace jb::cli
