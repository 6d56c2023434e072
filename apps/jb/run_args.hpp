// The options `jb run`, `jb check` and `jb types` share (the device run's, distributed/), and
// the one way they load a system.
#pragma once

#include <memory>
#include <string>

#include "jointblocks/distributed/device_run.hpp"

namespace jb::cli {

using RunControl = jb::distributed::RunControl;
/// The device run's options, and `jb types`' own.
struct RunArgs : jb::distributed::DeviceRunOptions {
  std::string export_dir;    ///< jb types --export
  std::string coverage_dir;  ///< jb types --coverage
};

/// The system of `a.file` as jb runs it (distributed::load_system).
inline Result<std::unique_ptr<rt::System>> load(
    const RunArgs& a, bool manual_clock, rt::Transport* transport = nullptr,
    std::shared_ptr<rt::SystemServices> services = nullptr) {
  return jb::distributed::load_system(a, manual_clock, transport, std::move(services));
}

}  // namespace jb::cli
