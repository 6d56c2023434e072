// The frames a page replays: every body's pose at each kept row of the trace (the robot core's
// frame_poses), and the trace's own columns at those rows, as little-endian float32.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"
#include "trace_table.hpp"

namespace jb::view {

struct FrameData {
  std::vector<std::size_t> rows;  ///< the trace rows kept, in order (the last always)
  /// The trace's columns the page shows, in the trace's order: t, q, qd and tau of each joint,
  /// the flange's x y z and the desired ones, the deviation, damped.
  std::vector<std::size_t> columns;
  std::size_t stride = 1;
  /// rows.size() x bodies x 7 (x y z, then the quaternion x y z w), then rows.size() x
  /// columns.size().
  std::vector<float> values;
};

/// One frame every `stride` rows, stride the smallest that keeps at most `frame_rate` frames a
/// second of the trace's time and `max_bytes` of values; an error names the column of q that the
/// trace lacks for the chain, or a q that is not finite.
Result<FrameData> frame_data(const Chain& chain, const TraceTable& trace, double frame_rate,
                             std::size_t max_bytes);

}  // namespace jb::view
