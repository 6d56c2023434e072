// What one device's process reports when it ends (`jb run --device D --outcome FILE`), as JSON
// a supervisor reads (jb deploy, the distributed demo), never parsed from its log: how it ended,
// what it sent and refused, why it did not start, what it saw fail, the arm it served.
// Every count it did not measure is absent (null), not 0.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::distributed {

struct DeviceOutcome {
  std::string device;
  int exit_code = 0;
  /// The links to the other devices (absent: this device has none).
  struct Links {
    std::uint64_t sent = 0, received = 0, refused = 0, lost = 0, past_cycle = 0;
  };
  std::optional<Links> links;
  std::optional<std::uint64_t> drive_messages;  ///< drive states out and torques in (absent: none)
  struct StartFailure {
    std::string block, reason;
  };
  std::vector<StartFailure> start_failures;  ///< the blocks whose INIT failed (exit 4)
  std::string failure;                       ///< the fault this device saw (exit 5), or empty
  struct Drive {
    std::string name;
    long steps = 0;
    std::vector<double> q;   ///< the arm's joint positions when it ended (JSON keeps the bits)
    std::vector<double> qd;  ///< and its joint rates
    /// CLOCK_MONOTONIC when its first cycle began (absent: none began, or not served here)
    std::optional<std::int64_t> first_cycle_ns;
  };
  std::vector<Drive> drives;  ///< the arms this device simulated
};

/// Writes it as JSON (an error names the file).
Result<bool> write_outcome(const DeviceOutcome& outcome, const std::filesystem::path& file);
/// Reads one written by write_outcome (an error names the file and what is wrong).
Result<DeviceOutcome> read_outcome(const std::filesystem::path& file);

}  // namespace jb::distributed
