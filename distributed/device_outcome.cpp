#include "jointblocks/distributed/device_outcome.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace jb::distributed {

Result<bool> write_outcome(const DeviceOutcome& o, const std::filesystem::path& file) {
  nlohmann::ordered_json j;
  j["device"] = o.device;
  j["exit_code"] = o.exit_code;
  if (o.links)
    j["links"] = {{"sent", o.links->sent},
                  {"received", o.links->received},
                  {"refused", o.links->refused},
                  {"lost", o.links->lost},
                  {"past_cycle", o.links->past_cycle}};
  else
    j["links"] = nullptr;
  j["drive_messages"] = o.drive_messages ? nlohmann::ordered_json(*o.drive_messages) : nullptr;
  j["start_failures"] = nlohmann::ordered_json::array();
  for (const auto& f : o.start_failures)
    j["start_failures"].push_back({{"block", f.block}, {"reason", f.reason}});
  j["failure"] = o.failure.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.failure);
  j["drives"] = nlohmann::ordered_json::array();
  for (const auto& d : o.drives)
    j["drives"].push_back(
        {{"name", d.name},
         {"steps", d.steps},
         {"q", d.q},
         {"qd", d.qd},
         {"first_cycle_ns", d.first_cycle_ns ? nlohmann::ordered_json(*d.first_cycle_ns)
                                             : nlohmann::ordered_json()}});
  std::ofstream out(file);
  out << j.dump(2) << '\n';
  if (!out) return Error{file.string() + ": cannot write the device's outcome"};
  return true;
}

Result<DeviceOutcome> read_outcome(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Error{file.string() + ": no outcome (the device ended before it wrote one)"};
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Error{file.string() + ": not a device's outcome"};
  try {
    DeviceOutcome o;
    o.device = j.at("device").get<std::string>();
    o.exit_code = j.at("exit_code").get<int>();
    if (const auto& l = j.at("links"); !l.is_null())
      o.links = DeviceOutcome::Links{
          l.at("sent").get<std::uint64_t>(), l.at("received").get<std::uint64_t>(),
          l.at("refused").get<std::uint64_t>(), l.at("lost").get<std::uint64_t>(),
          l.at("past_cycle").get<std::uint64_t>()};
    if (const auto& m = j.at("drive_messages"); !m.is_null())
      o.drive_messages = m.get<std::uint64_t>();
    for (const auto& f : j.at("start_failures"))
      o.start_failures.push_back(
          {f.at("block").get<std::string>(), f.at("reason").get<std::string>()});
    if (const auto& f = j.at("failure"); !f.is_null()) o.failure = f.get<std::string>();
    for (const auto& d : j.at("drives")) {
      DeviceOutcome::Drive drive{d.at("name").get<std::string>(), d.at("steps").get<long>(),
                                 d.at("q").get<std::vector<double>>(),
                                 d.at("qd").get<std::vector<double>>(), std::nullopt};
      if (const auto& f = d.at("first_cycle_ns"); !f.is_null())
        drive.first_cycle_ns = f.get<std::int64_t>();
      o.drives.push_back(std::move(drive));
    }
    return o;
  } catch (const nlohmann::json::exception& e) {
    return Error{file.string() + ": not a device's outcome: " + e.what()};
  }
}

}  // namespace jb::distributed
