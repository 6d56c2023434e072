// What a process of a distributed system watches while it runs: its peers. Two lines, as
// docs/distribution.md explains: the simulator's watchdog on the cycle numbers (DriveServer::
// watch) sees a cycle that does not complete; the presence heartbeat and DDS liveliness say
// which device has gone. A device that ended on purpose (its last word Stopping) is not a fault.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/runtime/remote_links.hpp"

namespace jb::distributed {

/// How long a watchdog waits for a cycle's torques, and how long a peer may be silent.
struct WatchLimits {
  std::chrono::milliseconds cycle{15};     ///< a lockstep cycle that takes longer is a fault
  std::chrono::milliseconds silence{100};  ///< a peer not heard of for longer has failed
};

/// The device of the system (any this process has heard of, not only its own peers) that has
/// failed: one of this machine whose process is gone once it has missed a heartbeat, or at once
/// when `cycle_stalled` (a watchdog's question: the kernel is asked of every peer, a few µs
/// each, so only then); one of another machine silent longest once it has missed `beats`.
/// Empty if every one beats, if a silent one's process still runs here (held by the scheduler,
/// or stuck: the stuck limit decides), or if it left on purpose.
std::string silent_peer(const dds::Presence& presence, int beats = 2, bool cycle_stalled = false);

/// A device of the system that has failed: silent for longer than `silence` (any device heard
/// of: a joint two links away is a fault too), or the DDS liveliness of its presence writer
/// lapsed; with why ("silent for 104 ms", "DDS liveliness lost"). Devices that left on purpose
/// have not failed.
struct PeerFailure {
  std::string device;
  std::string why;
};
std::optional<PeerFailure> failed_peer(const dds::Presence& presence,
                                       std::chrono::milliseconds silence);

/// One line for a watchdog's fault: "cycle 812 stalled (no torque of joints 3, 4) and device
/// Joint3 stopped beating; detected 9.8 ms after the cycle began", or "cycle 812 did not
/// complete within 15 ms (...): no device stopped beating (one is stuck); ...".
std::string describe(const blocks::DriveFault& fault, std::chrono::milliseconds limit);

}  // namespace jb::distributed
