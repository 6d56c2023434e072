#include "jointblocks/runtime/system.hpp"

#include <algorithm>
#include <set>

#include "jointblocks/runtime/remote_links.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"

namespace jb::rt {

namespace {

/// The runtime core has no block type of its own: a load names the registry it uses.
Error no_registry(const std::filesystem::path& file) {
  return Error{file.string() +
               ": no block types to load it with: SystemOptions::registry is not set "
               "(jb::blocks::standard_registry() holds the standard blocks, "
               "jb::blocks::joint_block_registry() those and the joint modules')"};
}

}  // namespace

Result<std::unique_ptr<System>> System::load(const std::filesystem::path& file,
                                             const SystemOptions& options) {
  // The load boundary: every error below is a value; an exception that still escapes (a bug, or
  // memory exhausted) becomes one too, so nothing half-built runs and the caller gets a message.
  try {
    return load_checked(file, options);
  } catch (const std::exception& e) {
    return Error{file.string() + ": cannot load (" + e.what() + ")"};
  }
}

Result<std::unique_ptr<System>> System::load_checked(const std::filesystem::path& file,
                                                     const SystemOptions& options) {
  if (!options.registry) return no_registry(file);
  // The types of .dtp files the system file names are read into the library it is built with.
  TypeLibrary file_types;
  file_types.registry = options.registry;
  auto sys =
      file.extension() == ".fboot" ? load_boot_file(file) : load_system_file(file, file_types);
  if (!sys) return sys.error();
  return build_checked(std::move(sys).value(), options);
}

Result<std::unique_ptr<System>> System::build(SystemSpec spec, const SystemOptions& options) {
  const std::filesystem::path file = spec.file;
  try {
    return build_checked(std::move(spec), options);
  } catch (const std::exception& e) {
    return Error{file.string() + ": cannot load (" + e.what() + ")"};
  }
}

Result<std::unique_ptr<System>> System::build_checked(SystemSpec spec,
                                                      const SystemOptions& options) {
  const std::filesystem::path& file = spec.file;
  if (!options.registry) return no_registry(file);
  // The types (from .dtp files, arrays from ArraySize) live as long as the system: ports and
  // connections point to them.
  auto library = std::make_unique<TypeLibrary>();
  TypeLibrary& types = *library;
  types.registry = options.registry;
  SystemSpec* sys = &spec;
  for (auto& [name, sub] : sys->subapps) types.composites[name] = sub;
  for (auto& [name, t] : sys->data_types.data_types) types.data_types[name] = t;
  types.owned.insert(types.owned.end(), sys->data_types.owned.begin(), sys->data_types.owned.end());
  // With a transport, one device runs here and the others in other processes: the whole network
  // is built (theirs in resources that never run) and what crosses is carried.
  const bool distributed = options.transport != nullptr && !options.device.empty();
  if (distributed) {
    bool found = false;
    for (const DeviceSpec& d : sys->devices) found = found || d.name == options.device;
    if (!found) return Error{file.string() + ": no device named '" + options.device + "'"};
  }
  auto net = system_network(*sys, options.application, distributed ? "" : options.device);
  if (!net) return net.error();
  // %NAME% in parameter values: the 4diac IDE's virtual DNS beside the system file (a system
  // built from requests, with no file, has none).
  const auto dns_file = file.parent_path() / "virtualDNS.dns";
  if (!file.empty() && std::filesystem::exists(dns_file)) {
    auto dns = load_virtual_dns(dns_file);
    if (!dns) return dns.error();
    if (auto r = substitute_dns(*net, *dns); !r) return r.error();
    for (auto& [name, sub] : sys->subapps) {
      if (auto r = substitute_dns(sub->body, *dns); !r) return r.error();
    }
  }
  std::vector<std::filesystem::path> path;
  if (!file.empty()) path.push_back(file.parent_path().empty() ? "." : file.parent_path());
  path.insert(path.end(), options.type_path.begin(), options.type_path.end());
  TypeLoader loader(path);
  loader.prefer_files(options.prefer_type_files);
  if (auto r = loader.resolve(*net, types); !r) return r.error();

  for (const std::string& f : options.foreign_devices)
    if (std::none_of(sys->devices.begin(), sys->devices.end(),
                     [&](const DeviceSpec& d) { return d.name == f; }))
      return Error{"a foreign device '" + f + "' is no device of the system"};
  auto out = std::unique_ptr<System>(new System());
  out->services_ = options.services ? options.services : std::make_shared<SystemServices>();
  if (!file.empty())
    out->services_->set_source_folder(std::filesystem::absolute(file).parent_path());
  types.owned.insert(types.owned.end(), sys->arrays.begin(), sys->arrays.end());
  Placement placement;
  std::set<std::string> used;
  for (const auto& b : net->blocks) used.insert(b.resource);
  for (const DeviceSpec& d : sys->devices) {
    bool any = false;
    for (const ResourceSpec& r : d.resources) any = any || used.count(d.name + "." + r.name);
    if (!any) continue;
    const bool here = !distributed || d.name == options.device;
    auto dev = std::make_unique<Device>(d.name, options.manual_clock, out->services_);
    for (const ResourceSpec& r : d.resources) {
      const std::string key = d.name + "." + r.name;
      if (!used.count(key)) continue;
      Resource& res = dev->add_resource(key);
      placement.resources[key] = &res;
      if (here)
        out->resources_.push_back(&res);
      else
        placement.remote_devices[&res] = d.name;
    }
    (here ? out->devices_ : out->remote_devices_).push_back(std::move(dev));
  }
  if (distributed) {
    out->links_ = std::make_unique<RemoteLinks>(options.device);
    placement.links = out->links_.get();
  }
  auto built = build_network(*net, types, placement);
  if (!built) return built.error();
  out->network_ = std::move(built).value();
  out->types_ = std::move(library);
  if (out->links_) {
    // A block here that talks by address (FORTE's IP layer) may depend on any device: all are
    // this device's peers, waited for and watched over the presence topic as linked ones are.
    bool by_address = false;
    for (const auto& entry : out->network_.blocks)
      by_address = by_address || (!placement.remote_devices.count(entry.second->resource()) &&
                                  entry.second->talks_to_unnamed_devices());
    if (by_address)
      for (const auto& d : out->remote_devices_)
        if (std::find(options.foreign_devices.begin(), options.foreign_devices.end(), d->name()) ==
            options.foreign_devices.end())
          out->links_->add_unlinked_peer(d->name());
    if (auto r = out->links_->open(*options.transport); !r) return r.error();
  }
  int ends = 0;
  // STEST_END blocks no event can reach (left over in a test) are not waited for; nor are those
  // of devices in other processes.
  for (const auto& entry : out->network_.blocks) {
    const Block* b = entry.second;
    if (placement.remote_devices.count(b->resource())) continue;
    ends += b->type_name() == "STEST_END" && b->incoming_event_connections() > 0 ? 1 : 0;
  }
  // Systems that share their services (a device's resources deployed one by one) add theirs.
  out->ends_expected_ = ends;
  out->services_->test_report().ends_expected.fetch_add(ends);
  return out;
}

TestReport& System::test_report() const {
  return services_->test_report();
}

Result<MappingCheck> System::check_unmapped(const std::filesystem::path& file,
                                            const SystemOptions& options) {
  try {
    if (file.extension() == ".fboot") return MappingCheck{};
    if (!options.registry) return no_registry(file);
    TypeLibrary types;
    types.registry = options.registry;
    auto sys = load_system_file(file, types);
    if (!sys) return sys.error();
    for (auto& [name, sub] : sys->subapps) types.composites[name] = sub;
    for (auto& [name, t] : sys->data_types.data_types) types.data_types[name] = t;
    types.owned.insert(types.owned.end(), sys->data_types.owned.begin(),
                       sys->data_types.owned.end());
    std::set<std::string> mapped;
    for (const MappingSpec& m : sys->mappings) mapped.insert(m.from.substr(0, m.from.find('.')));
    std::vector<std::filesystem::path> path = {
        file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path()};
    path.insert(path.end(), options.type_path.begin(), options.type_path.end());
    TypeLoader loader(path);
    loader.prefer_files(options.prefer_type_files);
    MappingCheck out;
    for (const ApplicationSpec& app : sys->applications) {
      if (!options.application.empty() && app.name != options.application) continue;
      ++out.applications;
      if (mapped.count(app.name)) continue;
      NetworkSpec net;
      for (const BlockSpec& b : app.network.blocks) {
        BlockSpec q = b;
        q.name = app.name + "." + b.name;
        net.blocks.push_back(std::move(q));
      }
      for (const ConnectionSpec& c : app.network.connections) {
        ConnectionSpec q = c;
        q.source = app.name + "." + c.source;
        q.destination = app.name + "." + c.destination;
        net.connections.push_back(std::move(q));
      }
      if (auto r = loader.resolve(net, types); !r) return r.error();
      // Built into a scratch resource that never runs: the types, ports and connections are
      // checked exactly as a deployment would check them.
      Device scratch("check", /*manual_clock=*/true);
      Placement placement;
      placement.default_resource = &scratch.add_resource("check");
      auto built = build_network(net, types, placement);
      if (!built) return built.error();
      out.unmapped.push_back({app.name, built->blocks.size(), net.connections.size()});
    }
    return out;
  } catch (const std::exception& e) {
    return Error{file.string() + ": cannot check (" + e.what() + ")"};
  }
}

bool System::runs_here(const Block* b) const {
  return std::find(resources_.begin(), resources_.end(), b->resource()) != resources_.end();
}

System::~System() {
  stop();
  if (services_) services_->test_report().ends_expected.fetch_sub(ends_expected_);
}

void System::start() {
  for (Resource* r : resources_) r->start();
}

void System::stop() {
  for (Resource* r : resources_) r->stop();
}

void System::start_manual() {
  for (Resource* r : resources_) r->start_manual();
  run_until_idle();
}

void System::run_until_idle() {
  bool busy = true;
  while (busy) {
    busy = false;
    for (Resource* r : resources_) busy = r->run_until_idle() > 0 || busy;
  }
}

}  // namespace jb::rt
