// The start of a device whose peers run in other processes: first its own channels and drive
// topics must have their other ends (its view), then every device it talks to must report the
// same (theirs: a DDS writer may see its reader before the reader sees the writer, and what is
// sent in between is lost). Only then does the device run.
#pragma once

#include <atomic>
#include <chrono>

#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/runtime/remote_links.hpp"

namespace jb::distributed {

/// Waits (up to `timeout`, or until `cancel` is set) for both; an error names the devices that
/// are not there. On success the presence says Running.
Result<bool> start_barrier(const rt::RemoteLinks& links, const blocks::DriveLinks* drives,
                           dds::Presence& presence, std::chrono::milliseconds timeout,
                           const std::atomic<bool>* cancel = nullptr);

}  // namespace jb::distributed
