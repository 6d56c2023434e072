// One generation of `jb assemble`'s arm (arm_reformation.hpp): its Task and Sim devices run by
// the device run, each on a thread of its own, under one RunControl.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include "arm_reformation.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/distributed/device_run.hpp"

namespace jb::cli {

/// One generation's Task and Sim devices, each on a thread of its own, under one RunControl.
class GenerationRun {
 public:
  /// Starts both devices of `system` (placed in `partition`), the arm's states into `trace`'s
  /// rows if there is one.
  GenerationRun(const AssembleArgs& a, const std::filesystem::path& system,
                const std::string& partition, ArmTrace::Generation* trace);
  ~GenerationRun() { end(); }
  GenerationRun(const GenerationRun&) = delete;
  GenerationRun& operator=(const GenerationRun&) = delete;

  distributed::RunControl control;
  /// Both devices have ended on their own (the line done, a start that failed).
  bool ended() const { return ended_.load() == 2; }
  /// Ends both now (after the hold, if one was asked for) and waits for them.
  void end() {
    control.end.store(true);
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }
  int worst_code() const { return std::max(codes_[0], codes_[1]); }
  /// The simulated arm's state at the end, by joint (absent: the Sim never made one).
  std::optional<distributed::DeviceOutcome::Drive> arm() const {
    if (outcomes_[1].drives.empty()) return std::nullopt;
    return outcomes_[1].drives.front();
  }

 private:
  std::thread threads_[2];
  int codes_[2] = {kExitOk, kExitOk};
  distributed::DeviceOutcome outcomes_[2];
  std::atomic<int> ended_{0};
};

}  // namespace jb::cli
