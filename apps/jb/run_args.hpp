// The options `jb run`, `jb check` and `jb types` share (the device run's, distributed/), and
// the one way they load a system.
#pragma once

#include <memory>

#include "jointblocks/distributed/device_run.hpp"

namespace jb::cli {

using RunControl = jb::distributed::RunControl;
using RunArgs = jb::distributed::DeviceRunOptions;

/// The system of `a.file` as jb runs it (distributed::load_system).
inline Result<std::unique_ptr<rt::System>> load(
    const RunArgs& a, bool manual_clock, rt::Transport* transport = nullptr,
    std::shared_ptr<rt::SystemServices> services = nullptr) {
  return jb::distributed::load_system(a, manual_clock, transport, std::move(services));
}

}  // namespace jb::cli
