#include "jointblocks/robot/task_space.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <vector>

#include "jointblocks/robot/algorithms.hpp"

namespace jb {
namespace {

constexpr double kParallel = 1e-6;  // |a x b| of unit axes taken as parallel

/// A configuration spread over the joints' ranges (the zero one is often singular: a SCARA
/// stretched out), the same every time.
std::vector<double> generic_configuration(const Chain& chain) {
  std::vector<double> q;
  for (int i = 0; i < chain.size(); ++i) {
    const JointLimits& l = chain.joints[static_cast<std::size_t>(i)].limits;
    const double span = chain.joints[static_cast<std::size_t>(i)].is_revolute() ? 3.0 : 0.2;
    const double lo = std::isfinite(l.lower) ? l.lower : -span / 2;
    const double hi = std::isfinite(l.upper) ? l.upper : span / 2;
    q.push_back(lo + (hi - lo) * (0.31 + 0.13 * (i % 3)));
  }
  return q;
}

/// The revolute joints' axes in F_0 at q (unit vectors; none for a prismatic joint).
std::vector<Vec3> revolute_axes(const Chain& chain, std::span<const double> q) {
  const auto J = jacobian(chain, q);
  std::vector<Vec3> axes;
  for (int i = 0; i < chain.size(); ++i)
    if (chain.joints[static_cast<std::size_t>(i)].is_revolute())
      axes.push_back(J.col(i).tail<3>().normalized());
  return axes;
}

bool all_parallel_to(const std::vector<Vec3>& axes, const Vec3& d) {
  for (const Vec3& a : axes)
    if (a.cross(d).norm() > kParallel) return false;
  return true;
}

/// The axis of F_n along `d` (a unit vector in F_0) at q, or -1.
int flange_axis_along(const Chain& chain, std::span<const double> q, const Vec3& d) {
  const Vec3 in_flange = forward_kinematics(chain, q).R.transpose() * d;
  for (int k = 0; k < 3; ++k)
    if (std::abs(in_flange(k)) > 1.0 - 1e-9) return k;
  return -1;
}

}  // namespace

int generic_rank(const Chain& chain) {
  const std::vector<double> q = generic_configuration(chain);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian(chain, q));
  svd.setThreshold(1e-9);
  return static_cast<int>(svd.rank());
}

Vec6 task_the_arm_can_hold(const Chain& chain) {
  const int rank = generic_rank(chain);
  if (chain.size() >= 6 && rank == 6) return pose_task();
  const std::vector<double> q = generic_configuration(chain);
  const std::vector<Vec3> axes = revolute_axes(chain, q);
  // Parallel axes are a matter of the structure: they are parallel in every configuration.
  const bool parallel =
      !axes.empty() && all_parallel_to(axes, axes.front()) &&
      all_parallel_to(revolute_axes(chain, std::vector<double>(q.size(), 0.0)), axes.front());
  if (parallel) {
    // The pose is the paper's task for a SCARA: the rotations it cannot make have zero rows
    // and zero error. With no joint to spare for the rotation about the axes (rank 3: the
    // position takes them all) the pose would make the joints fight over that rotation.
    return rank >= 4 && flange_axis_along(chain, q, axes.front()) >= 0 ? pose_task()
                                                                       : position_task();
  }
  Vec6 task = position_task();
  if (rank >= 4 && !axes.empty()) {
    const int k = flange_axis_along(chain, q, axes.back());
    if (k >= 0) task(3 + k) = 1.0;
  }
  return task;
}

Result<int> flange_axis_along_base_z(const Chain& chain) {
  const std::vector<double> q = generic_configuration(chain);
  for (const std::vector<double>& at : {q, std::vector<double>(q.size(), 0.0)}) {
    const auto J = jacobian(chain, at);
    for (int i = 0; i < chain.size(); ++i) {
      if (!chain.joints[static_cast<std::size_t>(i)].is_revolute()) continue;
      if (J.col(i).tail<3>().normalized().cross(Vec3::UnitZ()).norm() > kParallel)
        return Error{
            "a rotation about the base's z (yaw) is one about a fixed axis of the "
            "flange only where every revolute joint turns about a vertical line (a "
            "SCARA); joint '" +
            (static_cast<std::size_t>(i) < chain.joint_names.size()
                 ? chain.joint_names[static_cast<std::size_t>(i)]
                 : std::to_string(i + 1)) +
            "' does not: choose among rx, ry, rz, the flange frame's axes"};
    }
  }
  if (revolute_axes(chain, q).empty())
    return Error{"a rotation about the base's z (yaw) needs a revolute joint; this arm has none"};
  const int k = flange_axis_along(chain, q, Vec3::UnitZ());
  if (k < 0)
    return Error{
        "a rotation about the base's z (yaw): no axis of the flange frame is vertical; "
        "choose among rx, ry, rz, the flange frame's axes"};
  return k;
}

}  // namespace jb
