// `jb serve`: a ManagedDevice behind a ManagementServer, its PUBLISH/SUBSCRIBE on Fast DDS so
// that devices served by other processes meet (a bare ID; docs/compatibility.md). It ends on
// SIGINT/SIGTERM, on a KILL of the device, or, as FORTE's system tests end, when every STEST_END
// of what was deployed has fired: exit 1 if a TEST_CONDITION failed.
#include "serve_command.hpp"

#include <arpa/inet.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "cli_support.hpp"
#include "device_run.hpp"
#include "jointblocks/blocks/drive.hpp"
#include "jointblocks/blocks/fbdk_network.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/dds/dds_comm_bus.hpp"
#include "jointblocks/dds/participant.hpp"
#include "jointblocks/management/management_server.hpp"
#include "jointblocks/runtime/test_report.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::cli {

namespace {

struct ServeArgs {
  std::string host = "127.0.0.1";
  int port = 61499;
  std::string name = "jb";
  std::vector<std::string> type_dirs;
  bool prefer_type_files = false;
  int domain = -1;
  std::string partition;
  bool local_bus = false;
  std::string fbdk_interface = "127.0.0.1";
};

/// How long a deploy must be silent before its tests or its arm count as done.
constexpr std::chrono::milliseconds kQuiet{500};

int serve(const ServeArgs& a) {
  stop_on_signals();
  auto services = std::make_shared<rt::SystemServices>();
  in_addr ignored{};
  if (::inet_pton(AF_INET, a.fbdk_interface.c_str(), &ignored) != 1) {
    std::cerr << "jb serve: --fbdk-interface: '" << a.fbdk_interface
              << "' is not an IPv4 address\n";
    return kExitBadInput;
  }
  services->get<rt::fbdk::FbdkNetwork>().interface = a.fbdk_interface;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::DdsCommBus> bus;
  if (!a.local_bus) {
    dds::DdsOptions o;
    const char* domain = std::getenv("JB_DDS_DOMAIN");
    o.domain = a.domain >= 0 ? a.domain : domain ? std::atoi(domain) : 0;
    const char* partition = std::getenv("JB_DDS_PARTITION");
    o.partition = !a.partition.empty() ? a.partition : partition ? partition : "jb-serve";
    auto p = dds::Participant::create(o);
    if (!p) {
      std::cerr << "jb serve: " << p.error().message << '\n';
      return kExitStartFailed;
    }
    participant = std::move(*p);
    // Every `jb serve` of a partition meets on the same topics: a PUBLISH of one device reaches
    // a SUBSCRIBE of the same ID on another.
    bus = std::make_unique<dds::DdsCommBus>(*participant, "serve");
    services->use_comm_bus(bus.get());
  }
  management::ManagedDeviceOptions options;
  options.name = a.name;
  options.registry = &blocks::joint_block_registry();
  for (const auto& d : a.type_dirs) options.type_path.emplace_back(d);
  options.type_path.push_back(blocks::joint_types_dir());
  options.prefer_type_files = a.prefer_type_files;
  options.services = services;
  int code = kExitOk;
  {
    management::ManagedDevice device(options);
    management::ServerOptions so;
    so.host = a.host;
    so.port = a.port;
    auto server = management::ManagementServer::open(device, so);
    if (!server) {
      std::cerr << server.error().message << '\n';
      return kExitBadInput;
    }
    // One write per line: a reader of the log never sees half of it.
    if (a.host != "127.0.0.1" && a.host != "localhost")
      std::fputs(("jb serve: warning: listening on " + a.host +
                  ": the management protocol has no authentication; whoever reaches this port "
                  "can CREATE, WRITE and KILL (docs/ide.md)\n")
                     .c_str(),
                 stderr);
    std::fprintf(stderr, "jb serve: device %s listening on %s:%d\n", a.name.c_str(), a.host.c_str(),
                 (*server)->port());
    std::atomic<bool> stop{false};
    std::thread watcher([&] {
      const rt::TestReport& tests = services->test_report();
      std::size_t failures_shown = 0;
      while (!stop.load()) {
        // As `jb run` ends: a signal, every STEST_END fired, every simulated arm at its end;
        // and as FORTE's process ends: a KILL of the device.
        // A deploy's tests are done once every STEST_END it has made has fired and the deploy
        // has ended (no resource made but not started, no request for half a second): a
        // resource's STEST_END may fire before the device's next resource is even sent.
        const int ends = tests.ends_expected.load();
        const bool tests_done = ends > 0 && tests.ends_fired.load() >= ends &&
                                device.test_ends_not_started() == 0 && device.quiet_for(kQuiet);
        if (stop_requested().load() || device.kill_requested() || tests_done ||
            (simulations_ended(*services) && device.quiet_for(kQuiet)))
          stop.store(true);
        // A block's INIT that failed for a reason of its own: said once, the device goes on
        // (the IDE shows the block's QO).
        const auto failures = services->start_failures();
        for (; failures_shown < failures.size(); ++failures_shown)
          std::fprintf(stderr, "jb serve: INIT failed: %s: %s\n",
                       failures[failures_shown].block.c_str(),
                       failures[failures_shown].reason.c_str());
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
    (*server)->run(stop);
    stop.store(true);
    watcher.join();
    server->reset();
    device.stop_all();
    // The state each simulated arm was left in, to the last bit, as `jb run` prints it.
    const auto& drives = blocks::drive_registry(*services);
    for (const std::string& name : drives.names()) {
      if (const auto arm = drives.find_arm(name))
        std::fprintf(stderr, "jb serve: drive '%s' made %ld steps; q =%s\n", name.c_str(),
                     arm->steps(), exact_joint_values(*arm).c_str());
    }
    const rt::TestReport& tests = services->test_report();
    if (tests.ends_fired.load() > 0)
      std::fprintf(stderr, "jb serve: %d of %d STEST_END blocks fired\n", tests.ends_fired.load(),
                   tests.ends_expected.load());
    if (tests.total() > 0) {
      std::printf("%d passed, %d failed\n", tests.passed.load(), tests.failed.load());
      if (tests.failed.load() > 0) code = kExitTestsFailed;
    }
    std::fflush(stdout);
  }  // the resources stop before the bus goes
  services->use_comm_bus(nullptr);
  return code;
}

struct BootArgs {
  std::string file, device, output;
  std::vector<std::string> resources;
};

int boot(const BootArgs& a) {
  rt::TypeLibrary types = blocks::joint_type_library();
  auto sys = rt::load_system_file(a.file, types);
  if (!sys) {
    std::cerr << "jb boot: " << sys.error().message << '\n';
    return kExitBadInput;
  }
  auto text = rt::boot_file_text(*sys, a.device, {a.resources.begin(), a.resources.end()});
  if (!text) {
    std::cerr << "jb boot: " << text.error().message << '\n';
    return kExitBadInput;
  }
  if (a.output.empty() || a.output == "-") {
    std::cout << *text;
    return kExitOk;
  }
  if (auto w = write_file(a.output, *text); !w) {
    std::cerr << "jb boot: " << w.error().message << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void add_serve_commands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "a device the 4diac IDE deploys to: FORTE's management protocol on a TCP port");
  cmd->add_option("--port", args->port, "TCP port (0: any free one, printed)")
      ->capture_default_str();
  cmd->add_option("--host", args->host,
                  "address to listen on; another than loopback lets anyone on the network "
                  "manage this device")
      ->capture_default_str();
  cmd->add_option("--name", args->name, "the device's name")->capture_default_str();
  cmd->add_option("--types", args->type_dirs, "folder of type files (.fbt/.adp/.dtp), repeatable");
  cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                "a basic or simple FB's .fbt runs where a C++ type has its name");
  cmd->add_option("--domain", args->domain, "DDS domain id (default $JB_DDS_DOMAIN or 0)");
  cmd->add_option("--partition", args->partition,
                  "DDS partition the devices meet in (default $JB_DDS_PARTITION or jb-serve)");
  cmd->add_option("--fbdk-interface", args->fbdk_interface,
                  "address of the interface fbdk[].ip multicast leaves and joins on")
      ->capture_default_str();
  cmd->add_flag("--local-bus", args->local_bus,
                "PUBLISH/SUBSCRIBE stay in this process (no Fast DDS)");
  cmd->callback([args, &exit_code] { exit_code = serve(*args); });

  auto b = std::make_shared<BootArgs>();
  CLI::App* bc = app.add_subcommand(
      "boot", "one device of a system as a FORTE boot file: the requests the 4diac IDE sends it");
  bc->add_option("file", b->file, "system file (.sys)")->required();
  bc->add_option("--device", b->device, "the device")->required();
  bc->add_option("--resource", b->resources,
                 "only this resource (repeatable; default: every resource of the device)");
  bc->add_option("-o,--output", b->output, "the boot file (.fboot; default: standard output)");
  bc->callback([b, &exit_code] { exit_code = boot(*b); });
}

}  // namespace jb::cli
