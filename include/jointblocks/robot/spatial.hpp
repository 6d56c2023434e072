// Fixed-size linear-algebra vocabulary of the robot core: poses, twists and 6x6 maps.
// Everything here lives on the stack; nothing allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace jb {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// A twist [v; w] of a point, or a Cartesian error of the same shape.
using Twist = Eigen::Matrix<double, 6, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using RowVec6 = Eigen::Matrix<double, 1, 6>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat4 = Eigen::Matrix4d;

/// A rigid transform b_T_a: maps coordinates in frame a to frame b (x_b = R x_a + p).
/// Kept as (R, p) rather than a 4x4 matrix: composing two costs 36 multiplications, not 64.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  static Pose identity() { return {}; }
  Pose operator*(const Pose& other) const { return {R * other.R, R * other.p + p}; }
  Vec3 operator*(const Vec3& x) const { return R * x + p; }
  Pose inverse() const {
    Pose inv;
    inv.R = R.transpose();
    inv.p = -(inv.R * p);
    return inv;
  }
  Mat4 matrix() const {
    Mat4 m = Mat4::Identity();
    m.topLeftCorner<3, 3>() = R;
    m.topRightCorner<3, 1>() = p;
    return m;
  }
  static Pose from_matrix(const Mat4& m) {
    return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()};
  }
};

/// Rotates both halves of a twist: [R v; R w] (the same point, another frame).
inline Twist rotate_twist(const Mat3& R, const Twist& t) {
  Twist out;
  out.head<3>().noalias() = R * t.head<3>();
  out.tail<3>().noalias() = R * t.tail<3>();
  return out;
}

/// R^T applied to both halves of a twist.
inline Twist rotate_twist_back(const Mat3& R, const Twist& t) {
  Twist out;
  out.head<3>().noalias() = R.transpose() * t.head<3>();
  out.tail<3>().noalias() = R.transpose() * t.tail<3>();
  return out;
}

/// Rb V Rb^T with Rb = diag(R, R): re-expresses a 6x6 map between twists in another frame.
inline Mat6 rotate_map(const Mat3& R, const Mat6& V) {
  Mat6 out;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      out.block<3, 3>(3 * r, 3 * c).noalias() = R * V.block<3, 3>(3 * r, 3 * c) * R.transpose();
    }
  }
  return out;
}

inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

inline Mat3 rot_x(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}
inline Mat3 rot_y(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}
inline Mat3 rot_z(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}

/// URDF's roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Mat3 rpy_to_matrix(double roll, double pitch, double yaw) {
  return rot_z(yaw) * rot_y(pitch) * rot_x(roll);
}

/// Rotation vector (axis * angle) of R, the logarithm of SO(3); stable near 0 and near pi.
Vec3 rotation_log(const Mat3& R);

}  // namespace jb
