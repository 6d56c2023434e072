// Recursive Newton-Euler against references it does not share code with: the gradient of the
// potential energy, the power balance of the kinetic energy (computed from the links' motion),
// the Jacobian transpose, and symmetry and definiteness of the mass matrix (built from the
// recursion, so that one checks its structure, not its values). (Bullet's forward dynamics is the
// oracle in test_bullet_oracle.)
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

using test::FrameKind;
const Vec3 kGravity(0, 0, -9.81);

std::vector<double> rne(const Chain& c, const std::vector<double>& q, const std::vector<double>& qd,
                        const std::vector<double>& qdd, const Vec3& g) {
  std::vector<double> tau(c.size());
  inverse_dynamics(c, q, qd, qdd, g, tau);
  return tau;
}

Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

TEST(Dynamics, GravityTorquesAreTheGradientOfPotentialEnergy) {
  std::mt19937 rng(11);
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    for (int trial = 0; trial < 30; ++trial) {
      const int n = 1 + trial % 9;
      const Chain c = test::random_chain(n, kind, rng);
      const auto q = test::random_vector(n, rng, 2.0);
      const std::vector<double> zero(n, 0.0);
      const auto tau = rne(c, q, zero, zero, kGravity);
      for (int i = 0; i < n; ++i) {
        const double h = 1e-6;
        auto qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const double grad =
            (potential_energy(c, qp, kGravity) - potential_energy(c, qm, kGravity)) / (2 * h);
        EXPECT_NEAR(tau[i], grad, 1e-6 * std::max(1.0, std::abs(grad)))
            << "n = " << n << " i = " << i;
      }
    }
  }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(12);
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    for (int trial = 0; trial < 30; ++trial) {
      const int n = 1 + trial % 12;
      const Chain c = test::random_chain(n, kind, rng);
      const auto q = test::random_vector(n, rng, 3.0);
      const Eigen::MatrixXd M = mass_matrix(c, q);
      EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
      Eigen::LLT<Eigen::MatrixXd> llt(M);
      EXPECT_EQ(llt.info(), Eigen::Success) << "n = " << n;
    }
  }
}

/// The kinetic energy from the links' own motion: each link's centre-of-mass velocity and
/// angular velocity from the joint axes placed by forward kinematics (sum of the joints below it),
/// 1/2 m v.v + 1/2 w.(R I R^T) w. Shares nothing with the recursion (nor with mass_matrix, which
/// is built from it).
double kinetic_energy(const Chain& c, const std::vector<double>& q, const std::vector<double>& qd) {
  const int n = c.size();
  std::vector<Pose> frames(static_cast<std::size_t>(n));
  frame_poses(c, q, frames);
  double k = 0.0;
  for (int i = 0; i < n; ++i) {
    const Pose& Ti = frames[static_cast<std::size_t>(i)];
    const JointModel& ji = c.joints[static_cast<std::size_t>(i)];
    const Vec3 com = Ti.p + Ti.R * ji.link.com;
    Vec3 v = Vec3::Zero(), w = Vec3::Zero();
    for (int j = 0; j <= i; ++j) {
      const JointModel& jj = c.joints[static_cast<std::size_t>(j)];
      const Pose parent = j == 0 ? Pose{} : frames[static_cast<std::size_t>(j - 1)];
      const Vec3 z = parent.R * jj.axis();
      const Vec3 point = parent.p + parent.R * jj.axis_point();
      const double rate = qd[static_cast<std::size_t>(j)];
      if (jj.is_revolute()) {
        w += z * rate;
        v += z.cross(com - point) * rate;
      } else {
        v += z * rate;
      }
    }
    k += 0.5 * ji.link.mass * v.dot(v) + 0.5 * w.dot(Ti.R * ji.link.inertia * Ti.R.transpose() * w);
  }
  return k;
}

// d/dt K = qd^T (tau - g(q)) along any motion, with K from the links' own motion: checks every
// velocity and acceleration term of the recursion at once.
TEST(Dynamics, PowerBalanceOfKineticEnergy) {
  std::mt19937 rng(13);
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = 2 + trial % 7;
      const Chain c = test::random_chain(n, kind, rng);
      const auto q = test::random_vector(n, rng, 2.0);
      const auto qd = test::random_vector(n, rng, 2.0);
      const auto qdd = test::random_vector(n, rng, 3.0);
      auto kinetic = [&](double t) {
        std::vector<double> qt(n), qdt(n);
        for (int i = 0; i < n; ++i) {
          qt[i] = q[i] + qd[i] * t + 0.5 * qdd[i] * t * t;
          qdt[i] = qd[i] + qdd[i] * t;
        }
        return kinetic_energy(c, qt, qdt);
      };
      const double h = 1e-5;
      const double dKdt = (kinetic(h) - kinetic(-h)) / (2 * h);
      const auto tau = rne(c, q, qd, qdd, Vec3::Zero());
      const double power = vec(qd).dot(vec(tau));
      EXPECT_NEAR(power, dKdt, 1e-6 * std::max(1.0, std::abs(dKdt))) << "n = " << n;
    }
  }
}

// A wrench taken from the flange by the environment costs tau = J^T w in statics.
TEST(Dynamics, TipWrenchMapsThroughTheJacobianTranspose) {
  std::mt19937 rng(14);
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    const int n = 6;
    const Chain c = test::random_chain(n, kind, rng);
    const auto q = test::random_vector(n, rng, 2.0);
    const std::vector<double> zero(n, 0.0);
    const Pose T = forward_kinematics(c, q);
    Wrench tip;  // in F_n about the flange
    tip.f = Vec3(1.0, -2.0, 0.5);
    tip.n = Vec3(0.3, 0.1, -0.4);
    std::vector<double> tau(n);
    inverse_dynamics(c, q, zero, zero, Vec3::Zero(), tau, tip);
    Twist w;
    w.head<3>() = T.R * tip.f;
    w.tail<3>() = T.R * tip.n;
    const Eigen::VectorXd ref = jacobian(c, q).transpose() * w;
    EXPECT_LT((vec(tau) - ref).norm(), 1e-12 * ref.norm());
  }
}

TEST(Dynamics, ScaraFromDhTableEqualsScaraFromUrdf) {
  const auto urdf = load_robot(test::examples("robots/scara.urdf"));
  const auto dh = load_robot(test::examples("robots/scara_dh.csv"));
  ASSERT_TRUE(urdf) << urdf.error().message;
  ASSERT_TRUE(dh) << dh.error().message;
  std::mt19937 rng(15);
  for (int trial = 0; trial < 20; ++trial) {
    auto q = test::random_vector(4, rng, 2.5);
    q[3] = 0.1 + 0.1 * std::abs(q[3]);
    const auto qd = test::random_vector(4, rng, 2.0);
    const auto qdd = test::random_vector(4, rng, 5.0);
    const Pose a = forward_kinematics(*urdf, q), b = forward_kinematics(*dh, q);
    EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-14);
    const auto ta = rne(*urdf, q, qd, qdd, kGravity), tb = rne(*dh, q, qd, qdd, kGravity);
    EXPECT_LT((vec(ta) - vec(tb)).norm(), 1e-12 * vec(ta).norm());
  }
}

TEST(Dynamics, PrismaticQuillCarriesItsWeight) {
  // At rest, the quill (1 kg) needs -m g along its downward axis: -9.81 N.
  const auto c = load_robot(test::examples("robots/scara.urdf"));
  ASSERT_TRUE(c);
  const std::vector<double> q = {0.3, 0.5, -0.2, 0.2}, zero(4, 0.0);
  const auto tau = rne(*c, q, zero, zero, kGravity);
  EXPECT_NEAR(tau[3], -9.81, 1e-12);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);  // vertical axes carry no gravity
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
}

}  // namespace
}  // namespace jb
