// Requests to a resource (managed_device.hpp): its blocks, parameters and connections before
// START, values written and events triggered while it runs, watches and READ.
#include <algorithm>
#include <chrono>
#include <future>
#include <set>

#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/management/managed_device.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "management_names.hpp"

namespace jb::management {

using rt::MgmAction;
using rt::MgmObject;
using rt::MgmReason;
using State = ManagedResource::State;

std::optional<PortPath> split_port(std::string_view path) {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == path.size()) return std::nullopt;
  return PortPath{std::string(path.substr(0, dot)), std::string(path.substr(dot + 1))};
}

Result<rt::BlockInterface> interface_of(const std::string& name, const std::string& type,
                                        rt::TypeLibrary& types,
                                        const ManagedDeviceOptions& options) {
  rt::NetworkSpec net;
  net.blocks.push_back(rt::BlockSpec{name, type, {}, {}, {}});
  rt::TypeLoader loader(options.type_path);
  loader.prefer_files(options.prefer_type_files);
  if (auto r = loader.resolve(net, types); !r) {
    // The request, not a file, is where: the log line names it already.
    std::string why = r.error().message;
    if (const std::string none = rt::SourceLocation{}.str() + ": "; why.rfind(none, 0) == 0)
      why = why.substr(none.size());
    return Error{why};
  }
  if (auto c = types.composites.find(type); c != types.composites.end())
    return c->second->interface;
  rt::Device scratch("probe", /*manual_clock=*/true);
  rt::Placement placement;
  placement.default_resource = &scratch.add_resource("probe");
  auto built = rt::build_network(net, types, placement);
  if (!built) return built.error();
  const rt::Block* b = built->find(name);
  if (!b) return Error{"type " + type + " builds no block"};
  return b->interface();
}

bool has_port(const rt::BlockInterface& iface, std::string_view port) {
  if (iface.find_event_input(port) >= 0 || iface.find_event_output(port) >= 0 ||
      iface.find_data_input(port) >= 0 || iface.find_data_output(port) >= 0)
    return true;
  for (const auto* side : {&iface.plugs, &iface.sockets}) {
    for (const auto& a : *side) {
      if (a.name == port) return true;
    }
  }
  return false;
}

TypeNames type_names(const rt::TypeRegistry& registry,
                     const std::vector<std::filesystem::path>& type_path) {
  std::set<std::string> blocks, adapters, data;
  for (const rt::BlockTypeInfo* t : registry.types()) blocks.insert(t->name);
  for (const rt::DataType* t : registry.data_types()) data.insert(t->name());
  for (const auto& dir : type_path) {
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      const auto ext = it->path().extension();
      const std::string stem = it->path().stem().string();
      if (ext == ".fbt") blocks.insert(stem);
      if (ext == ".adp") adapters.insert(stem);
      if (ext == ".dtp") data.insert(stem);
    }
  }
  return {{blocks.begin(), blocks.end()},
          {adapters.begin(), adapters.end()},
          {data.begin(), data.end()}};
}

ManagedDevice::Reply ManagedDevice::resource_request(ManagedResource& res,
                                                     const rt::MgmRequest& r) {
  const bool made = res.state == State::Idle;  // still being made: blocks and wiring may change
  switch (r.action) {
    case MgmAction::Create:
      if (r.object == MgmObject::Watch) return watch(res, r);
      if (!made)
        return refuse(
            MgmReason::InvalidState,
            "resource '" + res.name + "' is " + state_name(res.state) +
                ": changes to a started resource are not supported (KILL, RESET, then change it)");
      if (r.object == MgmObject::FB) return create_block(res, r);
      if (r.object == MgmObject::Connection) return connect(res, r);
      return refuse(MgmReason::InvalidObject, "CREATE takes an FB, a Connection or a Watch");
    case MgmAction::Delete:
      if (r.object == MgmObject::Watch) return watch(res, r);
      if (!made)
        return refuse(MgmReason::InvalidState,
                      "resource '" + res.name + "' is " + state_name(res.state));
      return remove(res, r);
    case MgmAction::Write:
      if (r.object != MgmObject::Connection)
        return refuse(MgmReason::InvalidObject, "WRITE needs a <Connection>");
      return made ? write(res, r) : write_running(res, r);
    case MgmAction::Start:
    case MgmAction::Stop:
    case MgmAction::Kill:
    case MgmAction::Reset:
      if (r.object == MgmObject::FB && r.name != res.name)
        return refuse(MgmReason::UnsupportedCmd,
                      "a single block's START/STOP is not supported: the resource's is");
      return change_state(res, r.action);
    case MgmAction::Query:
      return query(&res, r);
    case MgmAction::Read:
      return read(res, r);
  }
  return refuse(MgmReason::UnsupportedCmd, "not a resource request");
}

ManagedDevice::Reply ManagedDevice::create_block(ManagedResource& res, const rt::MgmRequest& r) {
  if (r.name.empty() || r.type.empty())
    return refuse(MgmReason::InvalidObject, "an FB needs Name and Type");
  if (res.interfaces.count(r.name))
    return refuse(MgmReason::InvalidState, "an FB '" + r.name + "' exists in " + res.name);
  auto iface = interface_of(r.name, r.type, *scratch_types_, options_);
  if (!iface) return refuse(MgmReason::UnsupportedType, iface.error().message);
  res.interfaces.emplace(r.name, std::move(iface).value());
  res.network.blocks.push_back(
      rt::BlockSpec{r.name, r.type, {}, {"request " + r.id, 0, "FB " + r.name}, {}});
  return {};
}

ManagedDevice::Reply ManagedDevice::write(ManagedResource& res, const rt::MgmRequest& r) {
  if (r.force) return refuse(MgmReason::InvalidState, "forcing needs a started resource");
  const auto at = split_port(r.destination);
  if (!at || !res.interfaces.count(at->block))
    return refuse(MgmReason::NoSuchObject, "no FB for '" + r.destination + "' in " + res.name);
  const rt::BlockInterface& iface = res.interfaces.at(at->block);
  const int i = iface.find_data_input(at->port);
  if (i < 0)
    return refuse(MgmReason::NoSuchObject,
                  "FB '" + at->block + "' has no data input '" + at->port + "'");
  const rt::DataPortInfo& port = iface.data_inputs[static_cast<std::size_t>(i)];
  if (r.source.empty()) return refuse(MgmReason::BadParams, "an empty value for " + r.destination);
  if (port.type && !port.type->is_any() && port.array_size == 0 && !port.type->unresolved()) {
    std::string error;
    rt::Value::parse(*port.type, r.source, error);
    if (!error.empty())
      return refuse(MgmReason::BadParams,
                    r.destination + " is " + port.type->name() + ": '" + r.source + "': " + error);
  }
  for (auto& b : res.network.blocks) {
    if (b.name != at->block) continue;
    std::erase_if(b.parameters, [&](const rt::ParameterSpec& p) { return p.port == at->port; });
    b.parameters.push_back({at->port, r.source, {"request " + r.id, 0, "WRITE " + r.destination}});
  }
  return {};
}

ManagedDevice::Reply ManagedDevice::connect(ManagedResource& res, const rt::MgmRequest& r) {
  for (const std::string* end : {&r.source, &r.destination}) {
    const auto at = split_port(*end);
    if (!at || !res.interfaces.count(at->block))
      return refuse(MgmReason::NoSuchObject, "no FB for '" + *end + "' in " + res.name);
    if (!has_port(res.interfaces.at(at->block), at->port))
      return refuse(MgmReason::NoSuchObject,
                    "FB '" + at->block + "' has no port '" + at->port + "'");
  }
  for (const auto& c : res.network.connections) {
    if (c.source == r.source && c.destination == r.destination)
      return refuse(MgmReason::InvalidState, "the connection exists");
  }
  res.network.connections.push_back(rt::ConnectionSpec{
      rt::ConnectionKind::Auto,
      r.source,
      r.destination,
      {"request " + r.id, 0, "Connection " + r.source + " -> " + r.destination}});
  return {};
}

ManagedDevice::Reply ManagedDevice::remove(ManagedResource& res, const rt::MgmRequest& r) {
  if (r.object == MgmObject::FB) {
    if (!res.interfaces.erase(r.name))
      return refuse(MgmReason::NoSuchObject, "no FB '" + r.name + "' in " + res.name);
    std::erase_if(res.network.blocks, [&](const rt::BlockSpec& b) { return b.name == r.name; });
    // Its connections go with it; so do its watches.
    const std::string prefix = r.name + ".";
    std::erase_if(res.network.connections, [&](const rt::ConnectionSpec& c) {
      return c.source.rfind(prefix, 0) == 0 || c.destination.rfind(prefix, 0) == 0;
    });
    std::erase_if(res.watches, [&](const std::string& w) { return w.rfind(prefix, 0) == 0; });
    return {};
  }
  if (r.object == MgmObject::Connection) {
    const auto n = std::erase_if(res.network.connections, [&](const rt::ConnectionSpec& c) {
      return c.source == r.source && c.destination == r.destination;
    });
    if (n == 0)
      return refuse(MgmReason::NoSuchObject, "no connection " + r.source + " -> " + r.destination);
    return {};
  }
  return refuse(MgmReason::InvalidObject, "DELETE takes an FB, a Connection or a Watch");
}

ManagedDevice::Reply ManagedDevice::write_running(ManagedResource& res, const rt::MgmRequest& r) {
  const auto at = split_port(r.destination);
  rt::Block* b = at ? running_block(res, options_.name, at->block) : nullptr;
  if (!b)
    return refuse(MgmReason::NoSuchObject, "no FB for '" + r.destination + "' in " + res.name);
  if (r.force) return force(res, *b, at->port, r);
  const auto& iface = b->interface();
  if (r.source == "$e" || r.source == "$E") {
    const int e = iface.find_event_input(at->port);
    if (e < 0)
      return refuse(MgmReason::NoSuchObject,
                    "FB '" + at->block + "' has no event input '" + at->port + "'");
    if (res.state != State::Running)
      return refuse(MgmReason::InvalidState, "resource '" + res.name + "' is not running");
    b->resource()->post(rt::EventTarget{b, static_cast<std::uint32_t>(e)});
    return {};
  }
  const int i = iface.find_data_input(at->port);
  if (i < 0)
    return refuse(MgmReason::NoSuchObject,
                  "FB '" + at->block + "' has no data input '" + at->port + "'");
  const rt::DataType& t = b->data_input_type(i);
  std::string error;
  auto value = std::make_shared<rt::Value>(rt::Value::parse(t, r.source, error));
  if (!error.empty())
    return refuse(MgmReason::BadParams, r.destination + " is " + t.name() + ": " + error);
  // Written on the resource's thread, between two events, as FORTE's WRITE of a running one.
  const std::string written = on_resource_thread(*b, [b, i, value] {
    b->data_input_type(i).copy(b->data_input_storage(i), value->data());
    return std::string("ok");
  });
  if (written.empty())
    return refuse(MgmReason::NotReady,
                  "resource '" + res.name + "' did not take the value within 1 s");
  return {};
}

}  // namespace jb::management
