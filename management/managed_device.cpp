// The device side of management (managed_device.hpp): requests to the device, the resources'
// life (START builds and starts one, STOP, KILL, RESET, DELETE), QUERY and READ Watches.
// Requests to a resource's contents are in resource_requests.cpp.
#include "jointblocks/management/managed_device.hpp"

#include <algorithm>
#include <set>

#include "jointblocks/common/log.hpp"
#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/runtime/type_writer.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "management_names.hpp"

namespace jb::management {

using rt::MgmAction;
using rt::MgmObject;
using rt::MgmReason;
using State = ManagedResource::State;

const char* state_name(State s) {
  switch (s) {
    case State::Idle:
      return "idle";
    case State::Running:
      return "running";
    case State::Stopped:
      return "stopped";
    case State::Killed:
      return "killed";
  }
  return "?";
}

ManagedDevice::ManagedDevice(ManagedDeviceOptions options) : options_(std::move(options)) {
  services_ = options_.services ? options_.services : std::make_shared<rt::SystemServices>();
  scratch_types_ = std::make_unique<rt::TypeLibrary>();
  scratch_types_->registry = options_.registry;
}

ManagedDevice::~ManagedDevice() {
  std::lock_guard lock(mutex_);
  for (auto& r : resources_) r->system.reset();  // stops it
}

void ManagedDevice::stop_all() {
  std::lock_guard lock(mutex_);
  for (auto& r : resources_) {
    if (r->system) r->system->stop();
    if (r->state == State::Running) r->state = State::Stopped;
  }
}

std::vector<std::pair<std::string, State>> ManagedDevice::resources() const {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<std::string, State>> out;
  for (const auto& r : resources_) out.emplace_back(r->name, r->state);
  return out;
}

ManagedResource* ManagedDevice::find(std::string_view name) {
  for (auto& r : resources_) {
    if (r->name == name) return r.get();
  }
  return nullptr;
}

ManagedDevice::Reply ManagedDevice::refuse(MgmReason reason, const std::string& why) {
  log::warn("device " + options_.name + ": " + context_ + ": " + why + " (" +
            rt::reason_text(reason) + ")");
  return Reply{reason, {}};
}

bool ManagedDevice::quiet_for(std::chrono::milliseconds quiet) const {
  const auto now = std::chrono::steady_clock::now().time_since_epoch();
  return now - std::chrono::nanoseconds(last_request_ns_.load()) >= quiet;
}

int ManagedDevice::test_ends_not_started() const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& r : resources_) {
    if (r->state != State::Idle) continue;
    for (const auto& b : r->network.blocks) n += b.type == "STEST_END" ? 1 : 0;
  }
  return n;
}

std::string ManagedDevice::execute(std::string_view destination, std::string_view request) {
  std::lock_guard lock(mutex_);
  last_request_ns_.store(std::chrono::steady_clock::now().time_since_epoch().count());
  const rt::ParsedRequest parsed = rt::parse_request(request);
  const rt::MgmRequest& r = parsed.request;
  context_ = std::string(destination.empty() ? "device" : destination) + " request " + r.id;
  if (parsed.error != MgmReason::Ready) {
    refuse(parsed.error, parsed.message);
    return rt::short_response(r.id, parsed.error);
  }
  Reply reply;
  try {
    if (destination.empty()) {
      reply = device_request(r);
    } else if (ManagedResource* res = find(destination)) {
      reply = resource_request(*res, r);
    } else {
      reply = refuse(MgmReason::InvalidDst, "no resource named '" + std::string(destination) + "'");
    }
  } catch (const std::exception& e) {
    // A type or build step that throws (memory exhausted, a bug): this request fails, as
    // FORTE's fails an instantiation, and the device goes on.
    reply = refuse(MgmReason::Overflow, std::string("failed: ") + e.what());
  }
  if (reply.body.empty()) return rt::short_response(r.id, reply.reason);
  return rt::long_response(r.id, reply.body);
}

ManagedDevice::Reply ManagedDevice::device_request(const rt::MgmRequest& r) {
  switch (r.action) {
    case MgmAction::Create: {
      if (r.object != MgmObject::FB)
        return refuse(MgmReason::UnsupportedCmd, "the device creates resources only");
      if (r.type != "EMB_RES")
        return refuse(MgmReason::UnsupportedType,
                      "resource type '" + r.type + "': this device makes EMB_RES resources");
      if (r.name.empty() || r.name.find('.') != std::string::npos)
        return refuse(MgmReason::InvalidObject, "a resource needs a name without '.'");
      if (find(r.name))
        return refuse(MgmReason::InvalidState, "a resource '" + r.name + "' exists");
      auto res = std::make_unique<ManagedResource>();
      res->name = r.name;
      res->type = r.type;
      // An EMB_RES holds START (E_RESTART), as in FORTE: COLD at START, STOP at STOP.
      rt::MgmRequest start;
      start.object = MgmObject::FB;
      start.name = "START";
      start.type = "E_RESTART";
      if (Reply made = create_block(*res, start); made.reason != MgmReason::Ready) return made;
      resources_.push_back(std::move(res));
      return {};
    }
    case MgmAction::Delete: {
      if (r.object != MgmObject::FB)
        return refuse(MgmReason::UnsupportedCmd, "the device deletes resources only");
      ManagedResource* res = find(r.name);
      if (!res) return refuse(MgmReason::NoSuchObject, "no resource named '" + r.name + "'");
      if (res->state == State::Running)
        return refuse(MgmReason::InvalidState,
                      "resource '" + r.name + "' is running: KILL it first");
      std::erase_if(resources_, [&](const auto& p) { return p.get() == res; });
      return {};
    }
    case MgmAction::Start:
    case MgmAction::Stop:
    case MgmAction::Kill:
    case MgmAction::Reset: {
      if (r.object == MgmObject::FB) {
        ManagedResource* res = find(r.name);
        if (!res) return refuse(MgmReason::NoSuchObject, "no resource named '" + r.name + "'");
        return change_state(*res, r.action);
      }
      if (r.action == MgmAction::Kill) {
        // The device itself: every resource stops and `jb serve` ends, as FORTE's process does.
        for (auto& res : resources_) {
          if (res->system) res->system->stop();
          res->state = State::Killed;
        }
        kill_requested_.store(true);
        return {};
      }
      // FORTE's device is always running: START of it is INVALID_STATE there too.
      return refuse(MgmReason::InvalidState,
                    "the device is running (its resources start one by one)");
    }
    case MgmAction::Write: {
      if (r.object != MgmObject::Connection)
        return refuse(MgmReason::InvalidObject, "WRITE needs a <Connection>");
      // A resource's parameter ("RES.PARAM"): kept. A device parameter: none is taken.
      const auto dot = r.destination.find('.');
      ManagedResource* res =
          dot == std::string::npos ? nullptr : find(r.destination.substr(0, dot));
      if (!res)
        return refuse(MgmReason::NoSuchObject,
                      "no parameter '" + r.destination + "' on this device");
      res->parameters.push_back({r.destination.substr(dot + 1), r.source, {}});
      return {};
    }
    case MgmAction::Query:
      return query(nullptr, r);
    case MgmAction::Read:
      if (r.object == MgmObject::Watches) return Reply{MgmReason::Ready, read_watches()};
      return refuse(MgmReason::UnsupportedCmd, "the device reads watches only");
  }
  return refuse(MgmReason::UnsupportedCmd, "not a device request");
}

ManagedDevice::Reply ManagedDevice::change_state(ManagedResource& res, MgmAction action) {
  switch (action) {
    case MgmAction::Start:
      if (res.state == State::Running)
        return refuse(MgmReason::InvalidState, "resource '" + res.name + "' is running");
      if (res.state != State::Idle)
        return refuse(MgmReason::InvalidState,
                      "resource '" + res.name + "' is " + state_name(res.state) +
                          ": RESET it, then START (a warm restart is not supported here)");
      return start(res);
    case MgmAction::Stop:
    case MgmAction::Kill:
      if (res.state != State::Running &&
          !(action == MgmAction::Kill && res.state == State::Stopped))
        return refuse(MgmReason::InvalidState,
                      "resource '" + res.name + "' is " + state_name(res.state));
      res.system->stop();
      res.state = action == MgmAction::Stop ? State::Stopped : State::Killed;
      return {};
    case MgmAction::Reset:
      if (res.state == State::Running)
        return refuse(MgmReason::InvalidState,
                      "resource '" + res.name + "' is running: STOP or KILL it first");
      // Back to what the requests made: values to their initial ones, watches and forces gone.
      res.system.reset();
      res.monitor.reset();
      res.watches.clear();
      res.state = State::Idle;
      return {};
    default:
      return refuse(MgmReason::UnsupportedCmd, "not a state change");
  }
}

ManagedDevice::Reply ManagedDevice::start(ManagedResource& res) {
  rt::SystemSpec spec;
  spec.name = options_.name;
  rt::DeviceSpec dev;
  dev.name = options_.name;
  rt::ResourceSpec rs;
  rs.name = res.name;
  rs.type = res.type;
  rs.network = res.network;
  rs.parameters = res.parameters;
  dev.resources.push_back(std::move(rs));
  spec.devices.push_back(std::move(dev));
  rt::SystemOptions o;
  o.registry = options_.registry;
  o.type_path = options_.type_path;
  o.prefer_type_files = options_.prefer_type_files;
  o.services = services_;
  auto sys = rt::System::build(std::move(spec), o);
  if (!sys)
    return refuse(MgmReason::InvalidOperation,
                  "cannot build resource '" + res.name + "': " + sys.error().message);
  res.system = std::move(sys).value();
  res.monitor = std::make_unique<ResourceMonitor>();
  // The event watches made before START count from the first event.
  for (const std::string& w : res.watches) install_event_watch(res, w, true);
  res.system->start();
  res.state = State::Running;
  log::info("device " + options_.name + ": resource " + res.name + " started (" +
            std::to_string(res.system->block_count()) + " blocks)");
  return {};
}

ManagedDevice::Reply ManagedDevice::query(const ManagedResource* res, const rt::MgmRequest& r) {
  if (r.object == MgmObject::FB) {
    if (r.name != "*")
      return refuse(MgmReason::UnsupportedCmd, "QUERY of one FB's state is not supported");
    std::vector<std::string> rows;
    if (res) {
      for (const auto& b : res->network.blocks)
        rows.push_back("<FB name=\"" + xml_escape(b.name) + "\" type=\"" + xml_escape(b.type) +
                       "\"/>");
    } else {
      for (const auto& x : resources_)
        rows.push_back("<FB name=\"" + xml_escape(x->name) + "\" type=\"" + xml_escape(x->type) +
                       "\"/>");
    }
    if (rows.empty()) return {};
    std::string body = "  <FBList>\n    ";
    for (std::size_t i = 0; i < rows.size(); ++i) body += (i ? "\n" : "") + rows[i];
    return Reply{MgmReason::Ready, body + "\n  </FBList>"};
  }
  if (r.object == MgmObject::Connection && res) {
    std::string body = "  <EndpointList>\n    ";
    for (const auto& c : res->network.connections)
      body += "<Connection Source=\"" + xml_escape(c.source) + "\" Destination=\"" +
              xml_escape(c.destination) + "\"/>";
    return Reply{MgmReason::Ready, body + "\n  </EndpointList>"};
  }
  if (r.object == MgmObject::FBType || r.object == MgmObject::AdapterType ||
      r.object == MgmObject::DataType) {
    const TypeNames names = type_names(*options_.registry, options_.type_path);
    const std::vector<std::string>& list = r.object == MgmObject::FBType        ? names.blocks
                                           : r.object == MgmObject::AdapterType ? names.adapters
                                                                                : names.data;
    if (r.name == "*") {
      std::string joined;
      for (const auto& n : list) joined += (joined.empty() ? "" : ", ") + n;
      const char* tag = r.object == MgmObject::DataType ? "DTList" : "NameList";
      return Reply{MgmReason::Ready,
                   std::string("  <") + tag + ">\n    " + joined + "\n  </" + tag + ">"};
    }
    if (r.object != MgmObject::FBType)
      return refuse(MgmReason::UnsupportedCmd,
                    "QUERY of one adapter or data type is not supported");
    auto iface = interface_of(r.name, r.name, *scratch_types_, options_);
    if (!iface) return refuse(MgmReason::UnsupportedType, iface.error().message);
    std::string fbt = rt::fbt_text(r.name, "generated", *iface, "");
    // The IDE saves what follows the Response as a type file: the XML declaration stays out.
    if (fbt.rfind("<?xml", 0) == 0) fbt = fbt.substr(fbt.find('\n') + 1);
    while (!fbt.empty() && fbt.back() == '\n') fbt.pop_back();
    return Reply{MgmReason::Ready, fbt};
  }
  return refuse(MgmReason::UnsupportedCmd, "this QUERY is not supported");
}

std::string ManagedDevice::read_watches() {
  std::string all;
  for (auto& res : resources_) all += resource_watches(*res);
  if (all.empty()) return {};
  return "  <Watches>\n    " + all + "\n  </Watches>";
}

}  // namespace jb::management
