#include "module_run_command.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_support.hpp"
#include "device_run.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/distributed/module_announcement.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct ModuleRunArgs {
  std::string file;
  std::string robot;
  int domain = -1;
  std::vector<std::string> interfaces, peers;
  std::string wait = "0";  ///< how long to wait to be placed (0: until stopped)
  std::string out;         ///< where the placed system is written (default: a folder of its own)
};

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

/// A folder of this process's own for the placed system, removed when the module ends.
struct OwnFolder {
  fs::path path;
  bool owned = false;
  explicit OwnFolder(const std::string& given) {
    if (!given.empty()) {
      path = given;
    } else {
      path = fs::temp_directory_path() / ("jb_module_" + std::to_string(::getpid()));
      owned = true;
    }
    std::error_code ec;
    fs::create_directories(path, ec);
  }
  ~OwnFolder() {
    std::error_code ec;
    if (owned) fs::remove_all(path, ec);
  }
};

int run_module(const ModuleRunArgs& a) {
  auto m = modules::load_module(a.file);
  if (!m) {
    std::cerr << "jb module run: " << m.error().message << "\n";
    return kExitBadInput;
  }
  const auto wait = parse_duration(a.wait);
  if (!wait) {
    std::cerr << "jb module run: --wait '" << a.wait << "' is not a duration (e.g. 30s)\n";
    return kExitBadInput;
  }
  auto participant = distributed::robot_participant(a.robot, a.domain, a.interfaces, a.peers);
  if (!participant) {
    std::cerr << "jb module run: " << participant.error().message << "\n";
    return 1;
  }
  auto placements = distributed::PlacementReader::create(**participant, a.robot);
  auto announcer = distributed::ModuleAnnouncer::create(**participant, a.robot, *m);
  if (!placements || !announcer) {
    std::cerr << "jb module run: "
              << (!placements ? placements.error().message : announcer.error().message) << "\n";
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::printf("jb module run: module '%s' (%s) announced on robot '%s'; waiting to be placed\n",
              m->id.c_str(), a.file.c_str(), a.robot.c_str());
  std::fflush(stdout);
  const auto until = std::chrono::steady_clock::now() + *wait;
  std::optional<distributed::Placement> placed;
  while (!g_stop.load() && (*wait == 0ns || std::chrono::steady_clock::now() < until)) {
    auto p = (*placements)->wait_newer(placed ? placed->generation : 0, 100ms);
    if (!p) continue;
    placed = p;
    if (!p->slot_of(m->id)) {
      std::printf("jb module run: '%s' is not in the arm placed (generation %llu)\n", m->id.c_str(),
                  static_cast<unsigned long long>(p->generation));
      continue;
    }
    break;
  }
  if (!placed || !placed->slot_of(m->id)) {
    std::printf("jb module run: module '%s' was not placed\n", m->id.c_str());
    return g_stop.load() ? kExitOk : kExitPeersMissing;
  }
  const distributed::Placement::Slot& slot = *placed->slot_of(m->id);
  if (slot.digest != distributed::text_digest((*announcer)->text())) {
    std::cerr << "jb module run: module '" << m->id
              << "' is placed with a description that is not its own (digest " << slot.digest
              << ", its own " << distributed::text_digest((*announcer)->text())
              << "): it does not run\n";
    (*announcer)->set_state(distributed::ModuleState::Ended);
    return kExitBadInput;
  }
  (*announcer)->set_state(distributed::ModuleState::Placed);
  const OwnFolder folder(a.out);
  const fs::path system = folder.path / "controller.sys";
  if (auto w = write_file(system, placed->system); !w) {
    std::cerr << "jb module run: " << w.error().message << "\n";
    return 1;
  }
  std::printf("jb module run: module '%s' placed as %s (generation %llu)\n", m->id.c_str(),
              slot.device.c_str(), static_cast<unsigned long long>(placed->generation));
  std::fflush(stdout);
  RunArgs run;
  run.file = system.string();
  run.device = slot.device;
  run.domain = a.domain;  // as the announcements: -1 is $JB_DDS_DOMAIN or 0
  run.partition = placed->partition;
  run.interfaces = a.interfaces;
  run.peers = a.peers;
  // The process runs one device's blocks, none of them the drive's: no joint-state feed.
  run.joint_states_every = 0;
  (*announcer)->set_state(distributed::ModuleState::Running);
  distributed::DeviceOutcome outcome;
  const int code = run_device(run, outcome);
  (*announcer)->set_state(distributed::ModuleState::Ended);
  return code;
}

}  // namespace

void add_module_run_command(CLI::App* module, int& exit_code) {
  auto args = std::make_shared<ModuleRunArgs>();
  CLI::App* cmd = module->add_subcommand(
      "run", "run a joint module from its own file: announce it, wait to be placed, run its part");
  cmd->add_option("file", args->file, "the module's description (.module)")->required();
  cmd->add_option("--robot", args->robot, "the arm it belongs to (its assembler's --robot)")
      ->required();
  cmd->add_option("--domain", args->domain, "DDS domain id (default $JB_DDS_DOMAIN or 0)");
  cmd->add_option("--interface", args->interfaces,
                  "network address DDS may use (repeatable; default: loopback only)");
  cmd->add_option("--peer", args->peers,
                  "with --interface: a host to discover by unicast (repeatable)");
  cmd->add_option("--wait", args->wait, "how long to wait to be placed (0: until stopped)")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "the folder the placed controller is written to (default: one of its own, "
                  "removed at the end)");
  cmd->callback([args, &exit_code] { exit_code = run_module(*args); });
}

}  // namespace jb::cli
