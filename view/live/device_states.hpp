// What the live view says of each device, from what the status topic has told it: a device's
// own last word, unless another device names it as the one it stopped for, or its record went
// (its process left) while it was still running. A killed process cannot say it failed; those
// two are how a watcher, like the devices themselves, learns it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/distributed/device_status.hpp"
#include "jointblocks/view/live_view.hpp"

namespace jb::view {

struct HeardDevice {
  distributed::DeviceStatus status;
  bool gone = false;  ///< its record went: the process left, or its lease lapsed
};

struct DeviceView {
  std::string name;
  std::string state;                                  ///< starting, running, held, stopped, failed
  std::string why;                                    ///< empty, or what the state rests on
  const distributed::DeviceStatus* status = nullptr;  ///< its last record (null: none heard)
};

/// Each device of `order`, in order. `end`: how the run ended, if it has (a device never heard
/// from is starting while it runs; at the end, failed, or stopped when a signal stopped the run).
std::vector<DeviceView> device_views(const std::vector<std::string>& order,
                                     const std::map<std::string, HeardDevice>& heard,
                                     std::optional<RunEnd> end);

}  // namespace jb::view
