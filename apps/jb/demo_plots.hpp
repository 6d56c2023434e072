// The demo's pictures, rendered with gnuplot into the output directory: the path with and
// without the orthogonal error (the paper's Fig. 3), the damping over the workspace (Fig. 5 b),
// the joint rates with the damped spans shaded (Fig. 6) and the tracking error over time.
#pragma once

#include <filesystem>
#include <string>

#include "jointblocks/blocks/tracking_run.hpp"

namespace jb::cli {

/// Writes the data and gnuplot scripts and runs gnuplot; returns an empty string or what failed.
/// `plain` is the nu = 0 run (may be null).
std::string render_plots(const std::filesystem::path& dir, const blocks::TrackingRecord& run,
                         const blocks::TrackingRecord* plain, const Chain& chain,
                         const blocks::TrackingTask& task);

}  // namespace jb::cli
