// URDF and DH-table import: the real arms of JB_EXTERNAL_DATA/robots, fixed-joint folding, and
// every failure path with its message.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "external_data.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/urdf_import.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

std::string link(const std::string& name,
                 const std::string& inertial =
                     "<inertial><origin xyz=\"0.1 0 0\"/><mass value=\"1\"/>"
                     "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" "
                     "iyz=\"0\" izz=\"0.02\"/></inertial>") {
  return "<link name=\"" + name + "\">" + inertial + "</link>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& origin = "0.2 0 0",
                  const std::string& axis = "0 0 1") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + origin + "\" rpy=\"0.1 0.2 0.3\"/>" +
         "<axis xyz=\"" + axis +
         "\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>";
}

std::string robot(const std::string& body) {
  return "<robot name=\"r\">" + body + "</robot>";
}

std::string error_of(const std::string& xml, const UrdfChainOptions& opt = {}) {
  auto r = parse_urdf_chain(xml, "test.urdf", opt);
  return r ? std::string("(no error)") : r.error().message;
}

TEST(UrdfImport, KukaIiwaSevenRevoluteJoints) {
  JB_REQUIRE_EXTERNAL("robots/kuka_iiwa/model.urdf");
  const auto c = load_urdf_chain(test::external("robots/kuka_iiwa/model.urdf"));
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->size(), 7);
  EXPECT_EQ(c->base_link, "lbr_iiwa_link_0");
  EXPECT_EQ(c->tip_link, "lbr_iiwa_link_7");
  for (const auto& j : c->joints) EXPECT_TRUE(j.is_revolute());
  // At q = 0 the iiwa stands upright: link 7's frame 1.261 m above the base, the lengths of
  // the URDF's seven joint origins added up (0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155,
  // 0.081). The file ends at link 7; the DH description's flange is 0.045 m beyond it.
  const Pose T = forward_kinematics(*c, std::vector<double>(7, 0.0));
  EXPECT_NEAR(T.p.x(), 0.0, 1e-9);
  EXPECT_NEAR(T.p.y(), 0.0, 1e-9);
  EXPECT_NEAR(T.p.z(), 1.261, 1e-9);
}

TEST(UrdfImport, PandaBranchesAtTheHand) {
  JB_REQUIRE_EXTERNAL("robots/franka_panda/panda.urdf");
  const std::string path = test::external("robots/franka_panda/panda.urdf");
  const auto no_tip = load_urdf_chain(path);
  ASSERT_FALSE(no_tip);
  EXPECT_NE(no_tip.error().message.find("panda.urdf"), std::string::npos);
  EXPECT_NE(no_tip.error().message.find("not a chain"), std::string::npos);
  EXPECT_NE(no_tip.error().message.find("panda_leftfinger"), std::string::npos);

  const auto c = load_urdf_chain(path, {"", "panda_hand"});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->size(), 7);
  EXPECT_EQ(c->tip_link, "panda_hand");
  // link7 (0.2 kg) + link8 (0 kg) + hand (0.81 kg) ride on joint 7.
  EXPECT_NEAR(c->joints[6].link.mass, 1.01, 1e-12);
  // The flange is the hand frame: 0.107 m beyond link 7 along its z, turned by -pi/4.
  const std::vector<double> q = {0.1, -0.3, 0.2, -1.5, 0.4, 1.2, 0.3};
  const auto to_link7 = load_urdf_chain(path, {"", "panda_link7"});
  ASSERT_TRUE(to_link7);
  const Pose T7 = forward_kinematics(*to_link7, q);
  const Pose Th = forward_kinematics(*c, q);
  EXPECT_LT((Th.p - (T7.p + 0.107 * T7.R.col(2))).norm(), 1e-12);
  EXPECT_LT((Th.R - T7.R * rot_z(-0.785398163397)).norm(), 1e-11);
}

TEST(UrdfImport, FixedJointsFoldIntoTheirNeighbours) {
  // A two-joint arm with fixed joints and massive fixed links before, between and after the
  // movable joints, against its link frames and potential energy composed by hand below.
  const std::string heavy =
      "<inertial><origin xyz=\"0 0 0\"/><mass value=\"0.5\"/><inertia ixx=\"0.001\" ixy=\"0\" "
      "ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/></inertial>";
  const std::string folded =
      robot(link("base") + link("pre", "") + link("a") + link("mid", heavy) + link("b") +
            link("tool", heavy) + joint("f0", "fixed", "base", "pre", "0 0 0.1") +
            joint("j1", "revolute", "pre", "a") + joint("f1", "fixed", "a", "mid", "0.1 0 0") +
            joint("j2", "prismatic", "mid", "b", "0.3 0.1 0", "1 1 0") +
            joint("f2", "fixed", "b", "tool", "0 0 0.05"));
  const auto c2 = parse_urdf_chain(folded, "folded");
  ASSERT_TRUE(c2) << c2.error().message;
  ASSERT_EQ(c2->size(), 2);
  EXPECT_EQ(c2->tip_link, "tool");
  EXPECT_NEAR(c2->joints[0].link.mass, 1.5, 1e-15);
  EXPECT_NEAR(c2->joints[1].link.mass, 1.5, 1e-15);
  // Reference: the URDF's link frames composed by hand, every fixed joint included.
  auto O = [](const Vec3& xyz) { return Pose{rpy_to_matrix(0.1, 0.2, 0.3), xyz}; };
  auto frames = [&](double q1, double q2) {
    const Pose pre = O(Vec3(0, 0, 0.1));
    const Pose a = pre * O(Vec3(0.2, 0, 0)) * Pose{rot_z(q1), Vec3::Zero()};
    const Pose mid = a * O(Vec3(0.1, 0, 0));
    const Pose b =
        mid * O(Vec3(0.3, 0.1, 0)) * Pose{Mat3::Identity(), q2 * Vec3(1, 1, 0).normalized()};
    const Pose tool = b * O(Vec3(0, 0, 0.05));
    return std::array<Pose, 4>{a, mid, b, tool};
  };
  const Vec3 g(0, 0, -9.81);
  auto potential = [&](double q1, double q2) {
    const auto f = frames(q1, q2);
    return -g.dot(1.0 * (f[0] * Vec3(0.1, 0, 0)) + 0.5 * f[1].p + 1.0 * (f[2] * Vec3(0.1, 0, 0)) +
                  0.5 * f[3].p);
  };
  const std::vector<double> q = {0.4, 0.15};
  const Pose T = forward_kinematics(*c2, q);
  EXPECT_LT((T.matrix() - frames(q[0], q[1])[3].matrix()).cwiseAbs().maxCoeff(), 1e-14);
  std::vector<double> tau(2);
  const std::vector<double> zero(2, 0.0);
  inverse_dynamics(*c2, q, zero, zero, g, tau);
  const double h = 1e-6;
  EXPECT_NEAR(tau[0], (potential(q[0] + h, q[1]) - potential(q[0] - h, q[1])) / (2 * h), 1e-7);
  EXPECT_NEAR(tau[1], (potential(q[0], q[1] + h) - potential(q[0], q[1] - h)) / (2 * h), 1e-7);
  EXPECT_EQ(c2->joint_names, (std::vector<std::string>{"j1", "j2"}));
}

TEST(UrdfImport, ALinkWithoutInertialIsMasslessAndSaidSo) {
  // 'b' has no <inertial> and nothing fixed to it has one; 'c' has none itself but carries a
  // fixed 'tool' that has: only 'b' is massless.
  const auto r = parse_urdf_chain(
      robot(link("base") + link("a") + link("b", "") + link("c", "") + link("tool") +
            joint("j1", "revolute", "base", "a") + joint("j2", "revolute", "a", "b") +
            joint("j3", "revolute", "b", "c") + joint("f", "fixed", "c", "tool")),
      "t.urdf");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 3);
  EXPECT_EQ(r->joints[1].link.mass, 0.0);
  EXPECT_EQ(r->joints[1].link.inertia, Mat3::Zero());
  EXPECT_EQ(r->joints[2].link.mass, 1.0);
  ASSERT_EQ(r->notes.size(), 1u);
  EXPECT_NE(r->notes[0].find("link 'b' (moved by joint 'j2')"), std::string::npos) << r->notes[0];
  EXPECT_NE(r->notes[0].find("massless"), std::string::npos) << r->notes[0];
  EXPECT_TRUE(validate_chain(*r, "t.urdf"));
}

TEST(UrdfImport, ContinuousCountsAsRevoluteWithoutPositionLimits) {
  const auto c = parse_urdf_chain(
      robot(link("base") + link("a") + joint("j", "continuous", "base", "a")), "t");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_TRUE(c->joints[0].is_revolute());
  EXPECT_TRUE(std::isinf(c->joints[0].limits.upper));
}

struct FailureCase {
  const char* what;
  std::string xml;
  UrdfChainOptions options;
  std::vector<std::string> expected;  ///< pieces the message must contain
};

TEST(UrdfImport, EveryFailureNamesTheFileAndTheCulprit) {
  const std::string ok_base = link("base");
  const std::vector<FailureCase> cases = {
      {"not xml", "this is not xml", {}, {"test.urdf", "not a valid URDF"}},
      {"not urdf",
       "<robot name=\"r\"><link name=\"a\"/><link name=\"a\"/></robot>",
       {},
       {"test.urdf"}},
      {"several leaves",
       robot(ok_base + link("a") + link("b") + joint("ja", "revolute", "base", "a") +
             joint("jb", "revolute", "base", "b")),
       {},
       {"test.urdf", "not a chain", "2 leaves", "--tip"}},
      {"unknown tip",
       robot(ok_base + link("a") + joint("j", "revolute", "base", "a")),
       {"", "nope"},
       {"test.urdf", "'nope'", "tip"}},
      {"unknown base",
       robot(ok_base + link("a") + joint("j", "revolute", "base", "a")),
       {"nope", ""},
       {"'nope'", "base"}},
      {"tip not below base",
       robot(ok_base + link("a") + link("b") + joint("ja", "revolute", "base", "a") +
             joint("jb", "revolute", "base", "b")),
       {"a", "b"},
       {"'b' is not below link 'a'"}},
      {"floating joint",
       robot(ok_base + link("a") + joint("j", "floating", "base", "a")),
       {},
       {"joint 'j'", "floating"}},
      {"planar joint",
       robot(ok_base + link("a") + joint("j", "planar", "base", "a")),
       {},
       {"joint 'j'", "planar"}},
      {"negative mass",
       robot(ok_base +
             link("a",
                  "<inertial><mass value=\"-2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                  "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>") +
             joint("j", "revolute", "base", "a")),
       {},
       {"test.urdf", "joint 'j'", "mass is negative"}},
      {"nan mass",
       robot(ok_base +
             link("a",
                  "<inertial><mass value=\"nan\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                  "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>") +
             joint("j", "revolute", "base", "a")),
       {},
       {"test.urdf:1: link 'a'", "mass 'nan' is not a finite number"}},
      {"non-positive inertia",
       robot(ok_base +
             link("a",
                  "<inertial><mass value=\"1\"/><inertia ixx=\"-1\" ixy=\"0\" ixz=\"0\" "
                  "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>") +
             joint("j", "revolute", "base", "a")),
       {},
       {"test.urdf", "joint 'j'", "not positive semi-definite"}},
      {"impossible inertia",
       robot(ok_base +
             link("a",
                  "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" "
                  "iyy=\"0.1\" iyz=\"0\" izz=\"1\"/></inertial>") +
             joint("j", "revolute", "base", "a")),
       {},
       {"joint 'j'", "triangle inequality"}},
      {"zero axis",
       robot(ok_base + link("a") + joint("j", "revolute", "base", "a", "0 0 0", "0 0 0")),
       {},
       {"joint 'j'", "axis"}},
      {"only fixed joints",
       robot(ok_base + link("a") + joint("j", "fixed", "base", "a")),
       {},
       {"no movable joint"}},
      // urdfdom leaks the links of a cycle (found by the fuzzer): refused before it parses.
      {"a loop of joints",
       robot(ok_base + link("a") + link("b") + joint("j1", "revolute", "base", "a") +
             joint("j2", "revolute", "a", "b") + joint("j3", "revolute", "b", "a")),
       {},
       {"test.urdf:1: joint 'j3'", "link 'a' already has a parent joint"}},
      {"a joint naming a link that is not there",
       robot(ok_base + link("a") + joint("j", "revolute", "base", "a") +
             joint("k", "revolute", "a", "b")),
       {},
       {"test.urdf:1: joint 'k'", "link 'b' is not defined"}},
      {"a joint with two parents (found by the fuzzer: urdfdom took the second, a loop)",
       robot(ok_base + link("a") + link("b") +
             "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><parent "
             "link=\"a\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" "
             "upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"),
       {},
       {"test.urdf:1: joint 'j'", "has more than one <parent> or <child>"}},
      {"a cycle without a root",
       robot(link("a") + link("b") + joint("j1", "revolute", "a", "b") +
             joint("j2", "revolute", "b", "a")),
       {},
       {"test.urdf: the joints form a loop through link"}},
  };
  for (const auto& fc : cases) {
    const std::string msg = error_of(fc.xml, fc.options);
    for (const auto& piece : fc.expected) {
      EXPECT_NE(msg.find(piece), std::string::npos) << fc.what << ": got '" << msg << "'";
    }
  }
}

TEST(UrdfImport, MissingFileIsNamed) {
  const auto r = load_urdf_chain("/nonexistent/robot.urdf");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "/nonexistent/robot.urdf: cannot open the file");
}

TEST(ChainValidation, NonSymmetricInertiaIsRejected) {
  Chain c;
  LinkInertial l;
  l.mass = 1;
  l.inertia << 1, 0.5, 0, 0, 1, 0, 0, 0, 1;
  c.joints.push_back(joint_from_dh(JointType::Revolute, {}, l));
  c.joint_names.push_back("j1");
  const auto r = validate_chain(c, "here");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "here: the link moved by joint 'j1': inertia is not symmetric");
}

TEST(DhTable, Ur5ZeroPoseMatchesItsPublishedGeometry) {
  const auto c = load_robot(test::examples("robots/ur5_dh.csv"));
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 6);
  // At q = 0 the UR5 lies stretched along -x: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
  const Pose T = forward_kinematics(*c, std::vector<double>(6, 0.0));
  EXPECT_NEAR(T.p.x(), -0.425 - 0.39225, 1e-12);
  EXPECT_NEAR(T.p.y(), -(0.10915 + 0.0823), 1e-12);
  EXPECT_NEAR(T.p.z(), 0.089159 - 0.09465, 1e-12);
}

TEST(DhTable, ErrorsNameFileLineAndColumn) {
  const std::string header =
      "joint,type,theta,d,a,alpha,mass,com_x,com_y,com_z,ixx,ixy,ixz,iyy,iyz,izz,lower,upper,"
      "velocity,effort\n";
  const std::string row = "q1,revolute,0,0.4,0.4,0,4,0,0,0,0.1,0,0,0.1,0,0.1,-1,1,2,10\n";
  EXPECT_TRUE(parse_dh_table(header + row, "t.csv"));
  auto err = [](const std::string& text) {
    auto r = parse_dh_table(text, "t.csv");
    return r ? std::string("(no error)") : r.error().message;
  };
  EXPECT_NE(err("joint,type\n").find("t.csv:1: the header"), std::string::npos);
  EXPECT_NE(
      err("# c\n" + header + "q1,revolute,0,0.4\n").find("t.csv:3: expected 20 values, found 4"),
      std::string::npos);
  EXPECT_NE(err(header + "q1,spherical,0,0.4,0.4,0,4,0,0,0,0.1,0,0,0.1,0,0.1,-1,1,2,10\n")
                .find("t.csv:2: column 'type' is 'spherical'"),
            std::string::npos);
  EXPECT_NE(err(header + "q1,revolute,0,0.4,x,0,4,0,0,0,0.1,0,0,0.1,0,0.1,-1,1,2,10\n")
                .find("t.csv:2: column 'a' is not a number: 'x'"),
            std::string::npos);
  EXPECT_NE(err(header + "q1,revolute,0,0.4,0.4,0,-4,0,0,0,0.1,0,0,0.1,0,0.1,-1,1,2,10\n")
                .find("t.csv:2: the link moved by joint 'q1': mass is negative"),
            std::string::npos);
  EXPECT_NE(err(header).find("no movable joint"), std::string::npos);
}

}  // namespace
}  // namespace jb
