// Random serial chains and random states for property tests against reference solvers.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "jointblocks/robot/chain.hpp"

namespace jb::test {

enum class FrameKind { Dh, Urdf };

inline LinkInertial random_inertial(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::uniform_real_distribution<double> m(0.2, 5.0);
  std::uniform_real_distribution<double> box(0.02, 0.4);
  LinkInertial l;
  l.mass = m(rng);
  l.com = Vec3(u(rng), u(rng), u(rng));
  // A solid box of random size, turned by a random rotation: always a physical inertia.
  const double a = box(rng), b = box(rng), c = box(rng);
  const Vec3 d(l.mass / 12 * (b * b + c * c), l.mass / 12 * (a * a + c * c),
               l.mass / 12 * (a * a + b * b));
  const Mat3 R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  l.inertia = R * d.asDiagonal() * R.transpose();
  return l;
}

/// A random chain of n joints; each joint prismatic with probability p_prismatic.
inline Chain random_chain(int n, FrameKind kind, std::mt19937& rng, double p_prismatic = 0.25) {
  std::uniform_real_distribution<double> ang(-3.14159, 3.14159);
  std::uniform_real_distribution<double> len(-0.5, 0.5);
  std::bernoulli_distribution prismatic(p_prismatic);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Chain c;
  c.name = "random";
  for (int i = 0; i < n; ++i) {
    const JointType t = prismatic(rng) ? JointType::Prismatic : JointType::Revolute;
    if (kind == FrameKind::Dh) {
      c.joints.push_back(joint_from_dh(t, DhParameters{ang(rng), len(rng), len(rng), ang(rng)},
                                       random_inertial(rng)));
    } else {
      Pose origin;
      origin.R = rpy_to_matrix(ang(rng), ang(rng), ang(rng));
      origin.p = Vec3(len(rng), len(rng), len(rng));
      Vec3 axis(u(rng), u(rng), u(rng));
      if (axis.norm() < 0.1) axis = Vec3::UnitZ();
      c.joints.push_back(joint_from_origin_axis(t, origin, axis, random_inertial(rng)));
    }
    c.joint_names.push_back("j" + std::to_string(i + 1));
  }
  return c;
}

inline std::vector<double> random_vector(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (auto& x : v) x = u(rng);
  return v;
}

inline Twist random_twist(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Twist t;
  for (int i = 0; i < 6; ++i) t(i) = u(rng);
  return t;
}

inline std::string examples(const std::string& rel) {
  return std::string(JB_EXAMPLES_DIR) + "/" + rel;
}

}  // namespace jb::test
