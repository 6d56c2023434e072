// The live view of a deployment (`jb deploy ... --view PORT`, `jb demo --distributed --view
// PORT`): the 3D view's page served on loopback, fed as the arm runs. It reads what the devices
// publish anyway, as any other watcher would: the joint-state feed (ROS 2's /joint_states, from
// the simulator's device) and the status topic (each device's state and cycle times,
// distributed/device_status.hpp). Every body's pose is computed here, with the robot core's own
// kinematics, and streamed to the page as Server-Sent Events (docs/view.md).
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::view {

/// How a run ended, for what the page says of a device never heard from: it failed before it
/// could say anything (Ended), or a signal stopped the run before it started (Interrupted).
enum class RunEnd { Ended, Interrupted };

struct LiveViewOptions {
  int port = 0;                     ///< on 127.0.0.1; 0: one the kernel picks (port() says which)
  std::filesystem::path model;      ///< the simulated arm's (SIM_CONTROL's MODEL)
  std::string base_link, tip_link;  ///< SIM_CONTROL's BASE and TIP
  std::string system;               ///< the system's name (its topics' "jb/<system>/...")
  int domain = 0;                   ///< the deployment's DDS domain and partition
  std::string partition;
  std::vector<std::string> interfaces, peers;  ///< as the devices' (empty: loopback only)
  std::string ros_namespace;                   ///< where its /joint_states are
  std::vector<std::string> devices;  ///< the devices to show, in order (others heard are added)
  std::string title;                 ///< the page's heading (empty: the robot's name)
};

class LiveView {
 public:
  /// Listens (an error names the port: taken, or not one), reads the model, joins the domain.
  static Result<std::unique_ptr<LiveView>> start(const LiveViewOptions& options);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  int port() const;
  std::string url() const;
  /// Pages that have the stream open now.
  std::size_t pages() const;
  /// Joint states taken from the feed so far.
  std::size_t states() const;
  /// The run has ended (`outcome` in a line): every page gets the last state, the devices' last
  /// statuses and an end event with the outcome, within `linger`; then the streams close. The
  /// page keeps what it shows.
  void finish(const std::string& outcome, std::chrono::milliseconds linger,
              RunEnd end = RunEnd::Ended);

 private:
  LiveView() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jb::view
