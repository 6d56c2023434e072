// Cartesian straight-line paths with a smooth time law: the waypoints the PathPlanner block
// hands to ErrorVal, one per control cycle. A path is a list of segments, each a straight line
// in position with the orientation interpolated along the geodesic of SO(3), both following the
// same scalar time law s(t) in [0, 1] with zero rate and acceleration at both ends.
#pragma once

#include <span>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/spatial.hpp"

namespace jb {

/// The scalar time law of a segment.
enum class TimeLaw : std::uint8_t {
  Quintic,  ///< s = 10 u^3 - 15 u^4 + 6 u^5: rest to rest, zero acceleration at the ends
  Cosine,   ///< s = (1 - cos(pi u)) / 2: rest to rest, finite jerk at the ends
  Linear,   ///< s = u: constant speed (a start or stop with a velocity step)
};

/// s(u), ds/du and d2s/du2 for u in [0, 1] (clamped outside).
struct TimeLawValue {
  double s = 0.0;
  double ds = 0.0;
  double dds = 0.0;
};
TimeLawValue evaluate_time_law(TimeLaw law, double u);

struct PathSegment {
  Pose from;
  Pose to;
  double duration = 1.0;  ///< seconds
  TimeLaw law = TimeLaw::Quintic;
};

/// One sample of a path: where the flange should be, how it should move, and the line it is on
/// (for the orthogonal error of the paper's eq. (10)).
struct Waypoint {
  Pose pose;
  Twist twist = Twist::Zero();  ///< [v; w] of the flange point, in F_0
  Vec3 line_origin = Vec3::Zero();
  Vec3 line_direction = Vec3::Zero();  ///< unit; zero for a segment that does not translate
  int segment = 0;
  bool finished = false;  ///< past the end of the last segment (holding the final pose)
};

class CartesianPath {
 public:
  /// Checks the segments (positive finite durations, finite poses, proper rotations,
  /// consecutive segments meeting): errors name the segment.
  static Result<CartesianPath> create(std::vector<PathSegment> segments);
  static Result<CartesianPath> line(const Pose& from, const Pose& to, double duration,
                                    TimeLaw law = TimeLaw::Quintic);

  double duration() const { return total_; }
  std::span<const PathSegment> segments() const { return segments_; }
  /// The waypoint at time t (before 0: the start at rest; after the end: the end at rest).
  /// Allocation-free.
  Waypoint at(double t) const;
  /// Makes every segment hold orientation R (positions and timing unchanged), in place and
  /// without allocating: the path then equals create() of the same segments with R. False (and
  /// nothing changed) if R is not a rotation matrix.
  bool hold_orientation(const Mat3& R);

 private:
  std::vector<PathSegment> segments_;
  std::vector<double> starts_;
  std::vector<Vec3> rotation_vectors_;  ///< log(R_from^T R_to) per segment, in F_from
  double total_ = 0.0;
};

}  // namespace jb
