// What `jb deploy --view` and `jb demo --distributed --view` share: the port given, the arm a
// system simulates (its SIM_CONTROL's MODEL, BASE and TIP), and a run's outcome in words.
#pragma once

#include <filesystem>
#include <string>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/network.hpp"

namespace jb::cli {

/// "8080" -> 8080 (0..65535; 0: any free port); an error says what --view takes.
Result<int> parse_view_port(const std::string& text);

struct SimulatedArmModel {
  std::filesystem::path model;
  std::string base, tip;
};

/// The arm `network` simulates: its one SIM_CONTROL's MODEL (relative to `system_file`'s
/// folder), BASE and TIP. A network with none, or with more than one, is refused: the live
/// view draws one simulated arm.
Result<SimulatedArmModel> simulated_arm_of(const rt::NetworkSpec& network,
                                           const std::filesystem::path& system_file);

/// An exit code (common/exit_codes.hpp) as the live view's end says it.
std::string outcome_words(int exit_code);

}  // namespace jb::cli
