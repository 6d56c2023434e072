// The simulator's process of a distributed tracking run (`jb demo --distributed`): its DDS
// participant and transport, the drive links its joints reach the arm through, the joint-state
// feed, its presence, and the other devices it starts. Opened before the system is loaded (the
// system needs the transport), started after it, closed in the order DDS's threads need: the
// system stops first, then the feed, the presence, the transport and the participant; the drive
// links and the other devices go last, with this object. Internal to the scenario library.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/child_process.hpp"
#include "jointblocks/dds/dds_transport.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/distributed/device_status.hpp"
#include "jointblocks/distributed/joint_state_feed.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/scenario/tracking_run.hpp"

namespace jb::scenario {

struct SimulatorDevice {
  std::string partition;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::DdsTransport> transport;
  std::unique_ptr<blocks::DriveLinks> drive_links;
  std::unique_ptr<distributed::JointStateFeed>
      joint_states;  ///< ROS 2's /joint_states, every 10th cycle
  std::unique_ptr<dds::Presence> presence;
  std::unique_ptr<distributed::StatusBeacon> status;  ///< "Sim"'s state and cycle times
  std::atomic<distributed::DeviceState> phase{distributed::DeviceState::Starting};
  std::vector<ChildProcess> children;  ///< every other device, a `jb run --device` each
  std::vector<std::string> child_devices;

  /// Before the system is loaded: --rt, the participant and the transport, `so` told to load
  /// the device "Sim" on it.
  Result<bool> open(const TrackingTask& task, const std::filesystem::path& system_file,
                    rt::SystemOptions& so);
  /// After: the drive links, the feed, the other devices started, the start barrier, and the
  /// watchdog on the cycle numbers (`period_ns`: the hold's period).
  Result<bool> start(const TrackingTask& task, rt::System& system,
                     const std::filesystem::path& system_file, std::int64_t period_ns);
  /// The system stopped, then what DDS's threads call into (see above).
  void close(rt::System& system);
  /// "Sim"'s status now (on the beacon's thread).
  distributed::DeviceStatus status_now() const;
};

}  // namespace jb::scenario
