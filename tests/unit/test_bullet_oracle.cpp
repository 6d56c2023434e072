// RNE against an independent dynamics engine: the same chain built as a Bullet btMultiBody
// (Featherstone's articulated-body algorithm). Torques computed by RNE for a requested
// acceleration, applied in Bullet, must produce that acceleration.
#include <gtest/gtest.h>

#include <limits>

#include "external_data.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/sim/bullet_arm.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

struct Arm {
  const char* name;
  std::string path;
  std::string tip;
  std::string external;  ///< the file under JB_EXTERNAL_DATA, for an arm this project did not write
};

class BulletOracle : public ::testing::TestWithParam<int> {};

const std::vector<Arm>& arms() {
  static const std::vector<Arm> a = {
      {"scara (URDF)", test::examples("robots/scara.urdf"), "", ""},
      {"scara (DH)", test::examples("robots/scara_dh.csv"), "", ""},
      {"kuka iiwa", test::external("robots/kuka_iiwa/model.urdf"), "",
       "robots/kuka_iiwa/model.urdf"},
      {"franka panda", test::external("robots/franka_panda/panda.urdf"), "panda_hand",
       "robots/franka_panda/panda.urdf"},
      {"ur5 (DH)", test::examples("robots/ur5_dh.csv"), "", ""},
      {"iiwa 14 (DH)", test::examples("robots/iiwa14_dh.csv"), "", ""},
  };
  return a;
}

TEST_P(BulletOracle, FlangePoseAgreesWithForwardKinematics) {
  const Arm& arm = arms()[GetParam()];
  if (!arm.external.empty()) JB_REQUIRE_EXTERNAL(arm.external);
  const auto c = load_robot(arm.path, "", arm.tip);
  ASSERT_TRUE(c) << c.error().message;
  auto sim = BulletArm::create(*c);
  ASSERT_TRUE(sim) << sim.error().message;
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    auto q = test::random_vector(c->size(), rng, 1.5);
    (*sim)->set_state(q, std::vector<double>(c->size(), 0.0));
    const Pose a = (*sim)->flange_pose(), b = forward_kinematics(*c, q);
    EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12) << arm.name;
  }
}

TEST_P(BulletOracle, RneTorquesProduceTheRequestedAccelerations) {
  const Arm& arm = arms()[GetParam()];
  if (!arm.external.empty()) JB_REQUIRE_EXTERNAL(arm.external);
  const auto c = load_robot(arm.path, "", arm.tip);
  ASSERT_TRUE(c) << c.error().message;
  const double dt = 1e-3;
  auto sim = BulletArm::create(*c, BulletArmOptions{Vec3(0, 0, -9.81), dt});
  ASSERT_TRUE(sim) << sim.error().message;
  std::mt19937 rng(22);
  const int n = c->size();
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = test::random_vector(n, rng, 1.5);
    const auto qd = test::random_vector(n, rng, 2.0);
    const auto qdd = test::random_vector(n, rng, 5.0);
    std::vector<double> tau(n);
    inverse_dynamics(*c, q, qd, qdd, Vec3(0, 0, -9.81), tau);
    (*sim)->set_state(q, qd);
    (*sim)->set_torques(tau);
    (*sim)->step();
    std::vector<double> q1(n), qd1(n);
    (*sim)->get_state(q1, qd1);
    for (int i = 0; i < n; ++i) {
      // Semi-implicit Euler: qd1 = qd + dt * qdd(q, qd, tau).
      const double qdd_bullet = (qd1[i] - qd[i]) / dt;
      EXPECT_NEAR(qdd_bullet, qdd[i], 1e-6 * std::max(1.0, std::abs(qdd[i])))
          << arm.name << " joint " << i + 1 << " trial " << trial;
    }
  }
}

TEST_P(BulletOracle, GravityAloneMatchesZeroAccelerationTorques) {
  const Arm& arm = arms()[GetParam()];
  if (!arm.external.empty()) JB_REQUIRE_EXTERNAL(arm.external);
  const auto c = load_robot(arm.path, "", arm.tip);
  ASSERT_TRUE(c);
  auto sim = BulletArm::create(*c);
  ASSERT_TRUE(sim);
  const int n = c->size();
  std::mt19937 rng(23);
  const auto q = test::random_vector(n, rng, 1.5);
  const std::vector<double> zero(n, 0.0);
  std::vector<double> tau(n);
  inverse_dynamics(*c, q, zero, zero, Vec3(0, 0, -9.81), tau);
  (*sim)->set_state(q, zero);
  (*sim)->set_torques(tau);
  (*sim)->step();
  std::vector<double> q1(n), qd1(n);
  (*sim)->get_state(q1, qd1);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(qd1[i], 0.0, 1e-10) << arm.name << " joint " << i + 1;
}

INSTANTIATE_TEST_SUITE_P(Arms, BulletOracle, ::testing::Range(0, 6));

TEST(BulletArm, RejectsALinkWhoseMassIsNotFinite) {
  Chain c;
  LinkInertial bad;
  bad.mass = std::numeric_limits<double>::quiet_NaN();
  c.joints.push_back(joint_from_dh(JointType::Revolute, {}, bad));
  c.joint_names.push_back("ghost");
  const auto sim = BulletArm::create(c);
  ASSERT_FALSE(sim);
  EXPECT_NE(sim.error().message.find("'ghost'"), std::string::npos);
}

TEST(BulletArm, SimulatesAMasslessLinkWithTheDocumentedFloor) {
  // A URDF link without <inertial> between two massive ones (a sensor mount): the model has it
  // massless, Bullet gets kMinSimulatedMass and kMinSimulatedMoment. Bullet must then be the
  // floored model exactly (RNE's torques for it give the requested accelerations, to the other
  // arms' 1e-6), and the floor must be a small change of the torques.
  LinkInertial heavy;
  heavy.mass = 2.0;
  heavy.com = Vec3(-0.15, 0.01, 0.0);
  heavy.inertia = Vec3(0.004, 0.02, 0.02).asDiagonal();
  Chain c;
  c.joints.push_back(joint_from_dh(JointType::Revolute, {0.0, 0.3, 0.3, 0.0}, heavy));
  c.joints.push_back(joint_from_dh(JointType::Revolute, {0.0, 0.0, 0.0, 1.5707963267948966}));
  c.joints.push_back(joint_from_dh(JointType::Revolute, {0.0, 0.0, 0.3, 0.0}, heavy));
  c.joint_names = {"j1", "mount", "j3"};
  ASSERT_TRUE(validate_chain(c, "test"));
  Chain floored = c;
  floored.joints[1].link.mass = kMinSimulatedMass;
  floored.joints[1].link.inertia = kMinSimulatedMoment * Mat3::Identity();
  const double dt = 1e-3;
  auto sim = BulletArm::create(c, BulletArmOptions{Vec3(0, 0, -9.81), dt});
  ASSERT_TRUE(sim) << sim.error().message;
  std::mt19937 rng(24);
  double worst_change = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = test::random_vector(3, rng, 1.5);
    const auto qd = test::random_vector(3, rng, 2.0);
    const auto qdd = test::random_vector(3, rng, 5.0);
    std::vector<double> tau(3), tau_massless(3), q1(3), qd1(3);
    inverse_dynamics(floored, q, qd, qdd, Vec3(0, 0, -9.81), tau);
    inverse_dynamics(c, q, qd, qdd, Vec3(0, 0, -9.81), tau_massless);
    (*sim)->set_state(q, qd);
    (*sim)->set_torques(tau);
    (*sim)->step();
    (*sim)->get_state(q1, qd1);
    double norm = 0.0, change = 0.0;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR((qd1[i] - qd[i]) / dt, qdd[i], 1e-6 * std::max(1.0, std::abs(qdd[i])))
          << "joint " << i + 1 << " trial " << trial;
      norm += tau[i] * tau[i];
      change += (tau[i] - tau_massless[i]) * (tau[i] - tau_massless[i]);
    }
    worst_change = std::max(worst_change, std::sqrt(change / norm));
  }
  // 1 g beside 2 kg links: a change of the order of 1e-3 of the torques, at most.
  EXPECT_GT(worst_change, 0.0);
  EXPECT_LT(worst_change, 1e-3) << worst_change;
}

}  // namespace
}  // namespace jb
