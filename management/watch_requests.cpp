// Monitoring requests to a resource (managed_device.hpp): watches of data ports (their values)
// and events (their counts), READ, and forcing an input or an output; and the helpers that reach a
// started resource's blocks on its own thread.
#include <algorithm>
#include <chrono>
#include <future>

#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/management/managed_device.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/value.hpp"
#include "management_names.hpp"

namespace jb::management {

using rt::MgmAction;
using rt::MgmReason;

rt::Block* running_block(const ManagedResource& res, const std::string& device,
                         const std::string& fb) {
  return res.system ? res.system->find(device + "." + res.name + "." + fb) : nullptr;
}

std::string on_resource_thread(rt::Block& b, std::function<std::string()> read) {
  rt::Resource* r = b.resource();
  if (!r || !r->running()) return read();
  auto done = std::make_shared<std::promise<std::string>>();
  auto result = done->get_future();
  r->post([done, read = std::move(read)] { done->set_value(read()); });
  if (result.wait_for(std::chrono::seconds(1)) != std::future_status::ready) return {};
  return result.get();
}

namespace {

/// A value as FORTE's watches and READ show it: its literal, XML-escaped (quotes as entities).
std::string shown(const rt::DataType& t, const void* value) {
  std::string out;
  for (char c : t.format(value)) {
    if (c == '\'') {
      out += "&apos;";
    } else {
      out += xml_escape(std::string_view(&c, 1));
    }
  }
  return out;
}

/// The value of a data port `port` of `b` (input or output); nothing if it has none.
std::optional<std::string> port_value(const rt::Block& b, const std::string& port) {
  const auto& iface = b.interface();
  if (const int i = iface.find_data_input(port); i >= 0)
    return shown(b.data_input_type(i), b.data_input_storage(i));
  if (const int o = iface.find_data_output(port); o >= 0)
    return shown(b.data_output_type(o), b.data_output_storage(o));
  return std::nullopt;
}

}  // namespace

bool ManagedDevice::with_monitor(ManagedResource& res,
                                 std::function<void(ResourceMonitor&)> change) {
  if (!res.system || res.system->resources().empty() || !res.monitor) return false;
  rt::Resource* r = res.system->resources().front();
  ResourceMonitor* m = res.monitor.get();
  auto apply = [r, m, change = std::move(change)] {
    change(*m);
    r->set_observer(m->busy() ? m : nullptr);
  };
  if (!r->running()) {
    apply();
    return true;
  }
  auto done = std::make_shared<std::promise<void>>();
  auto result = done->get_future();
  r->post([done, apply] {
    apply();
    done->set_value();
  });
  return result.wait_for(std::chrono::seconds(1)) == std::future_status::ready;
}

ManagedDevice::Reply ManagedDevice::force(ManagedResource& res, rt::Block& b,
                                          const std::string& port, const rt::MgmRequest& r) {
  const auto& iface = b.interface();
  const int i = iface.find_data_input(port);
  if (i < 0) {
    if (const int o = iface.find_data_output(port); o >= 0) return force_output(res, b, o, r);
    return refuse(MgmReason::NoSuchObject, "FB '" + b.name() + "' has no data port '" + port + "'");
  }
  if (!*r.force) {
    if (!with_monitor(res, [&b, i](ResourceMonitor& m) { m.release(&b, i); }))
      return refuse(MgmReason::NotReady, "resource '" + res.name + "' did not answer within 1 s");
    return {};
  }
  // An input that reads its connection's value in place shares it with every reader: forcing it
  // would force them all.
  if (const rt::DataChannel* ch = b.input_channel(i); ch && ch->data() == b.data_input_storage(i))
    return refuse(MgmReason::InvalidOperation,
                  r.destination + " reads its connection in place: it cannot be forced alone");
  std::string error;
  rt::Value v = rt::Value::parse(b.data_input_type(i), r.source, error);
  if (!error.empty()) return refuse(MgmReason::BadParams, r.destination + ": " + error);
  auto value = std::make_shared<rt::Value>(std::move(v));
  if (!with_monitor(res, [&b, i, value](ResourceMonitor& m) { m.force(&b, i, *value); }))
    return refuse(MgmReason::NotReady, "resource '" + res.name + "' did not answer within 1 s");
  return {};
}

ManagedDevice::Reply ManagedDevice::force_output(ManagedResource& res, rt::Block& b, int o,
                                                 const rt::MgmRequest& r) {
  if (!*r.force) {
    if (!with_monitor(res, [&b, o](ResourceMonitor& m) { m.release_output(&b, o); }))
      return refuse(MgmReason::NotReady, "resource '" + res.name + "' did not answer within 1 s");
    return {};
  }
  std::string error;
  rt::Value v = rt::Value::parse(b.data_output_type(o), r.source, error);
  if (!error.empty()) return refuse(MgmReason::BadParams, r.destination + ": " + error);
  auto value = std::make_shared<rt::Value>(std::move(v));
  auto taken = std::make_shared<bool>(false);
  if (!with_monitor(res, [&b, o, value, taken](ResourceMonitor& m) {
        *taken = m.force_output(&b, o, *value);
      }))
    return refuse(MgmReason::NotReady, "resource '" + res.name + "' did not answer within 1 s");
  if (!*taken)
    return refuse(MgmReason::InvalidOperation,
                  r.destination + " is carried to another resource: it cannot be forced here");
  return {};
}

void ManagedDevice::install_event_watch(ManagedResource& res, const std::string& watch, bool on) {
  const auto at = split_port(watch);
  rt::Block* b = at ? running_block(res, options_.name, at->block) : nullptr;
  if (!b || !res.monitor) return;  // not started: START installs it
  const int e = b->interface().find_event_input(at->port);
  const int o = e < 0 ? b->interface().find_event_output(at->port) : -1;
  if (e < 0 && o < 0) return;
  const auto event = static_cast<std::uint32_t>(e >= 0 ? e : o);
  const bool input = e >= 0;
  with_monitor(res, [b, event, on, input](ResourceMonitor& m) {
    if (input && on) m.count(b, event);
    if (input && !on) m.stop_counting(b, event);
    if (!input && on) m.count_output(b, event);
    if (!input && !on) m.stop_counting_output(b, event);
  });
}

ManagedDevice::Reply ManagedDevice::watch(ManagedResource& res, const rt::MgmRequest& r) {
  const auto at = split_port(r.source);
  if (!at || !res.interfaces.count(at->block))
    return refuse(MgmReason::NoSuchObject, "no FB for '" + r.source + "' in " + res.name);
  const rt::BlockInterface& iface = res.interfaces.at(at->block);
  const bool data = iface.find_data_input(at->port) >= 0 || iface.find_data_output(at->port) >= 0;
  const bool event_in = iface.find_event_input(at->port) >= 0;
  const bool event_out = iface.find_event_output(at->port) >= 0;
  if (!data && !event_in && !event_out)
    return refuse(MgmReason::NoSuchObject, "FB '" + at->block + "' has no port '" + at->port + "'");
  const auto it = std::find(res.watches.begin(), res.watches.end(), r.source);
  if (r.action == MgmAction::Delete) {
    if (it == res.watches.end()) return refuse(MgmReason::NoSuchObject, "no watch on " + r.source);
    res.watches.erase(it);
    if (event_in || event_out) install_event_watch(res, r.source, false);
    return {};
  }
  if (it != res.watches.end()) return {};  // a second CREATE: no change
  res.watches.push_back(r.source);
  if (event_in || event_out) install_event_watch(res, r.source, true);
  return {};
}

std::string ManagedDevice::resource_watches(ManagedResource& res) {
  // Grouped by block, in the order the watches were made; per block its data ports, then its
  // events, as FORTE lists them.
  std::vector<std::pair<std::string, std::vector<std::string>>> by_block;
  for (const std::string& w : res.watches) {
    const auto at = split_port(w);
    auto g = std::find_if(by_block.begin(), by_block.end(),
                          [&](const auto& p) { return p.first == at->block; });
    if (g == by_block.end()) {
      by_block.push_back({at->block, {}});
      g = by_block.end() - 1;
    }
    g->second.push_back(at->port);
  }
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::steady_clock::now() - born_)
                      .count();
  std::string out;
  for (const auto& [fb, ports] : by_block) {
    rt::Block* b = running_block(res, options_.name, fb);
    if (!b) continue;  // not started: FORTE has no values to show either
    const ResourceMonitor* m = res.monitor.get();
    const std::string values = on_resource_thread(*b, [b, ports, m, ms] {
      std::string s, events;
      for (const std::string& p : ports) {
        if (const auto v = port_value(*b, p)) {
          const int i = b->interface().find_data_input(p);
          const int o = i < 0 ? b->interface().find_data_output(p) : -1;
          const bool forced =
              m && ((i >= 0 && m->forced(b, i)) || (o >= 0 && m->forced_output(b, o)));
          s += "<Port name=\"" + p + "\"><Data value=\"" + *v + "\" forced=\"" +
               (forced ? "true" : "false") + "\"/></Port>";
        } else if (const int e = b->interface().find_event_input(p),
                   o = b->interface().find_event_output(p);
                   e >= 0 || o >= 0) {
          const auto n = !m       ? 0
                         : e >= 0 ? m->counted(b, static_cast<std::uint32_t>(e))
                                  : m->counted_output(b, static_cast<std::uint32_t>(o));
          events += "<Port name=\"" + p + "\"><Data value=\"" + std::to_string(n) + "\" time=\"" +
                    std::to_string(ms) + "\"/>\n</Port>";
        }
      }
      return s + events;
    });
    if (!values.empty()) out += "<FB name=\"" + xml_escape(fb) + "\">" + values + "</FB>";
  }
  if (out.empty()) return {};
  return "<Resource name=\"" + xml_escape(res.name) + "\">" + out + "</Resource>";
}

ManagedDevice::Reply ManagedDevice::read(ManagedResource& res, const rt::MgmRequest& r) {
  if (r.object == rt::MgmObject::Watches) return Reply{MgmReason::Ready, read_watches()};
  if (r.object != rt::MgmObject::Connection)
    return refuse(MgmReason::InvalidObject, "READ takes a Connection or Watches");
  const auto at = split_port(r.source);
  if (!at || !res.interfaces.count(at->block))
    return refuse(MgmReason::NoSuchObject, "no FB for '" + r.source + "'");
  std::optional<std::string> value;
  if (rt::Block* b = running_block(res, options_.name, at->block)) {
    const std::string v =
        on_resource_thread(*b, [b, port = at->port] { return port_value(*b, port).value_or(""); });
    if (!v.empty()) value = v;
  } else {
    for (const auto& blk : res.network.blocks) {
      for (const auto& p : blk.parameters) {
        if (blk.name == at->block && p.port == at->port) value = xml_escape(p.value);
      }
    }
  }
  if (!value) return refuse(MgmReason::NoSuchObject, "no value for " + r.source);
  return Reply{MgmReason::Ready, "  <Connection Source=\"" + xml_escape(r.source) +
                                     "\" Destination=\"" + *value + "\" />"};
}

}  // namespace jb::management
