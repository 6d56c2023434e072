#include "jointblocks/robot/cartesian_path.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace jb {

TimeLawValue evaluate_time_law(TimeLaw law, double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  switch (law) {
    case TimeLaw::Quintic: {
      const double u2 = u * u;
      const double u3 = u2 * u;
      return {u3 * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2),
              60.0 * u * (1.0 - 3.0 * u + 2.0 * u2)};
    }
    case TimeLaw::Cosine: {
      const double pi = std::numbers::pi;
      return {0.5 - 0.5 * std::cos(pi * u), 0.5 * pi * std::sin(pi * u),
              0.5 * pi * pi * std::cos(pi * u)};
    }
    case TimeLaw::Linear:
      return {u, 1.0, 0.0};
  }
  return {u, 1.0, 0.0};
}

namespace {

bool finite_pose(const Pose& p) {
  return p.R.allFinite() && p.p.allFinite();
}

bool proper_rotation(const Mat3& R) {
  return (R.transpose() * R - Mat3::Identity()).norm() < 1e-6 &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

}  // namespace

Result<CartesianPath> CartesianPath::create(std::vector<PathSegment> segments) {
  if (segments.empty()) return Error{"a path needs at least one segment"};
  CartesianPath path;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const PathSegment& s = segments[i];
    const std::string where = "path segment " + std::to_string(i + 1) + ": ";
    if (!(std::isfinite(s.duration) && s.duration > 0.0)) {
      return Error{where + "duration must be positive and finite, not " +
                   std::to_string(s.duration)};
    }
    if (!finite_pose(s.from) || !finite_pose(s.to)) return Error{where + "a pose is not finite"};
    if (!proper_rotation(s.from.R) || !proper_rotation(s.to.R)) {
      return Error{where + "an orientation is not a rotation matrix"};
    }
    if (i > 0 && ((segments[i - 1].to.p - s.from.p).norm() > 1e-9 ||
                  (segments[i - 1].to.R - s.from.R).norm() > 1e-9)) {
      return Error{where + "does not start where segment " + std::to_string(i) + " ends"};
    }
    path.starts_.push_back(path.total_);
    path.total_ += s.duration;
    path.rotation_vectors_.push_back(rotation_log(s.from.R.transpose() * s.to.R));
  }
  path.segments_ = std::move(segments);
  return path;
}

bool CartesianPath::hold_orientation(const Mat3& R) {
  if (!proper_rotation(R)) return false;
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    segments_[k].from.R = segments_[k].to.R = R;
    rotation_vectors_[k] = rotation_log(R.transpose() * R);  // as create() computes it
  }
  return true;
}

Result<CartesianPath> CartesianPath::line(const Pose& from, const Pose& to, double duration,
                                          TimeLaw law) {
  return create({PathSegment{from, to, duration, law}});
}

Waypoint CartesianPath::at(double t) const {
  // The segment holding t (the last one after the end).
  std::size_t k = 0;
  while (k + 1 < segments_.size() && t >= starts_[k + 1]) ++k;
  const PathSegment& seg = segments_[k];
  const double u = (t - starts_[k]) / seg.duration;
  const TimeLawValue law = evaluate_time_law(seg.law, u);
  const double sdot = law.ds / seg.duration;

  Waypoint w;
  w.segment = static_cast<int>(k);
  w.finished = t >= total_;
  const Vec3 delta = seg.to.p - seg.from.p;
  w.pose.p = seg.from.p + law.s * delta;
  const Vec3& rv = rotation_vectors_[k];
  const double angle = rv.norm();
  w.pose.R =
      angle > 0.0 ? Mat3(seg.from.R * Eigen::AngleAxisd(law.s * angle, rv / angle)) : seg.from.R;
  w.twist.head<3>() = sdot * delta;
  w.twist.tail<3>() = sdot * (seg.from.R * rv);
  w.line_origin = seg.from.p;
  const double length = delta.norm();
  if (length > 0.0) w.line_direction = delta / length;
  return w;
}

}  // namespace jb
