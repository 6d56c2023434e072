// The two control laws around the distributed algorithms: the Cartesian reference of ErrorVal
// (the paper's eq. (8) with the orthogonal-error extension of eq. (10)) and the joint-space
// computed-torque law of the Dynamics block. Pure functions; nothing allocates.
#pragma once

#include "jointblocks/robot/cartesian_path.hpp"
#include "jointblocks/robot/chain.hpp"

#include <algorithm>

namespace jb {

struct TrackingGains {
  double psi = 50.0;  ///< 1/s: weight of the pose error in the reference twist (eq. 8)
  double nu = 0.0;    ///< 1/s: extra weight of the error orthogonal to the line (eq. 10)
  /// m/s: the error term psi e + nu e_perp is saturated to this norm (position part) so that
  /// an unreachable waypoint cannot command an unbounded twist. <= 0: no limit.
  double max_correction_speed = 0.5;
};

struct TrackingReference {
  Twist xref = Twist::Zero();            ///< the reference twist for the inverse kinematics, in F_0
  Twist error = Twist::Zero();           ///< [p_des - p; rotation vector of R_des R^T]
  Vec3 orthogonal_error = Vec3::Zero();  ///< the part of the position error across the line
  bool saturated = false;                ///< the correction was limited by max_correction_speed
};

/// xref = xdot_des + psi e + nu e_perp (position part of the correction saturated).
TrackingReference tracking_reference(const Pose& actual, const Waypoint& waypoint,
                                     const TrackingGains& gains);

/// The distance of a point from the line of a waypoint (its deviation from the path).
double distance_from_line(const Vec3& point, const Waypoint& waypoint);

/// Computed-torque law of one joint: the acceleration the RNE turns into a torque.
/// qdd = (qd_des - qd_des_prev) / dt + kd (qd_des - qd): the feed-forward of the desired rate's
/// change plus feedback on the measured rate. kd = 1/dt makes a rate error vanish in one step.
inline double commanded_acceleration(double qd_des, double qd_des_prev, double qd, double dt,
                                     double kd) {
  return (qd_des - qd_des_prev) / dt + kd * (qd_des - qd);
}

}  // namespace jb

namespace jb {

/// A desired joint rate made safe for the joint: clamped to the rate limit, and near a position
/// limit to the rate that would reach the limit in `horizon` seconds (zero at the limit, and
/// only outward motion is restricted), so that the joint brakes before it gets there.
struct LimitedRate {
  double rate = 0.0;
  bool limited = false;
};
inline LimitedRate limit_joint_rate(double qd_des, double q, const JointLimits& limits,
                                    double horizon = 0.02) {
  LimitedRate r{qd_des, false};
  const double up = std::min(limits.velocity, std::max(0.0, limits.upper - q) / horizon);
  const double down = std::max(-limits.velocity, std::min(0.0, limits.lower - q) / horizon);
  if (r.rate > up) r = {up, true};
  if (r.rate < down) r = {down, true};
  return r;
}

}  // namespace jb
