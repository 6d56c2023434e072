#include "assemble_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "cli_support.hpp"
#include "device_run.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/distributed/module_announcement.hpp"
#include "jointblocks/modules/arm_assembly.hpp"
#include "task_options.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct AssembleArgs : TaskArgs {
  std::string robot_name;
  int expect = 0;            ///< --modules: wait for this many (0: until the announcements rest)
  std::string wait = "10s";  ///< how long to wait for them
  std::string quiet = "1s";  ///< without --modules: no new announcement for this long
  std::string out = "out/assemble";
  std::string watchdog =
      "15ms";               ///< the simulator's: a lockstep cycle that takes longer is a fault
  std::string hold = "1s";  ///< how long the simulator holds the arm after one
  int domain = -1;
  std::vector<std::string> interfaces, peers;
};

/// The announcements once they are complete (--modules) or at rest, within --wait.
std::vector<distributed::AnnouncedModule> await_modules(const distributed::ModuleDirectory& d,
                                                        const AssembleArgs& a,
                                                        std::chrono::nanoseconds wait,
                                                        std::chrono::nanoseconds quiet) {
  const auto until = Clock::now() + wait;
  std::uint64_t seen = d.version();
  auto last_change = Clock::now();
  while (Clock::now() < until) {
    const auto present = d.present();
    if (a.expect > 0 && static_cast<int>(present.size()) >= a.expect) return present;
    if (a.expect == 0 && !present.empty() && Clock::now() - last_change >= quiet) return present;
    const std::uint64_t now = d.wait_change(seen, 20ms);
    if (now != seen) {
      seen = now;
      last_change = Clock::now();
    }
  }
  return d.present();
}

/// The modules that can be placed: every announcement that was refused is said, and left out.
std::vector<modules::SourcedModule> usable(const std::vector<distributed::AnnouncedModule>& all) {
  std::vector<modules::SourcedModule> out;
  for (const auto& m : all) {
    if (!m.description) {
      std::cerr << "jb assemble: refused: " << m.refused << "\n";
      continue;
    }
    out.push_back({*m.description, m.source});
  }
  return out;
}

/// Runs devices `names` of `system` in this process, each on a thread of its own; the worst
/// exit code.
int run_devices(const AssembleArgs& a, const fs::path& system, const std::string& partition,
                const std::vector<std::string>& names) {
  std::vector<int> codes(names.size(), kExitOk);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < names.size(); ++k) {
    threads.emplace_back([&, k] {
      RunArgs run;
      run.file = system.string();
      run.device = names[k];
      run.domain = a.domain;  // -1: $JB_DDS_DOMAIN or 0, as the announcements
      run.partition = partition;
      run.interfaces = a.interfaces;
      run.peers = a.peers;
      run.watchdog = a.watchdog;
      run.hold = a.hold;
      distributed::DeviceOutcome outcome;
      codes[k] = run_device(run, outcome);
    });
  }
  for (auto& t : threads) t.join();
  int worst = kExitOk;
  for (int c : codes) worst = std::max(worst, c);
  return worst;
}

int run_assemble(AssembleArgs a) {
  const auto wait = parse_duration(a.wait);
  const auto quiet = parse_duration(a.quiet);
  if (!wait || !quiet) {
    std::cerr << "jb assemble: --wait and --quiet take a duration (e.g. 10s, 500ms)\n";
    return kExitBadInput;
  }
  auto participant = distributed::robot_participant(a.robot_name, a.domain, a.interfaces, a.peers);
  if (!participant) {
    std::cerr << "jb assemble: " << participant.error().message << "\n";
    return 1;
  }
  auto directory = distributed::ModuleDirectory::create(**participant, a.robot_name);
  auto placements = distributed::PlacementWriter::create(**participant, a.robot_name);
  if (!directory || !placements) {
    std::cerr << "jb assemble: "
              << (!directory ? directory.error().message : placements.error().message) << "\n";
    return 1;
  }
  const auto announced = await_modules(**directory, a, *wait, *quiet);
  if (announced.empty()) {
    std::cerr << "jb assemble: no module of robot '" << a.robot_name << "' announced itself within "
              << a.wait << " (are they running, with --robot " << a.robot_name
              << " and the same --domain?)\n";
    return kExitPeersMissing;
  }
  const auto present = usable(announced);
  auto arm = modules::assemble(present);
  if (!arm) {
    std::cerr << "jb assemble: " << arm.error().message << "\n";
    for (const auto& d : (*directory)->departed()) {
      std::cerr << "  module '" << d.id << "' (" << d.source << ") went: it withdrew, ended, or "
                << "its lease of " << distributed::kModuleLease.count() << " ms lapsed\n";
    }
    std::cerr << "jb assemble: no arm is placed; nothing moves\n";
    return kExitBadInput;
  }
  std::printf("jb assemble: robot '%s': %s", a.robot_name.c_str(),
              modules::describe_arm(*arm).c_str());

  // The controller jb gen writes for the joined URDF, one device per joint module.
  std::error_code ec;
  fs::create_directories(a.out, ec);
  const fs::path urdf = fs::path(a.out) / (a.robot_name + ".urdf");
  if (auto w = write_file(urdf, modules::joined_urdf(*arm, a.robot_name)); !w) {
    std::cerr << "jb assemble: " << w.error().message << "\n";
    return 1;
  }
  a.robot = urdf.string();
  auto task = make_task(a, "jb assemble");
  if (!task) {
    std::cerr << "jb assemble: " << task.error().message << "\n";
    return kExitBadInput;
  }
  task->controller.devices = scenario::DeviceLayout::PerJoint;
  task->system_dir = a.out;
  auto prepared = scenario::prepare_controller(*task);
  if (!prepared) {
    std::cerr << "jb assemble: " << prepared.error().message << "\n";
    return kExitBadInput;
  }
  const fs::path system = fs::path(a.out) / "controller.sys";
  if (auto w = write_file(system, prepared->system_text); !w) {
    std::cerr << "jb assemble: " << w.error().message << "\n";
    return 1;
  }
  distributed::Placement placement;
  placement.generation = 1;
  placement.partition = dds::own_partition("assemble-" + a.robot_name);
  placement.system = prepared->system_text;
  for (std::size_t k = 0; k < arm->modules.size(); ++k) {
    const auto& d = arm->modules[k].description;
    placement.modules.push_back(
        {d.id, "Joint" + std::to_string(k + 1), distributed::text_digest(modules::module_xml(d))});
  }
  if (!(*placements)->publish(placement)) {
    std::cerr << "jb assemble: the placement was not sent\n";
    return 1;
  }
  std::printf("jb assemble: placed %zu modules (%s, %s); the body and the planner run here\n",
              arm->modules.size(), urdf.string().c_str(), system.string().c_str());
  std::fflush(stdout);
  const int code = run_devices(a, system, placement.partition, {"Task", "Sim"});
  (*placements)->withdraw();
  return code;
}

}  // namespace

void add_assemble_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<AssembleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "assemble",
      "form the arm from the joint modules that announce themselves (jb module run), and run "
      "the line-tracking task on it");
  cmd->add_option("--robot", args->robot_name, "the arm's name (its modules' --robot)")->required();
  cmd->add_option("--modules", args->expect,
                  "wait until this many modules announced themselves (default: until no new "
                  "one for --quiet)");
  cmd->add_option("--wait", args->wait, "how long to wait for the modules")->capture_default_str();
  cmd->add_option("--quiet", args->quiet,
                  "without --modules: the announcements are complete once none came for this long")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "the folder of the joined URDF and the controller system")
      ->capture_default_str();
  cmd->add_option("--watchdog", args->watchdog,
                  "a lockstep cycle whose torques take longer is a fault (as jb run's)")
      ->capture_default_str();
  cmd->add_option("--hold", args->hold, "how long the arm is held after a fault")
      ->capture_default_str();
  cmd->add_option("--domain", args->domain, "DDS domain id (default $JB_DDS_DOMAIN or 0)");
  cmd->add_option("--interface", args->interfaces,
                  "network address DDS may use (repeatable; default: loopback only)");
  cmd->add_option("--peer", args->peers,
                  "with --interface: a host to discover by unicast (repeatable)");
  add_line_options(cmd, *args);
  cmd->callback([args, &exit_code] { exit_code = run_assemble(*args); });
}

}  // namespace jb::cli
