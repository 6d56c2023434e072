// A device the 4diac IDE deploys to: IEC 61499-1's management requests (CREATE, WRITE, START,
// STOP, KILL, RESET, DELETE, QUERY, READ) applied to resources made one request at a time, with
// the responses and Reasons FORTE gives (docs/ide.md). `jb serve` puts it behind a TCP port.
//
// A resource collects its blocks, parameters and connections until START, which builds it as a
// system of its own (System::build: every type, port and connection checked; nothing half-built
// runs) and starts it. Each request is checked as it comes as far as FORTE checks it then: an
// unknown type, block or port is refused at once. All resources share one SystemServices (the
// bus, the FORTE test report), so PUBLISH and SUBSCRIBE of two resources meet.
//
// Thread-safe: every request takes the device's lock (management is never on the control path).
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/management/resource_monitor.hpp"
#include "jointblocks/runtime/management_request.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"

namespace jb::management {

struct ManagedDeviceOptions {
  std::string name = "jb";  ///< the device's name: a block's path is "name.RESOURCE.FB"
  const rt::TypeRegistry* registry = nullptr;    ///< required: the C++ block types
  std::vector<std::filesystem::path> type_path;  ///< folders of .fbt/.adp/.dtp files
  bool prefer_type_files = false;
  /// Shared by every resource (a bus that reaches other processes, chosen by the caller); null:
  /// one of the device's own.
  std::shared_ptr<rt::SystemServices> services;
};

/// One resource as the requests have made it.
struct ManagedResource {
  enum class State : std::uint8_t { Idle, Running, Stopped, Killed };
  std::string name, type;
  rt::NetworkSpec network;  ///< "FB" names, as the requests give them
  std::vector<rt::ParameterSpec> parameters;
  /// Each block's interface, from a scratch build at CREATE (what WRITE and CREATE Connection
  /// are checked against).
  std::map<std::string, rt::BlockInterface, std::less<>> interfaces;
  State state = State::Idle;
  std::unique_ptr<ResourceMonitor> monitor;  ///< with the system: its event counts and forces
  std::unique_ptr<rt::System> system;        ///< from START until RESET or DELETE (goes first)
  std::vector<std::string> watches;          ///< "FB.PORT", in the order they were made
};

class ManagedDevice {
 public:
  explicit ManagedDevice(ManagedDeviceOptions options);
  ~ManagedDevice();
  ManagedDevice(const ManagedDevice&) = delete;
  ManagedDevice& operator=(const ManagedDevice&) = delete;

  /// Runs one request sent to `destination` (empty: the device; else a resource's name) and
  /// returns the response's text. What was refused is logged with its reason.
  std::string execute(std::string_view destination, std::string_view request);

  /// No request has come for `quiet` (a deploy's requests come back to back).
  bool quiet_for(std::chrono::milliseconds quiet) const;
  /// STEST_END blocks of resources made but not started: tests still to come.
  int test_ends_not_started() const;
  /// Stops every running resource (the end of `jb serve`: what they did can then be read).
  void stop_all();
  /// A KILL of the device itself was received (`jb serve` ends).
  bool kill_requested() const { return kill_requested_.load(); }
  rt::SystemServices& services() { return *services_; }
  const std::string& name() const { return options_.name; }
  /// The resources' names and states (for a status line).
  std::vector<std::pair<std::string, ManagedResource::State>> resources() const;

 private:
  struct Reply {
    rt::MgmReason reason = rt::MgmReason::Ready;
    std::string body;  ///< a long response's body (empty: a short response)
  };
  Reply device_request(const rt::MgmRequest& r);
  Reply resource_request(ManagedResource& res, const rt::MgmRequest& r);
  Reply create_block(ManagedResource& res, const rt::MgmRequest& r);
  Reply write(ManagedResource& res, const rt::MgmRequest& r);
  Reply write_running(ManagedResource& res, const rt::MgmRequest& r);
  Reply connect(ManagedResource& res, const rt::MgmRequest& r);
  Reply remove(ManagedResource& res, const rt::MgmRequest& r);
  Reply change_state(ManagedResource& res, rt::MgmAction action);
  Reply start(ManagedResource& res);
  Reply query(const ManagedResource* res, const rt::MgmRequest& r);
  Reply read(ManagedResource& res, const rt::MgmRequest& r);
  Reply watch(ManagedResource& res, const rt::MgmRequest& r);
  Reply force(ManagedResource& res, rt::Block& b, const std::string& port, const rt::MgmRequest& r);
  Reply force_output(ManagedResource& res, rt::Block& b, int output, const rt::MgmRequest& r);
  /// An event input's count started (on) or stopped in a started resource.
  void install_event_watch(ManagedResource& res, const std::string& watch, bool on);
  std::string read_watches();
  /// The values of `res`'s watches as FORTE's READ Watches lays them out (empty: none).
  std::string resource_watches(ManagedResource& res);
  ManagedResource* find(std::string_view name);
  /// Runs `change` on the monitor where the resource's blocks may be touched (its thread if it
  /// runs), then attaches the monitor as its observer or detaches it as it has work or not.
  /// False if the resource did not answer within a second.
  bool with_monitor(ManagedResource& res, std::function<void(ResourceMonitor&)> change);
  /// Logs a refusal; returns the reply.
  Reply refuse(rt::MgmReason reason, const std::string& why);

  ManagedDeviceOptions options_;
  std::shared_ptr<rt::SystemServices> services_;
  std::unique_ptr<rt::TypeLibrary> scratch_types_;  ///< for the interfaces checked at CREATE
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<ManagedResource>> resources_;
  std::atomic<bool> kill_requested_{false};
  std::atomic<std::int64_t> last_request_ns_{0};  ///< steady clock, of the latest request
  std::string context_;                           ///< the request being run, for the log
  std::chrono::steady_clock::time_point born_ = std::chrono::steady_clock::now();  ///< event times
};

const char* state_name(ManagedResource::State s);

}  // namespace jb::management
