// The 3D view of a run (`jb view RUN_DIR`, `jb demo --view`): one self-contained HTML page that
// replays the run's trace.csv on its robot model. Every body's pose is computed here, with the
// robot core's own kinematics, and embedded (binary, decimated for display), so the page does no
// kinematics; the page's script (three.js and the viewer, bundled from view/web by esbuild) is
// embedded too: the page needs no network and no server (docs/view.md).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::view {

struct ViewOptions {
  std::filesystem::path run_dir;  ///< holds trace.csv and summary.json (jb demo's --out)
  /// The robot the page draws; empty: the model summary.json names (sim_model), looked for in
  /// run_dir first (jb demo copies it there), then where summary.json says it was.
  std::filesystem::path model;
  std::string base_link, tip_link;  ///< where the chain runs in the model (default: the whole)
  std::filesystem::path page;       ///< empty: run_dir/view.html
  double frame_rate = 60.0;  ///< the most frames per second of the run's time kept for display
  /// The most bytes of frame data the page embeds (before base64); a longer run is decimated
  /// further to fit.
  std::size_t max_frame_bytes = std::size_t{48} << 20;
};

struct ViewReport {
  std::filesystem::path page;
  std::filesystem::path model;
  std::string base_link, tip_link;  ///< where the chain runs in the model (default: the whole)
  std::size_t trace_rows = 0;
  std::size_t frames = 0;  ///< kept for display
  std::size_t stride = 0;  ///< one frame every this many trace rows (the last row always kept)
  std::size_t bodies = 0;  ///< the base and one per joint
  std::size_t page_bytes = 0;
  std::vector<std::string> notes;  ///< what the page draws otherwise than the model says
};

/// Writes the page; an error names the file, line and column or field that is wrong, and no
/// page is left behind.
Result<ViewReport> write_view(const ViewOptions& options);

/// Where the page's script is (the build's bundle, or the installed one); an error says how to
/// build it.
Result<std::filesystem::path> viewer_bundle();

}  // namespace jb::view
