// The demo's pictures, rendered with gnuplot into the output directory: the path with and
// without the orthogonal error (the paper's Fig. 3), the damping over the workspace (Fig. 5 b),
// the joint rates with the damped spans shaded (Fig. 6) and the tracking error over time.
#pragma once

#include <filesystem>
#include <string>

#include "jointblocks/scenario/tracking_run.hpp"

namespace jb::cli {

/// Writes the data and the gnuplot script (plots.gp) and runs gnuplot, without a shell: true
/// when the figures are written, false (with a warning) when gnuplot is not installed, an error
/// when a file cannot be written or gnuplot fails. `plain` is the nu = 0 run (may be null).
Result<bool> render_plots(const std::filesystem::path& dir, const scenario::TrackingRecord& run,
                          const scenario::TrackingRecord* plain, const Chain& chain,
                          const scenario::TrackingTask& task);

}  // namespace jb::cli
