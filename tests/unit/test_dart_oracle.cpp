// RNE against DART's inverse dynamics (a second independent engine, beside Bullet).
#include <gtest/gtest.h>

#include "dart_chain.hpp"
#include "external_data.hpp"
#include "jointblocks/modules/arm_assembly.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/urdf_import.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

/// Our inverse dynamics of `c` against DART's of `dart_model` (default: `c` itself).
void compare(const Chain& c, std::mt19937& rng, const char* what,
             const Chain* dart_model = nullptr) {
  const Vec3 g(0, 0, -9.81);
  auto skel = test::make_dart_skeleton(dart_model ? *dart_model : c, g);
  const int n = c.size();
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = test::random_vector(n, rng, 2.0);
    const auto qd = test::random_vector(n, rng, 2.0);
    const auto qdd = test::random_vector(n, rng, 5.0);
    std::vector<double> tau(n);
    inverse_dynamics(c, q, qd, qdd, g, tau);
    skel->setPositions(Eigen::Map<const Eigen::VectorXd>(q.data(), n));
    skel->setVelocities(Eigen::Map<const Eigen::VectorXd>(qd.data(), n));
    skel->setAccelerations(Eigen::Map<const Eigen::VectorXd>(qdd.data(), n));
    skel->computeInverseDynamics();
    // Read element by element: a VectorXd made inside libdart must not be freed here (the
    // Debian build's Eigen allocator differs from ours; ASan sees the mismatch).
    Eigen::VectorXd ref(n);
    for (int i = 0; i < n; ++i) ref(i) = skel->getForce(static_cast<std::size_t>(i));
    const Eigen::VectorXd ours = Eigen::Map<const Eigen::VectorXd>(tau.data(), n);
    EXPECT_LT((ours - ref).norm(), 1e-10 * std::max(1.0, ref.norm())) << what << " trial " << trial;
  }
}

TEST(DartOracle, RandomChainsScaraAndSevenDofArms) {
  std::mt19937 rng(31);
  for (auto kind : {test::FrameKind::Dh, test::FrameKind::Urdf}) {
    for (int n = 1; n <= 9; ++n) compare(test::random_chain(n, kind, rng), rng, "random chain");
  }
  compare(*load_robot(test::examples("robots/scara.urdf")), rng, "scara");
  compare(*load_robot(test::examples("robots/ur5_dh.csv")), rng, "ur5");
  compare(*load_robot(test::examples("robots/iiwa14_dh.csv")), rng, "iiwa 14 (DH)");
}

/// The arm that the chain's module files form (split, each file's text read back, joined).
Chain as_modules(const Chain& c) {
  auto split = modules::split_chain(c, "chain");
  EXPECT_TRUE(split) << (split ? "" : split.error().message);
  std::vector<modules::SourcedModule> present;
  for (const auto& m : *split) {
    auto back = modules::parse_module(modules::module_xml(m), m.id);
    EXPECT_TRUE(back);
    present.push_back({*back, m.id});
  }
  auto arm = modules::assemble(present);
  EXPECT_TRUE(arm) << (arm ? "" : arm.error().message);
  auto joined = modules::assembled_chain(*arm, c.name);
  EXPECT_TRUE(joined) << (joined ? "" : joined.error().message);
  return *joined;
}

TEST(DartOracle, ArmsJoinedFromTheirModulesMoveAsTheOriginals) {
  // DART computes the dynamics of the arm joined from the module files; ours, of the original.
  std::mt19937 rng(41);
  for (const char* file : {"robots/scara.urdf", "robots/iiwa14_dh.csv", "robots/ur5_dh.csv"}) {
    const Chain original = *load_robot(test::examples(file));
    const Chain joined = as_modules(original);
    compare(original, rng, file, &joined);
  }
}

TEST(DartOracle, AChainWithMasslessLinks) {
  // URDF links without <inertial> (a sensor mount in the middle, a tool flange at the end)
  // import as zero mass and inertia; the dynamics must stay exact.
  const std::string massive =
      "<inertial><origin xyz=\"0.1 0.02 0\"/><mass value=\"2\"/><inertia ixx=\"0.01\" "
      "ixy=\"0.001\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.03\"/></inertial>";
  auto link = [&](const char* name, bool with_mass) {
    return std::string("<link name=\"") + name + "\">" + (with_mass ? massive : "") + "</link>";
  };
  auto joint = [](const char* name, const char* parent, const char* child, const char* axis) {
    return std::string("<joint name=\"") + name + "\" type=\"revolute\"><parent link=\"" + parent +
           "\"/><child link=\"" + child +
           "\"/><origin xyz=\"0.3 0 0.1\" rpy=\"0.2 -0.1 0.3\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"3\"/></joint>";
  };
  const std::string urdf = "<robot name=\"massless\">" + link("base", false) + link("a", true) +
                           link("mount", false) + link("b", true) + link("flange", false) +
                           joint("j1", "base", "a", "0 0 1") + joint("j2", "a", "mount", "0 1 0") +
                           joint("j3", "mount", "b", "1 0 0") +
                           joint("j4", "b", "flange", "0 0 1") + "</robot>";
  auto c = parse_urdf_chain(urdf, "massless.urdf");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 4);
  EXPECT_EQ(c->joints[1].link.mass, 0.0);
  EXPECT_EQ(c->joints[3].link.mass, 0.0);
  EXPECT_EQ(c->notes.size(), 2u);
  std::mt19937 rng(33);
  compare(*c, rng, "massless links");
}

TEST(DartOracle, TheIiwaAndThePandaFromTheirUrdfs) {
  JB_REQUIRE_EXTERNAL("robots/kuka_iiwa/model.urdf");
  JB_REQUIRE_EXTERNAL("robots/franka_panda/panda.urdf");
  std::mt19937 rng(32);
  compare(*load_robot(test::external("robots/kuka_iiwa/model.urdf")), rng, "iiwa");
  compare(*load_robot(test::external("robots/franka_panda/panda.urdf"), "", "panda_hand"), rng,
          "panda");
}

}  // namespace
}  // namespace jb
