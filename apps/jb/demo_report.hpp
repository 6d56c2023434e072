// What `jb demo` reports of a run: trace.csv (one row per cycle), summary.json (every figure;
// what a run did not record is null) and the console's summary lines.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "jointblocks/scenario/tracking_run.hpp"

namespace jb::cli {

/// One row per cycle: q, rates, desired rates, torques, flange and waypoint, damping.
Result<bool> write_trace(const scenario::TrackingRecord& r, const std::filesystem::path& file);
/// summary.json of the run `r` (and of its nu = 0 comparison `plain`, if any).
nlohmann::ordered_json demo_summary(const std::string& robot, const scenario::TrackingTask& task,
                                    const scenario::ControllerSystemOptions& c,
                                    const scenario::TrackingRecord& r,
                                    const scenario::TrackingRecord* plain);
/// The console's lines of the same figures.
void print_demo_summary(const scenario::ControllerSystemOptions& c,
                        const scenario::TrackingRecord& r, const scenario::TrackingRecord* plain);

}  // namespace jb::cli
