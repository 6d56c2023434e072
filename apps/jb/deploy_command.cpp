#include "deploy_command.hpp"
#include "jointblocks/common/exit_codes.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/common/child_process.hpp"
#include "jointblocks/dds/participant.hpp"
#include "jointblocks/distributed/device_outcome.hpp"
#include "jointblocks/distributed/device_supervisor.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/view/live_view.hpp"
#include "live_view_setup.hpp"

namespace jb::cli {
namespace {

namespace fs = std::filesystem;

struct DeployArgs {
  std::string file;
  std::string app;
  std::string duration;
  int domain = -1;
  std::string partition;
  std::string wait = "10s";
  std::string watchdog, hold;  ///< passed on (empty: jb run's defaults)
  bool rt = false;             ///< --rt for every device
  std::vector<int> cpus;       ///< with --rt: device i pinned to cpus[i % size] (none: unpinned)
  // Passed on to every `jb run --device` as they are.
  std::vector<std::string> type_dirs, interfaces, peers;
  std::string fbdk_interface;
  bool prefer_type_files = false;
  std::string joint_states_every;  ///< empty: jb run's default
  std::string ros_namespace;
  std::string view;         ///< --view PORT: the live view (empty: none)
  bool view_first = false;  ///< --view-first: the devices start once a page is open
};

std::atomic<int> g_signal{0};
void on_signal(int s) {
  g_signal.store(s);
}

/// What a deployment runs: the devices of `file` that hold blocks of the selected
/// applications, and with --view, the arm its SIM_CONTROL simulates.
struct DeployPlan {
  std::vector<std::string> devices;
  SimulatedArmModel arm;
};

Result<DeployPlan> plan_of(const DeployArgs& a) {
  rt::TypeLibrary types = jb::blocks::joint_type_library();
  auto sys = rt::load_system_file(a.file, types);
  if (!sys) return sys.error();
  auto net = rt::system_network(*sys, a.app, "");
  if (!net) return net.error();
  DeployPlan plan;
  std::set<std::string> used;
  for (const auto& b : net->blocks) used.insert(b.resource.substr(0, b.resource.find('.')));
  for (const auto& d : sys->devices)
    if (used.count(d.name)) plan.devices.push_back(d.name);  // file order
  if (plan.devices.empty()) return Error{a.file + ": no device has anything to run"};
  if (!a.view.empty()) {
    if (a.joint_states_every == "0")
      return Error{"--view draws the arm from the joint-state feed: --joint-states 0 turns it off"};
    auto arm = simulated_arm_of(*net, a.file);
    if (!arm) return arm.error();
    plan.arm = std::move(*arm);
  }
  return plan;
}

/// --view: the live view, listening before any device starts (and with --view-first, once a
/// page has opened it); null without --view.
Result<std::unique_ptr<view::LiveView>> open_view(const DeployArgs& a, const DeployPlan& plan,
                                                  const std::string& partition) {
  if (a.view.empty()) return std::unique_ptr<view::LiveView>();
  auto port = parse_view_port(a.view);
  if (!port) return port.error();
  view::LiveViewOptions o;
  o.port = *port;
  o.model = plan.arm.model;
  o.base_link = plan.arm.base;
  o.tip_link = plan.arm.tip;
  o.system = fs::path(a.file).stem().string();
  o.domain = a.domain;
  if (o.domain < 0) {
    const char* env = std::getenv("JB_DDS_DOMAIN");
    o.domain = env ? std::atoi(env) : 0;
  }
  o.partition = partition;
  o.interfaces = a.interfaces;
  o.peers = a.peers;
  o.ros_namespace = a.ros_namespace;
  o.devices = plan.devices;
  o.title = o.system;
  auto v = view::LiveView::start(o);
  if (!v) return v.error();
  std::printf("jb deploy: live view at %s\n", (*v)->url().c_str());
  std::fflush(stdout);
  if (a.view_first) {
    std::printf("jb deploy: --view-first: the devices start once a page has opened it\n");
    std::fflush(stdout);
    while ((*v)->pages() == 0 && g_signal.load() == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return v;
}

int deploy_devices(const DeployArgs& a, const std::vector<std::string>& devices,
                   const std::string& partition, const std::string& self);

int deploy(const DeployArgs& a) {
  auto plan = plan_of(a);
  if (!plan) {
    std::cerr << "jb deploy: " << plan.error().message << '\n';
    return kExitBadInput;
  }
  // A partition of its own: two deployments on one host never see each other.
  const std::string partition =
      !a.partition.empty() ? a.partition : dds::own_partition(fs::path(a.file).stem().string());
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::cerr << "jb deploy: cannot find the jb executable: " << ec.message() << '\n';
    return kExitBadInput;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  auto view = open_view(a, *plan, partition);
  if (!view) {
    std::cerr << "jb deploy: " << view.error().message << '\n';
    return kExitBadInput;
  }
  if (g_signal.load() != 0) {
    std::printf("jb deploy: stopped (a signal) before the devices started: nothing ran\n");
    return kExitOk;
  }
  const int code = deploy_devices(a, plan->devices, partition, self);
  if (*view) {
    const bool signalled = g_signal.load() != 0;
    (*view)->finish(signalled ? "the run was stopped (a signal)" : outcome_words(code),
                    std::chrono::seconds(2),
                    signalled ? view::RunEnd::Interrupted : view::RunEnd::Ended);
  }
  return code;
}

int deploy_devices(const DeployArgs& a, const std::vector<std::string>& devices,
                   const std::string& partition, const std::string& self) {
  // Each device says how it ended in a file of its own (JSON), read when it has ended.
  struct OutcomeDir {
    fs::path path = fs::temp_directory_path() / ("jb_deploy_" + std::to_string(getpid()));
    OutcomeDir() { fs::create_directories(path); }
    ~OutcomeDir() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  } outcomes;
  std::vector<distributed::SupervisedDevice> children;
  for (const std::string& d : devices) {
    std::vector<std::string> argv = {self, "--log-level", "info",    "run",    a.file, "--device",
                                     d,    "--partition", partition, "--wait", a.wait};
    if (!a.app.empty()) argv.insert(argv.end(), {"--app", a.app});
    if (!a.duration.empty()) argv.insert(argv.end(), {"--for", a.duration});
    if (a.domain >= 0) argv.insert(argv.end(), {"--domain", std::to_string(a.domain)});
    if (!a.watchdog.empty()) argv.insert(argv.end(), {"--watchdog", a.watchdog});
    if (!a.hold.empty()) argv.insert(argv.end(), {"--hold", a.hold});
    if (a.rt) argv.push_back("--rt");  // not pinned unless asked (docs/performance.md)
    if (a.rt && !a.cpus.empty())
      argv.insert(argv.end(), {"--cpu", std::to_string(a.cpus[children.size() % a.cpus.size()])});
    for (const auto& t : a.type_dirs) argv.insert(argv.end(), {"--types", t});
    if (a.prefer_type_files) argv.push_back("--prefer-type-files");
    for (const auto& i : a.interfaces) argv.insert(argv.end(), {"--interface", i});
    if (!a.fbdk_interface.empty()) argv.insert(argv.end(), {"--fbdk-interface", a.fbdk_interface});
    for (const auto& p : a.peers) argv.insert(argv.end(), {"--peer", p});
    if (!a.joint_states_every.empty())
      argv.insert(argv.end(), {"--joint-states", a.joint_states_every});
    if (!a.ros_namespace.empty()) argv.insert(argv.end(), {"--ros-namespace", a.ros_namespace});
    argv.insert(argv.end(), {"--outcome", (outcomes.path / (d + ".json")).string()});
    auto c = distributed::SupervisedDevice::spawn(d, argv);
    if (!c) {
      std::cerr << "jb deploy: " << c.error().message << '\n';
      for (auto& other : children) other.process.signal(SIGTERM);
      return kExitBadInput;
    }
    children.push_back(std::move(*c));
  }
  std::printf("jb deploy: %zu %s (", children.size(), children.size() == 1 ? "device" : "devices");
  for (std::size_t i = 0; i < children.size(); ++i)
    std::printf("%s%s pid %d", i ? ", " : "", children[i].device.c_str(),
                children[i].process.pid());
  std::printf("), partition %s\n", partition.c_str());
  std::fflush(stdout);

  const distributed::Supervision ended = distributed::supervise(children, "jb deploy", g_signal);
  const std::string& failed = ended.failed;
  const std::string& not_started = ended.not_started;
  const bool tests_failed = ended.tests_failed, fault = ended.fault;
  for (auto& c : children) {
    c.drain();
    if (!c.partial.empty()) std::printf("[%s] %s\n", c.device.c_str(), c.partial.c_str());
  }
  std::printf("jb deploy:");
  for (const auto& c : children)
    std::printf(" %s %s;", c.device.c_str(), describe_wait_status(c.status).c_str());
  std::printf("\n");
  if (!not_started.empty()) {
    // The others saw it leave (exit 5): what failed is the start; its outcome says why.
    std::string why = "see its lines";
    if (auto o = distributed::read_outcome(outcomes.path / (not_started + ".json"));
        o && !o->start_failures.empty())
      why = "INIT failed: " + o->start_failures.front().block + ": " +
            o->start_failures.front().reason;
    std::printf("jb deploy: failed to start: device %s (%s)\n", not_started.c_str(), why.c_str());
    return kExitStartFailed;
  }
  if (fault) {
    if (failed.empty())
      std::printf("jb deploy: failed during the run: a device stopped answering (see the logs)\n");
    else
      std::printf("jb deploy: failed during the run: device %s\n", failed.c_str());
    return kExitPeerFailed;
  }
  if (!failed.empty()) {
    std::printf("jb deploy: failed: device %s\n", failed.c_str());
    return kExitStartFailed;
  }
  if (g_signal.load() != 0) return 0;
  return tests_failed ? kExitTestsFailed : kExitOk;
}

}  // namespace

void add_deploy_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DeployArgs>();
  CLI::App* cmd = app.add_subcommand(
      "deploy",
      "run every device of a system as its own process, linked by Fast DDS, and watch them");
  cmd->add_option("file", args->file, "system file (.sys)")->required();
  cmd->add_option("--app", args->app, "run only this application (on the devices it is mapped to)");
  cmd->add_option("--for", args->duration, "stop after this long (e.g. 2s)");
  cmd->add_option("--domain", args->domain, "DDS domain id");
  cmd->add_option("--partition", args->partition, "DDS partition (default: one of its own)");
  cmd->add_option("--wait", args->wait, "how long each device waits for the others")
      ->capture_default_str();
  cmd->add_option("--watchdog", args->watchdog,
                  "a lockstep cycle whose torques take longer is a fault (jb run's default: 15ms)");
  cmd->add_option("--hold", args->hold,
                  "how long the simulator holds the arm after a fault (jb run's default: 1s)");
  cmd->add_flag("--rt", args->rt,
                "real-time scheduling for every device (SCHED_FIFO; not pinned unless --cpu)");
  cmd->add_option("--cpu", args->cpus,
                  "with --rt: pin the devices to these CPUs in turn (repeatable: the i-th device "
                  "to the i-th, modulo their number)");
  cmd->add_option("--types", args->type_dirs,
                  "more directories to search for .fbt/.adp/.dtp files (for every device)");
  cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                "a basic or simple FB's .fbt on the type path runs even where a C++ block has its "
                "name (for every device)");
  cmd->add_option("--fbdk-interface", args->fbdk_interface,
                  "passed on: where fbdk[].ip multicast leaves and joins (default 127.0.0.1)");
  cmd->add_option("--interface", args->interfaces,
                  "network address DDS may use (repeatable; default: loopback only)");
  cmd->add_option("--peer", args->peers,
                  "with --interface: a host to discover by unicast (repeatable)");
  cmd->add_option("--joint-states", args->joint_states_every,
                  "publish the simulated arm on ROS 2's /joint_states every this many cycles (0: "
                  "not at all; jb run's default: 10)");
  cmd->add_option("--ros-namespace", args->ros_namespace,
                  "publish the joint states as /NS/joint_states (two deployments on one domain "
                  "with the default share /joint_states)");
  cmd->add_option("--view", args->view,
                  "serve the live view on 127.0.0.1:PORT (0: any free port; the URL is printed): "
                  "the simulated arm as it runs, each device's state and the cycle times "
                  "(a system with a SIM_CONTROL)");
  cmd->add_flag("--view-first", args->view_first,
                "with --view: start the devices once a page has opened the view");
  cmd->callback([args, &exit_code] {
    if (args->view_first && args->view.empty()) {
      std::cerr << "jb deploy: --view-first is an option of --view PORT\n";
      exit_code = kExitBadInput;
      return;
    }
    exit_code = deploy(*args);
  });
}

}  // namespace jb::cli
