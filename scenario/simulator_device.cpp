#include "simulator_device.hpp"

#include <cstdio>

#include "jointblocks/common/realtime.hpp"
#include "jointblocks/distributed/peer_watch.hpp"
#include "jointblocks/distributed/start_barrier.hpp"
#include "lockstep_devices.hpp"

namespace jb::scenario {

Result<bool> SimulatorDevice::open(const TrackingTask& task,
                                   const std::filesystem::path& system_file,
                                   rt::SystemOptions& so) {
  partition = task.distribution.partition;
  if (partition.empty()) partition = dds::own_partition("demo");
  if (task.distribution.rt) {
    // Before the participant's and the resources' threads: they inherit it. Not pinned: a
    // process pinned to a busy CPU waits there while the other idles (docs/performance.md).
    if (const std::string missing = make_realtime(50, -1); !missing.empty())
      std::fprintf(stderr, "jb: warning: --rt: %s; running without\n", missing.c_str());
  }
  if (auto topic = dds::joint_state_topic(task.distribution.ros_namespace); !topic)
    return topic.error();
  dds::DdsOptions dds_options;
  dds_options.domain = task.distribution.domain;
  dds_options.partition = partition;
  auto p = dds::Participant::create(dds_options);
  if (!p) return p.error();
  participant = std::move(*p);
  transport = std::make_unique<dds::DdsTransport>(*participant, system_file.stem().string());
  so.device = "Sim";
  so.transport = transport.get();
  return true;
}

Result<bool> SimulatorDevice::start(const TrackingTask& task, rt::System& system,
                                    const std::filesystem::path& system_file,
                                    std::int64_t period_ns) {
  auto d = blocks::DriveLinks::open(system, *transport, std::chrono::milliseconds(200));
  if (!d) return d.error();
  drive_links = std::move(*d);
  joint_states = std::make_unique<distributed::JointStateFeed>(*participant, *drive_links, 10,
                                                               task.distribution.ros_namespace);
  // Every other device: a `jb run --device` of its own, on the same file and partition.
  if (auto r = spawn_devices(task, system, system_file, partition, children, child_devices); !r)
    return r.error();
  auto p = dds::Presence::create(*participant, system_file.stem().string(), "Sim");
  if (!p) return p.error();
  presence = std::move(*p);
  auto beacon = distributed::StatusBeacon::create(*participant, system_file.stem().string(),
                                                  [this] { return status_now(); });
  if (!beacon) return beacon.error();
  status = std::move(*beacon);
  auto ready = distributed::start_barrier(
      *system.links(), drive_links.get(), *presence,
      std::chrono::milliseconds(static_cast<long>(task.distribution.wait_s * 1000)));
  if (!ready) {
    phase.store(distributed::DeviceState::Failed);  // it did not start: its status says so
    return Error{"the simulator's device: " + ready.error().message + " after " +
                 std::to_string(task.distribution.wait_s) + " s (see " +
                 task.distribution.logs.string() + ")"};
  }
  // The watchdog on the cycle numbers (the heartbeat names whom to blame).
  dds::Presence* heard = presence.get();
  for (const auto& server : drive_links->servers())
    server->watch(std::chrono::microseconds(static_cast<long>(task.distribution.watchdog_s * 1e6)),
                  std::chrono::microseconds(static_cast<long>(period_ns / 1000)),
                  [heard] { return distributed::silent_peer(*heard, 3, true); });
  phase.store(distributed::DeviceState::Running);
  status->changed();
  return true;
}

distributed::DeviceStatus SimulatorDevice::status_now() const {
  distributed::DeviceStatus s;
  s.device = "Sim";
  s.state = phase.load();
  if (drive_links && !drive_links->servers().empty()) {
    const auto& server = *drive_links->servers().front();
    if (server.faulted()) {
      if (s.state == distributed::DeviceState::Running) s.state = distributed::DeviceState::Held;
      if (auto f = server.fault(); f && f->requested.empty()) s.blames = f->who;
    }
    const CycleHistogram& h = server.cycle_times();
    s.cycles = h.cycles();
    if (*s.cycles > 0) s.last_cycle_us = static_cast<double>(h.last_ns()) / 1e3;
    s.histogram = h.counts();
  }
  if (joint_states) s.feed_writer = joint_states->writer();
  return s;
}

void SimulatorDevice::close(rt::System& system) {
  system.stop();
  if (phase.load() != distributed::DeviceState::Failed)
    phase.store(distributed::DeviceState::Stopped);
  status.reset();  // its last record first: stopped (and whom a fault blamed, if one did)
  joint_states.reset();
  presence.reset();
  transport.reset();
  participant.reset();
}

}  // namespace jb::scenario
