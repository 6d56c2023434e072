#include "device_states.hpp"

namespace jb::view {

std::vector<DeviceView> device_views(const std::vector<std::string>& order,
                                     const std::map<std::string, HeardDevice>& heard,
                                     std::optional<RunEnd> end) {
  std::vector<DeviceView> out;
  for (const std::string& d : order) {
    DeviceView v;
    v.name = d;
    std::string blamer;
    for (const auto& [other, h] : heard)
      if (other != d && h.status.blames == d) {
        blamer = other;
        break;
      }
    const auto it = heard.find(d);
    if (it != heard.end()) v.status = &it->second.status;
    if (!blamer.empty()) {
      v.state = "failed";
      v.why = "named by " + blamer;
    } else if (!v.status && !end) {
      v.state = "starting";
      v.why = "not heard from yet";
    } else if (!v.status && *end == RunEnd::Interrupted) {
      v.state = "stopped";
      v.why = "never heard from: a signal stopped the run first";
    } else if (!v.status) {
      v.state = "failed";
      v.why = "never heard from";
    } else if (v.status->state == distributed::DeviceState::Failed) {
      v.state = "failed";
      v.why = "its start failed";
    } else if (it->second.gone && v.status->state != distributed::DeviceState::Stopped) {
      v.state = "failed";
      v.why = "its process is gone (its status lapsed while " +
              std::string(distributed::device_state_name(v.status->state)) + ")";
    } else {
      v.state = distributed::device_state_name(v.status->state);
      if (!v.status->blames.empty()) v.why = "for " + v.status->blames;
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace jb::view
