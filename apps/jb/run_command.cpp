#include "run_command.hpp"
#include "check_command.hpp"
#include "device_run.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "run_args.hpp"
#include "types_command.hpp"

#include "cli_support.hpp"
#include "coverage_command.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/xml_escape.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "jointblocks/common/log.hpp"
#include "jointblocks/common/realtime.hpp"
#include "jointblocks/dds/dds_comm_bus.hpp"
#include "jointblocks/dds/dds_transport.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/distributed/device_outcome.hpp"
#include "jointblocks/distributed/joint_state_feed.hpp"
#include "jointblocks/distributed/peer_watch.hpp"
#include "jointblocks/distributed/start_barrier.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/test_report.hpp"
#include "jointblocks/runtime/type_writer.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace jb::rt;

int run(const RunArgs& a) {
  jb::distributed::DeviceOutcome out;
  out.device = a.device;
  out.exit_code = run_device_with_signals(a, out);
  if (!a.outcome.empty()) {
    if (auto w = jb::distributed::write_outcome(out, a.outcome); !w) {
      std::cerr << "jb run: " << w.error().message << '\n';
      if (out.exit_code == kExitOk) return kExitBadInput;
    }
  }
  return out.exit_code;
}

}  // namespace

void add_run_commands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run_cmd = app.add_subcommand(
      "run", "load and run an IEC 61499 system (.sys) or a FORTE boot file (.fboot)");
  run_cmd->add_option("file", args->file, "system file (.sys) or FORTE boot file (.fboot)")
      ->required();
  run_cmd->add_option("--device", args->device,
                      "run only this device; connections to the others go over Fast DDS");
  run_cmd->add_option("--domain", args->domain, "DDS domain id (default $JB_DDS_DOMAIN or 0)");
  run_cmd->add_option("--partition", args->partition,
                      "DDS partition (default $JB_DDS_PARTITION or jb-<file name>)");
  run_cmd->add_option("--fbdk-interface", args->fbdk_interface,
                      "address of the interface fbdk[].ip multicast leaves and joins on "
                      "(default 127.0.0.1: this host only)");
  run_cmd->add_option("--interface", args->interfaces,
                      "network address DDS may use (repeatable; default: loopback only)");
  run_cmd->add_option("--peer", args->peers,
                      "with --interface: a host to discover by unicast (repeatable; default: "
                      "multicast discovery)");
  run_cmd->add_option("--foreign-device", args->foreign_devices,
                      "with --device: a device of the file that is no jb process (a FORTE "
                      "device on an fbdk[] link): not waited for or watched (repeatable)");
  run_cmd->add_option("--wait", args->wait, "how long to wait for the other devices")
      ->capture_default_str();
  run_cmd
      ->add_option("--watchdog", args->watchdog,
                   "with --device: a lockstep cycle whose torques take longer is a fault")
      ->capture_default_str();
  run_cmd
      ->add_option("--hold", args->hold,
                   "with --device: how long the simulator holds the arm after a fault")
      ->capture_default_str();
  run_cmd
      ->add_option("--joint-states", args->joint_states_every,
                   "with --device: publish the simulated arm on ROS 2's /joint_states every "
                   "this many cycles (0: not at all)")
      ->capture_default_str();
  run_cmd->add_option("--ros-namespace", args->ros_namespace,
                      "with --device: publish the joint states as /NS/joint_states (ROS 2 topics "
                      "know no DDS partition: two deployments on one domain need two namespaces)");
  run_cmd->add_flag("--rt", args->rt,
                    "real-time scheduling: SCHED_FIFO for this process (a warning where not "
                    "permitted)");
  run_cmd->add_option("--cpu", args->cpu, "with --rt: pin this process to this CPU");
  run_cmd->add_option("--outcome", args->outcome,
                      "write how the run ended as JSON to this file (for a supervisor: jb deploy, "
                      "the distributed demo)");
  run_cmd->add_option("--app", args->app,
                      "run only this application (on the devices it is mapped to)");
  run_cmd->add_option("--for", args->duration,
                      "stop after this long (e.g. 2s, 500ms); default: until SIGINT/SIGTERM");
  run_cmd->add_flag("--trace", args->trace, "print every event as it is dispatched");
  run_cmd->add_option("--types", args->type_dirs,
                      "more directories to search for .fbt/.adp/.dtp files");
  run_cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                    "a basic or simple FB's .fbt on the type path runs even where a C++ block "
                    "has its name (by default the C++ block wins)");
  run_cmd->callback([&exit_code, args] { exit_code = run(*args); });

  CLI::App* check_cmd = app.add_subcommand("check", "validate a system without running it");
  check_cmd->add_option("file", args->file, "system file (.sys) or FORTE boot file (.fboot)")
      ->required();
  check_cmd->add_option("--device", args->device, "check only this device");
  check_cmd->add_option("--app", args->app, "check only this application");
  check_cmd->add_option("--types", args->type_dirs,
                        "more directories to search for .fbt/.adp/.dtp files");
  check_cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                      "a basic or simple FB's .fbt on the type path runs even where a C++ block "
                      "has its name (by default the C++ block wins)");
  check_cmd->callback([&exit_code, args] { exit_code = check(*args); });

  CLI::App* types_cmd = app.add_subcommand(
      "types", "list the types the runtime knows (name, kind, where from), or export them");
  types_cmd->add_option("--export", args->export_dir,
                        "write .fbt/.dtp interface files here for the 4diac IDE");
  types_cmd->add_option("--types", args->type_dirs, "more directories of type files to list");
  types_cmd->add_option("--coverage", args->coverage_dir,
                        "load and start every type of this library as a one-block system and "
                        "report, per folder, how many run, and why each other one does not");
  types_cmd->callback([&exit_code, args] {
    if (!args->coverage_dir.empty())
      exit_code = type_coverage(args->coverage_dir);
    else
      exit_code = args->export_dir.empty() ? list_types(*args) : export_types(*args);
  });
}

}  // namespace jb::cli
