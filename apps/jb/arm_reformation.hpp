// `jb assemble`'s run: the arm formed from the modules present, its body and planner run here,
// and the arm re-formed while it runs whenever a module comes, goes or is swapped: held, formed
// again from the modules now present, placed (the modules that stay keep their processes), and
// tracking resumed on a line of the same direction and length from where the flange was held
// (docs/modules.md, "Reconfiguration").
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "jointblocks/distributed/module_announcement.hpp"
#include "task_options.hpp"

namespace jb::cli {

/// What the simulated arm did, generation by generation (`jb demo scara --modules` records
/// it): each generation's rows are preallocated, and written on SIM_CONTROL's thread.
struct ArmTrace {
  struct Generation {
    std::uint64_t generation = 0;
    std::vector<std::string> modules;  ///< base to tool
    int dof = 0;
    double dt = 0.0;  ///< the control period (s)
    double t0 = 0.0;  ///< the arm's time at its first cycle (the generations before, summed)
    std::vector<double> rows;  ///< per cycle begun: q, qd and the last step's torques (3 dof)
    std::atomic<std::size_t> written{0};  ///< rows written
  };
  std::deque<Generation> generations;
  /// How many generations have begun (after each is added: a reader on another thread may
  /// then read generations[0..begun) while no change is under way).
  std::atomic<int> begun{0};
};

struct AssembleArgs : TaskArgs {
  std::string robot_name;
  int expect = 0;            ///< --modules: wait for this many (0: until the announcements rest)
  std::string wait = "10s";  ///< how long to wait for them
  std::string quiet = "1s";  ///< without --modules: no new announcement for this long
  std::string out = "out/assemble";
  std::string watchdog =
      "15ms";                 ///< the simulator's: a lockstep cycle that takes longer is a fault
  std::string hold = "1s";    ///< as jb run's (a held arm stays held here until it re-forms)
  std::string regap = "10s";  ///< how long a held arm waits for a module to close its gap
  int domain = -1;
  std::vector<std::string> interfaces, peers;
  ArmTrace* trace = nullptr;  ///< where the arm's states go, if anywhere (not an option)
};

/// Forms the arm of `announced`, runs it and re-forms it as its modules change, until its line
/// is done (or a gap stays open past --regap, or a signal); the exit code.
int run_arm(const AssembleArgs& a, const distributed::ModuleDirectory& directory,
            distributed::PlacementWriter& placements,
            const std::vector<distributed::AnnouncedModule>& announced);

}  // namespace jb::cli
