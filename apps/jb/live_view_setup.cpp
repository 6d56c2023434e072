#include "live_view_setup.hpp"

#include <charconv>

#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/runtime/data_type.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::cli {

namespace fs = std::filesystem;

Result<int> parse_view_port(const std::string& text) {
  int port = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), port);
  if (ec != std::errc() || end != text.data() + text.size() || port < 0 || port > 65535)
    return Error{"--view '" + text + "' is not a port (0..65535; 0: any free one)"};
  return port;
}

namespace {
/// A STRING parameter's text, as the runtime reads the literal ('robots/scara.urdf', $ escapes).
std::string string_value(const std::string& literal) {
  std::string error;
  const rt::Value v = rt::Value::parse(*rt::find_builtin_type("STRING"), literal, error);
  return error.empty() ? v.as<std::string>() : literal;
}
}  // namespace

Result<SimulatedArmModel> simulated_arm_of(const rt::NetworkSpec& network,
                                           const fs::path& system_file) {
  const rt::BlockSpec* sim = nullptr;
  for (const auto& b : network.blocks) {
    if (b.type != "SIM_CONTROL") continue;
    if (sim)
      return Error{system_file.string() + ": --view: two SIM_CONTROLs (" + sim->name + ", " +
                   b.name + "): the live view draws one simulated arm"};
    sim = &b;
  }
  if (!sim)
    return Error{system_file.string() +
                 ": --view: no SIM_CONTROL: the live view draws the arm a SIM_CONTROL simulates, "
                 "and this system has none"};
  SimulatedArmModel m;
  for (const auto& p : sim->parameters) {
    if (p.port == "MODEL") m.model = string_value(p.value);
    if (p.port == "BASE") m.base = string_value(p.value);
    if (p.port == "TIP") m.tip = string_value(p.value);
  }
  if (m.model.empty())
    return Error{system_file.string() + ": --view: SIM_CONTROL " + sim->name +
                 " has no MODEL parameter: the live view has no arm to draw"};
  if (m.model.is_relative()) m.model = fs::absolute(system_file).parent_path() / m.model;
  return m;
}

std::string outcome_words(int exit_code) {
  switch (exit_code) {
    case kExitOk:
      return "the run ended: every device ended on purpose";
    case kExitTestsFailed:
      return "the run ended: a test failed";
    case kExitPeersMissing:
      return "the run did not start: a device's peers did not all come";
    case kExitStartFailed:
      return "the run failed: a device did not start or failed";
    case kExitPeerFailed:
      return "the run failed: a device failed during it (the arm was held)";
    default:
      return "the run ended with exit code " + std::to_string(exit_code);
  }
}

}  // namespace jb::cli
