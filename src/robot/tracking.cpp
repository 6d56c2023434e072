#include "jointblocks/robot/tracking.hpp"

#include "jointblocks/robot/kinematics_steps.hpp"

namespace jb {

namespace {

/// The part of a position error across the line (zero along its direction).
Vec3 across_line(const Vec3& e, const Vec3& direction) {
  return e - direction * direction.dot(e);
}

}  // namespace

TrackingReference tracking_reference(const Pose& actual, const Waypoint& waypoint,
                                     const TrackingGains& gains) {
  TrackingReference r;
  r.error = pose_error(actual, waypoint.pose);
  // The deviation from the line itself (not from the moving waypoint): the point's offset from
  // the line, pointing back towards it.
  const Vec3 offset = actual.p - waypoint.line_origin;
  r.orthogonal_error = -across_line(offset, waypoint.line_direction);
  Twist correction = gains.psi * r.error;
  correction.head<3>() += gains.nu * r.orthogonal_error;
  if (gains.max_correction_speed > 0.0) {
    const double speed = correction.head<3>().norm();
    if (speed > gains.max_correction_speed) {
      correction.head<3>() *= gains.max_correction_speed / speed;
      r.saturated = true;
    }
  }
  r.xref = waypoint.twist + correction;
  return r;
}

double distance_from_line(const Vec3& point, const Waypoint& waypoint) {
  return across_line(point - waypoint.line_origin, waypoint.line_direction).norm();
}

}  // namespace jb
