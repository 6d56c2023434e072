#include "jointblocks/robot/spatial.hpp"

namespace jb {

Vec3 rotation_log(const Mat3& R) {
  // Through the unit quaternion: atan2 keeps the angle accurate near 0 and near pi, where
  // acos((trace - 1) / 2) loses half the digits.
  const Eigen::Quaterniond q(R);
  const double n = q.vec().norm();
  if (n < 1e-300) return Vec3::Zero();
  const double w = q.w();
  const double angle = 2.0 * std::atan2(n, std::abs(w));
  const double sign = w < 0.0 ? -1.0 : 1.0;
  return (sign * angle / n) * q.vec();
}

}  // namespace jb
