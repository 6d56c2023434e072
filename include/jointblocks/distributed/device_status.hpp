// Each device's state and cycle times, on a status topic of their own, for whoever watches a
// deployment (the live view, docs/view.md). A device's process publishes its record four times
// a second and when its state changes, from a thread of its own: never from the control cycle.
// The topic is keyed by device, transient-local and leased ("jb/<system>/status"), so a watcher
// that joins late gets every device's last record, and learns within the lease when a process
// is gone. The record is JSON text:
//   {"device": "J1", "state": "running", "blames": "", "cycles": 1234 | null,
//    "last_cycle_us": 371.2 | null, "histogram": [40 counts] | null,
//    "feed_writer": "9f2c0e4b7a1d3e55" | null}
// Only a device that simulates an arm times cycles (a lockstep cycle is the simulator's, from the
// arm's state sent to its last torque in); the others' cycle fields are null: not recorded. It
// also names its joint-state feed's DDS writer (16 hex digits of dds::Writer::id): the feed is
// outside the partition, this topic inside, so a watcher tells its own deployment's feed from
// another's on the same ROS 2 topic.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/common/cycle_histogram.hpp"
#include "jointblocks/common/result.hpp"
#include "jointblocks/dds/participant.hpp"

namespace jb::distributed {

/// starting: waiting for its peers; running; held: the simulator holds its arm (a fault, or
/// asked); stopped: ended on purpose; failed: its own start failed. A device whose process is
/// gone cannot say it failed: the watcher sees its record go (and others name it in `blames`).
enum class DeviceState { Starting, Running, Held, Stopped, Failed };
const char* device_state_name(DeviceState s);
std::optional<DeviceState> device_state_from(const std::string& name);

struct DeviceStatus {
  std::string device;
  DeviceState state = DeviceState::Starting;
  std::string blames;  ///< the device this one stops or holds for (empty: none)
  /// The cycles timed, the last one's time and the histogram (CycleHistogram's bins), where
  /// this device times cycles.
  std::optional<std::uint64_t> cycles;
  std::optional<double> last_cycle_us;
  std::optional<std::array<std::uint64_t, CycleHistogram::kBins>> histogram;
  std::optional<std::uint64_t> feed_writer;  ///< its /joint_states writer, where it has one
};

inline constexpr std::size_t kDeviceStatusBytes = 2048;
/// A process gone is seen gone within this (its record's lease).
inline constexpr std::chrono::milliseconds kStatusLease{1000};
inline constexpr std::chrono::milliseconds kStatusPeriod{250};

std::string encode_status(const DeviceStatus& s);
/// An error says what is wrong with the text (a record of another program, or a newer jb).
Result<DeviceStatus> decode_status(std::string_view text);

/// Publishes a device's status every kStatusPeriod, and at once when `changed()` is called, as
/// `sample` says it is (called on the beacon's thread). The last record stays with the topic
/// until the process leaves.
class StatusBeacon {
 public:
  static Result<std::unique_ptr<StatusBeacon>> create(dds::Participant& participant,
                                                      const std::string& system,
                                                      std::function<DeviceStatus()> sample);
  ~StatusBeacon();  ///< publishes a last record first
  StatusBeacon(const StatusBeacon&) = delete;
  StatusBeacon& operator=(const StatusBeacon&) = delete;
  void changed();

 private:
  StatusBeacon() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads every device's status of `system`: `on_status` for each record, `on_gone` when a
/// device's record goes (its process left or its lease lapsed), on a DDS thread.
Result<dds::Reader*> read_status(dds::Participant& participant, const std::string& system,
                                 std::function<void(const DeviceStatus&)> on_status,
                                 std::function<void(const std::string& device)> on_gone);

}  // namespace jb::distributed
