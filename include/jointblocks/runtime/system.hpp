// A loaded IEC 61499 system, built into devices and resources in this process: what `jb run`
// and `jb check` use, and what tests load. Nothing is built if the files have an error.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "jointblocks/runtime/remote_links.hpp"
#include "jointblocks/runtime/transport.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::rt {

class SystemServices;
struct TestReport;

struct SystemOptions {
  std::string application;  ///< run only this application (empty: all deployed ones)
  std::string device;       ///< run only this device (empty: all, in this process)
  std::vector<std::filesystem::path> type_path;  ///< beside the file's own directory
  /// A basic or simple FB's .fbt on the type path runs (by the Structured Text engine) even
  /// where a C++ block type has its name; by default the C++ type wins.
  bool prefer_type_files = false;
  bool manual_clock = false;  ///< virtual time (tests): advance with Device::timers().advance()
  /// The C++ block types it may use (jb::blocks::standard_registry() for a 4diac project,
  /// jb::blocks::joint_block_registry() with the joint modules). Required: the runtime core
  /// has no block type of its own, and a load without one is refused.
  const TypeRegistry* registry = nullptr;
  /// With `device`: the other devices run in other processes, reached through this (it must
  /// outlive the system). Null: `device` runs alone and a connection to another device is an
  /// error.
  Transport* transport = nullptr;
  /// With `device`: devices of the file that are no jointblocks process (a FORTE device): they
  /// have no presence, so they are never waited for or watched as the peers of a block that
  /// talks by address (Block::talks_to_unnamed_devices). Each must be a device of the file.
  std::vector<std::string> foreign_devices;
  /// What its blocks share (drives, buses, the test report): null, one of its own; given, the
  /// caller's (which registered a drive or chose a bus before the load).
  std::shared_ptr<SystemServices> services;
};

/// An application of a system file that no Mapping places on a device (the usual state of a
/// file fresh from the 4diac IDE's application editor): checked, but nothing of it would run.
struct UnmappedApplication {
  std::string name;
  std::size_t blocks = 0;       ///< leaf blocks, composites expanded
  std::size_t connections = 0;  ///< as the file lists them (adapter connections count once)
};

struct MappingCheck {
  std::size_t applications = 0;  ///< in the file (or the one selected)
  std::vector<UnmappedApplication> unmapped;
};

class System {
 public:
  static Result<std::unique_ptr<System>> load(const std::filesystem::path& file,
                                              const SystemOptions& options = {});
  /// The same from a system read already (or made from management requests: `jb serve`). Its
  /// `file` names it in messages; its folder is searched for types and a virtual DNS, none if
  /// empty.
  static Result<std::unique_ptr<System>> build(SystemSpec spec, const SystemOptions& options);
  /// Stops every resource first (their blocks' on_stop may still send through links).
  ~System();

  /// The applications of `file` no block of which is mapped, each built into a scratch resource
  /// that never runs (types, ports and connections checked as a deployment would): an error
  /// names the file, line and element; nothing runs.
  static Result<MappingCheck> check_unmapped(const std::filesystem::path& file,
                                             const SystemOptions& options = {});

  const std::vector<std::unique_ptr<Device>>& devices() const { return devices_; }
  const std::vector<Resource*>& resources() const { return resources_; }
  /// A block by instance path: "App.FB" for application blocks, "Device.Resource.FB" for a
  /// resource's own.
  Block* find(std::string_view path) const { return network_.find(path); }
  std::size_t block_count() const { return network_.blocks.size(); }
  /// The links to devices in other processes (null when everything runs here).
  const RemoteLinks* links() const { return links_.get(); }
  /// Every block by instance path, those of devices in other processes included (built, never
  /// run: their parameters say what they would do).
  const std::map<std::string, Block*, std::less<>>& blocks() const { return network_.blocks; }
  /// Whether `b` runs in this process.
  bool runs_here(const Block* b) const;

  /// What its blocks share: its drives, its buses, its test report (system_services.hpp).
  SystemServices& services() const { return *services_; }
  const std::shared_ptr<SystemServices>& shared_services() const { return services_; }
  TestReport& test_report() const;

  /// Starts every resource's thread (E_RESTART blocks emit COLD).
  void start();
  /// Stops every resource (see Resource::stop for what happens to queued events).
  void stop();
  /// Manual mode: starts every resource without threads and runs them until idle.
  void start_manual();
  void run_until_idle();

 private:
  static Result<std::unique_ptr<System>> load_checked(const std::filesystem::path& file,
                                                      const SystemOptions& options);
  static Result<std::unique_ptr<System>> build_checked(SystemSpec spec,
                                                       const SystemOptions& options);
  int ends_expected_ = 0;  ///< its STEST_END blocks, added to its services' test report
  std::shared_ptr<SystemServices> services_;  ///< outlives every block
  std::unique_ptr<TypeLibrary> types_;        ///< first in, last out: everything points into it
  std::vector<std::unique_ptr<Device>> devices_;
  std::vector<std::unique_ptr<Device>> remote_devices_;  ///< built, never run (other processes)
  std::unique_ptr<RemoteLinks> links_;
  std::vector<Resource*> resources_;
  BuiltNetwork network_;
};

}  // namespace jb::rt
