#include "assemble_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "arm_reformation.hpp"
#include "cli_support.hpp"
#include "device_run.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/distributed/module_announcement.hpp"
#include "jointblocks/modules/arm_assembly.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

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

int run_assemble(AssembleArgs a) {
  const auto wait = parse_duration(a.wait);
  const auto quiet = parse_duration(a.quiet);
  const auto regap = parse_duration(a.regap);
  if (!wait || !quiet || !regap) {
    std::cerr << "jb assemble: --wait, --quiet and --regap take a duration (e.g. 10s, 500ms)\n";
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
  return run_arm(a, **directory, **placements, announced);
}

}  // namespace

void add_assemble_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<AssembleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "assemble",
      "form the arm from the joint modules that announce themselves (jb module run), run the "
      "line-tracking task on it, and re-form it whenever a module comes, goes or is swapped");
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
  cmd->add_option("--hold", args->hold,
                  "as jb run's; here a held arm stays held until it re-forms (or --regap)")
      ->capture_default_str();
  cmd->add_option("--regap", args->regap,
                  "how long an arm held without a chain to re-form (a module gone from its "
                  "middle, a fault) waits for one before the run ends (exit code 5)")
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
