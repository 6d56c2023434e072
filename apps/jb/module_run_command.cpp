#include "module_run_command.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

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

/// Set by SIGHUP: the module's file is read again and, if it changed and passes the checks,
/// announced anew (an arm holding the module re-forms: a swap, docs/modules.md).
std::atomic<bool> g_reread{false};
void on_reread_signal(int) {
  g_reread.store(true);
}

/// Reads the module's file again if SIGHUP asked; `m` becomes the new description when it is
/// announced. A file that fails the checks, or names another module, changes nothing.
void reread_if_asked(const ModuleRunArgs& a, modules::ModuleDescription& m,
                     distributed::ModuleAnnouncer& announcer) {
  if (!g_reread.exchange(false)) return;
  auto again = modules::load_module(a.file);
  Result<bool> done = again ? announcer.describe(*again) : Result<bool>(again.error());
  if (!done) {
    std::fprintf(stderr, "jb module run: %s; the module stays as it was announced\n",
                 done.error().message.c_str());
  } else if (modules::module_xml(*again) != modules::module_xml(m)) {
    m = std::move(*again);
    std::printf("jb module run: module '%s' announced its new description (%s)\n", m.id.c_str(),
                a.file.c_str());
  }
  std::fflush(stdout);
}

/// A folder of this process's own for the placed system, from the placement until the system
/// is loaded (the run reads it once): a module killed while it runs leaves nothing behind.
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
  /// Removes it, if it is this process's own (idempotent).
  void release() {
    std::error_code ec;
    if (owned) fs::remove_all(path, ec);
    owned = false;
  }
  ~OwnFolder() { release(); }
  OwnFolder(const OwnFolder&) = delete;
  OwnFolder& operator=(const OwnFolder&) = delete;
};

/// Runs the device `slot` of placement `p` to its end: the run ends early when another
/// placement follows this one (the arm re-formed, or the assembler went).
int run_placed(const ModuleRunArgs& a, modules::ModuleDescription& m,
               const distributed::Placement& p, const distributed::Placement::Slot& slot,
               const distributed::PlacementReader& placements,
               distributed::ModuleAnnouncer& announcer) {
  announcer.set_state(distributed::ModuleState::Placed);
  OwnFolder folder(a.out);
  const fs::path system = folder.path / "controller.sys";
  if (auto w = write_file(system, p.system); !w) {
    std::cerr << "jb module run: " << w.error().message << "\n";
    return 1;
  }
  std::printf("jb module run: module '%s' placed as %s (generation %llu)\n", m.id.c_str(),
              slot.device.c_str(), static_cast<unsigned long long>(p.generation));
  std::fflush(stdout);
  RunControl control;
  RunArgs run;
  run.file = system.string();
  run.device = slot.device;
  run.domain = a.domain;  // as the announcements: -1 is $JB_DDS_DOMAIN or 0
  run.partition = p.partition;
  run.interfaces = a.interfaces;
  run.peers = a.peers;
  // The process runs one device's blocks, none of them the drive's: no joint-state feed.
  run.joint_states_every = 0;
  run.control = &control;
  announcer.set_state(distributed::ModuleState::Running);
  std::atomic<bool> finished{false};
  std::thread watch([&] {
    bool released = false;
    while (!finished.load()) {
      reread_if_asked(a, m, announcer);
      if (!released && control.loaded.load()) {
        folder.release();
        released = true;
      }
      if (!placements.current(p) || stop_requested().load()) {
        control.end.store(true);
        return;
      }
      placements.wait_other(&p, 10ms);
    }
  });
  distributed::DeviceOutcome outcome;
  const int code = run_device_with_signals(run, outcome);
  finished.store(true);
  watch.join();
  std::printf("jb module run: module '%s': generation %llu ended (exit code %d)\n", m.id.c_str(),
              static_cast<unsigned long long>(p.generation), code);
  std::fflush(stdout);
  announcer.set_state(distributed::ModuleState::Waiting);
  return code;
}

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
  stop_on_signals();
  std::signal(SIGHUP, on_reread_signal);
  std::printf("jb module run: module '%s' (%s) announced on robot '%s'; waiting to be placed\n",
              m->id.c_str(), a.file.c_str(), a.robot.c_str());
  std::fflush(stdout);
  // Placed, run, and placed again for as long as the process lives: an arm re-formed keeps
  // its modules' processes (docs/modules.md). --wait bounds only the wait for the first.
  const auto until = std::chrono::steady_clock::now() + *wait;
  std::optional<distributed::Placement> last;
  std::optional<int> code;  ///< the last run's (none: never placed)
  while (!stop_requested().load()) {
    if (!code && *wait != 0ns && std::chrono::steady_clock::now() >= until) break;
    reread_if_asked(a, *m, **announcer);
    auto p = (*placements)->wait_other(last ? &*last : nullptr, 100ms);
    if (!p) continue;
    last = p;
    const distributed::Placement::Slot* slot = p->slot_of(m->id);
    if (!slot) {
      std::printf("jb module run: '%s' is not in the arm placed (generation %llu)\n", m->id.c_str(),
                  static_cast<unsigned long long>(p->generation));
      std::fflush(stdout);
      continue;
    }
    if (slot->digest != distributed::text_digest((*announcer)->text())) {
      std::cerr << "jb module run: module '" << m->id
                << "' is placed with a description that is not its own (digest " << slot->digest
                << ", its own " << distributed::text_digest((*announcer)->text())
                << "): it does not run, and waits for a placement of what it is\n";
      continue;
    }
    code = run_placed(a, *m, *p, *slot, **placements, **announcer);
  }
  (*announcer)->set_state(distributed::ModuleState::Ended);
  if (!code) {
    std::printf("jb module run: module '%s' was not placed\n", m->id.c_str());
    return stop_requested().load() ? kExitOk : kExitPeersMissing;
  }
  return *code;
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
  cmd->add_option("--wait", args->wait,
                  "how long to wait to be placed the first time (0: until stopped); once placed, "
                  "the module stays until stopped, placed again whenever the arm re-forms")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "the folder the placed controller is written to (default: one of its own, "
                  "removed once the run has read it)");
  cmd->callback([args, &exit_code] { exit_code = run_module(*args); });
}

}  // namespace jb::cli
