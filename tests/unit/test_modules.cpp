// Joint modules that describe themselves: the module file, split and join, and the checks of
// an assembly. The kinematics and dynamics of a split-then-joined arm are compared with the
// original's (and, where DART is built, DART's on the joined arm), on random states.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include "jointblocks/modules/arm_assembly.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "test_chains.hpp"

namespace jb::modules {
namespace {

/// Whether `text` holds `part`, saying both where it does not.
::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

/// Every module of `chain` through its file's text and back, then assembled and joined.
Chain split_and_join(const Chain& chain) {
  auto split = split_chain(chain, "the chain");
  EXPECT_TRUE(split) << (split ? "" : split.error().message);
  std::vector<SourcedModule> present;
  for (const auto& m : *split) {
    auto back = parse_module(module_xml(m), m.id + ".module");
    EXPECT_TRUE(back) << (back ? "" : back.error().message);
    present.push_back({*back, m.id + ".module"});
  }
  auto arm = assemble(present);
  EXPECT_TRUE(arm) << (arm ? "" : arm.error().message);
  auto joined = assembled_chain(*arm, chain.name);
  EXPECT_TRUE(joined) << (joined ? "" : joined.error().message);
  return *joined;
}

/// Flange pose and inverse dynamics of two chains on random states: equal to `tol` (relative).
void expect_same_arm(const Chain& a, const Chain& b, std::mt19937& rng, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  const int n = a.size();
  const Vec3 g(0, 0, -9.81);
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = test::random_vector(n, rng, 1.5);
    const auto qd = test::random_vector(n, rng, 2.0);
    const auto qdd = test::random_vector(n, rng, 5.0);
    const Pose Ta = forward_kinematics(a, q);
    const Pose Tb = forward_kinematics(b, q);
    EXPECT_LT((Ta.p - Tb.p).norm(), 1e-12) << what << " trial " << trial;
    EXPECT_LT((Ta.R - Tb.R).norm(), 1e-12) << what << " trial " << trial;
    std::vector<double> ta(n), tb(n);
    inverse_dynamics(a, q, qd, qdd, g, ta);
    inverse_dynamics(b, q, qd, qdd, g, tb);
    double scale = 1.0;
    for (double t : ta) scale = std::max(scale, std::abs(t));
    for (int i = 0; i < n; ++i) EXPECT_NEAR(ta[i], tb[i], 1e-12 * scale) << what << " joint " << i;
  }
}

/// Random chains need the limits a module states (a drive's rate and torque).
Chain with_limits(Chain c) {
  for (auto& j : c.joints) {
    j.limits = JointLimits{-2.0, 2.5, 3.0, 50.0};
  }
  return c;
}

TEST(ModuleSplitJoin, TheExampleRobotsKeepTheirKinematicsAndDynamics) {
  std::mt19937 rng(23);
  for (const char* file : {"robots/scara.urdf", "robots/scara_dh.csv", "robots/iiwa14_dh.csv",
                           "robots/ur5_dh.csv", "robots/arm5_dh.csv"}) {
    auto chain = load_robot(test::examples(file));
    ASSERT_TRUE(chain) << chain.error().message;
    expect_same_arm(*chain, split_and_join(*chain), rng, file);
  }
}

TEST(ModuleSplitJoin, RandomChainsOfBothConventionsKeepThem) {
  std::mt19937 rng(7);
  for (auto kind : {test::FrameKind::Dh, test::FrameKind::Urdf}) {
    for (int n = 1; n <= 9; ++n) {
      const Chain c = with_limits(test::random_chain(n, kind, rng));
      expect_same_arm(c, split_and_join(c), rng, "random chain of " + std::to_string(n));
    }
  }
}

TEST(ModuleSplitJoin, AUrdfChainKeepsItsNamesAxesAndLinkFrames) {
  auto chain = load_robot(test::examples("robots/scara.urdf"));
  ASSERT_TRUE(chain);
  auto split = split_chain(*chain, "scara.urdf");
  ASSERT_TRUE(split);
  ASSERT_EQ(split->size(), 4u);
  const auto& q4 = split->back();
  EXPECT_EQ(q4.id, "q4");
  EXPECT_EQ(q4.joint_name, "q4");
  EXPECT_EQ(q4.type, JointType::Prismatic);
  // scara.urdf, read by hand: q4's limit is lower 0, upper 0.35, velocity 1, effort 200; its
  // link, the quill, is 1 kg with the centre of mass 0.15 m below its frame; the flange sits
  // at the quill's frame (flange_joint's origin is zero).
  EXPECT_EQ(q4.limits.lower, 0.0);
  EXPECT_EQ(q4.limits.upper, 0.35);
  EXPECT_EQ(q4.limits.velocity, 1.0);
  EXPECT_EQ(q4.limits.effort, 200.0);
  EXPECT_EQ(q4.mass, 1.0);
  EXPECT_EQ(q4.inertial_origin.xyz, Vec3(0, 0, -0.15));
  ASSERT_EQ(q4.outputs.size(), 1u);
  EXPECT_TRUE(q4.outputs[0].origin.is_identity());
  EXPECT_EQ((*split)[1].link_name, "forearm");
  EXPECT_EQ((*split)[0].attach_to, kBaseId);
  EXPECT_EQ((*split)[2].attach_to, "q2");
  // The joined URDF names the joints as the original; the tip is the last module's output.
  auto joined = split_and_join(*chain);
  EXPECT_EQ(joined.joint_names, chain->joint_names);
  EXPECT_EQ(joined.link_names, chain->link_names);
  EXPECT_EQ(joined.tip_link, "q4.out");
}

TEST(ModuleSplitJoin, TheScaraModulesOfTheExamplesAreThoseOfItsUrdf) {
  // examples/modules/scara is `jb module split examples/robots/scara.urdf`, kept in step.
  auto chain = load_robot(test::examples("robots/scara.urdf"));
  ASSERT_TRUE(chain);
  auto split = split_chain(*chain, "scara.urdf");
  ASSERT_TRUE(split);
  const char* files[] = {"01_q1", "02_q2", "03_q3", "04_q4"};
  ASSERT_EQ(split->size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::string path = test::examples(std::string("modules/scara/") + files[k] + ".module");
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), module_xml((*split)[k])) << path;
  }
  // The longer quill mounts where q4 does, and the arm it makes is longer by 0.1 m.
  auto q4_long = load_module(test::examples("modules/parts/q4_long.module"));
  ASSERT_TRUE(q4_long) << q4_long.error().message;
  std::vector<SourcedModule> present;
  for (std::size_t k = 0; k < 3; ++k) present.push_back({(*split)[k], files[k]});
  present.push_back({*q4_long, "q4_long.module"});
  auto arm = assemble(present);
  ASSERT_TRUE(arm) << arm.error().message;
  auto longer = assembled_chain(*arm, "scara");
  ASSERT_TRUE(longer) << longer.error().message;
  const std::vector<double> q = {0.3, -0.4, 0.2, 0.1};
  const Pose a = forward_kinematics(*chain, q);
  const Pose b = forward_kinematics(*longer, q);
  EXPECT_NEAR((b.p - a.p).norm(), 0.1, 1e-12);
  EXPECT_LT((b.p - a.p - 0.1 * (a.R * Vec3(0, 0, -1))).norm(), 1e-12);
}

TEST(ModuleFile, TextReadsBackToTheSameBits) {
  std::mt19937 rng(5);
  const Chain c = with_limits(test::random_chain(6, test::FrameKind::Urdf, rng));
  auto split = split_chain(c, "random");
  ASSERT_TRUE(split);
  for (const auto& m : *split) {
    auto back = parse_module(module_xml(m), "m.module");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->id, m.id);
    EXPECT_EQ(back->attach_to, m.attach_to);
    EXPECT_EQ(back->origin.xyz, m.origin.xyz);
    EXPECT_EQ(back->origin.rpy, m.origin.rpy);
    EXPECT_EQ(back->axis, m.axis);
    EXPECT_EQ(back->mass, m.mass);
    EXPECT_EQ(back->inertia, m.inertia);
    EXPECT_EQ(back->inertial_origin.xyz, m.inertial_origin.xyz);
    ASSERT_EQ(back->outputs.size(), m.outputs.size());
    EXPECT_EQ(back->outputs[0].origin.xyz, m.outputs[0].origin.xyz);
    EXPECT_EQ(back->outputs[0].origin.rpy, m.outputs[0].origin.rpy);
    EXPECT_EQ(module_xml(*back), module_xml(m));
  }
}

/// A module written by hand; `edit` replaces one piece of it.
std::string hand_module(const std::string& from = "", const std::string& to = "") {
  std::string text = R"(<?xml version="1.0"?>
<module format="1" id="elbow">
  <attach to="shoulder" output="flange"/>
  <joint name="elbow_joint" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="3" effort="40"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/>
    </inertial>
    <visual><geometry><cylinder radius="0.03" length="0.3"/></geometry></visual>
  </link>
  <output name="flange"><origin xyz="0.3 0 0"/></output>
</module>
)";
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(ModuleFile, AHandWrittenModuleReadsAsWritten) {
  auto m = parse_module(hand_module(), "elbow.module");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->id, "elbow");
  EXPECT_EQ(m->attach_to, "shoulder");
  EXPECT_EQ(m->attach_output, "flange");
  EXPECT_EQ(m->joint_name, "elbow_joint");
  EXPECT_EQ(m->origin.xyz, Vec3(0, 0, 0.05));
  EXPECT_EQ(m->axis, Vec3(0, 1, 0));
  EXPECT_EQ(m->limits.effort, 40.0);
  EXPECT_EQ(m->mass, 1.5);
  EXPECT_EQ(m->link_inertial().com, Vec3(0.15, 0, 0));
  ASSERT_EQ(m->visuals.size(), 1u);
  EXPECT_TRUE(Contains(m->visuals[0].xml, "<cylinder radius=\"0.03\" length=\"0.3\"/>"));
  ASSERT_EQ(m->outputs.size(), 1u);
  EXPECT_EQ(m->outputs[0].origin.xyz, Vec3(0.3, 0, 0));
}

TEST(ModuleFile, BadDescriptionsAreRefusedNamingTheFileAndField) {
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"<mass value=\"1.5\"/>", "<mass value=\"-1.5\"/>", "link mass -1.5 kg is not positive"},
      {"<mass value=\"1.5\"/>", "<mass value=\"0\"/>", "link mass 0 kg is not positive"},
      {"iyy=\"0.012\"", "iyy=\"-0.012\"", "link inertia is not positive definite"},
      {"ixx=\"0.001\"", "ixx=\"0.05\"", "violates the triangle inequality"},
      {"<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>", "joint axis is zero"},
      {"velocity=\"3\"", "velocity=\"0\"", "joint limit velocity 0 is not a positive rate"},
      {"effort=\"40\"", "effort=\"-1\"", "joint limit effort -1 is not a positive"},
      {"lower=\"-2\"", "lower=\"3\"", "joint limit lower 3 and upper 2 are not an interval"},
      {"type=\"revolute\"", "type=\"floating\"", "joint type 'floating' is not a joint type"},
      {"<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 1\"/>",
       "elbow.module:6: module 'elbow': joint axis"},
      {"<mass value=\"1.5\"/>", "<mass value=\"nan\"/>", "link mass 'nan' is not a finite number"},
      {"<limit", "<limits", "elbow.module:7: module 'elbow': unknown element <limits> in <joint>"},
      {"<attach to=\"shoulder\" output=\"flange\"/>", "", "attach is missing"},
      {"format=\"1\"", "format=\"2\"", "format 2 is not supported"},
      {"id=\"elbow\"", "id=\"base\"", "id 'base' is not an identifier"},
      {"id=\"elbow\"", "id=\"el bow\"", "id 'el bow' is not an identifier"},
      {"<output name=\"flange\"><origin xyz=\"0.3 0 0\"/></output>", "", "output is missing"},
      {"<output name=\"flange\">", "<output name=\"f\"/><output name=\"f\">",
       "two outputs are named 'f'"},
      {"<module", "<robot", "not a module description"},
      {"</module>", "", "not a module description ("},
  };
  for (const auto& c : cases) {
    auto m = parse_module(hand_module(c.from, c.to), "elbow.module");
    ASSERT_FALSE(m) << c.to;
    EXPECT_TRUE(Contains(m.error().message, c.expected)) << c.to;
    EXPECT_TRUE(Contains(m.error().message, "elbow.module")) << c.to;
  }
}

TEST(ModuleSplitJoin, ALinkWithoutMassOrADriveWithoutLimitsCannotBeAModule) {
  std::mt19937 rng(3);
  Chain c = with_limits(test::random_chain(3, test::FrameKind::Urdf, rng));
  c.joints[1].link = LinkInertial{};
  auto split = split_chain(c, "arm.urdf");
  ASSERT_FALSE(split);
  EXPECT_TRUE(Contains(split.error().message, "arm.urdf: joint 'j2'"));
  EXPECT_TRUE(Contains(split.error().message, "link mass 0 kg is not positive"));

  c = with_limits(test::random_chain(3, test::FrameKind::Dh, rng));
  c.joints[2].limits.velocity = std::numeric_limits<double>::infinity();
  split = split_chain(c, "arm.csv");
  ASSERT_FALSE(split);
  EXPECT_TRUE(Contains(split.error().message, "joint limit velocity inf is not a positive rate"));
}

/// A small module: `id` on `to` (output `output`), with outputs `outs`.
SourcedModule tiny(const std::string& id, const std::string& to,
                   std::vector<std::string> outs = {"out"}, const std::string& output = "") {
  ModuleDescription m;
  m.id = id;
  m.attach_to = to;
  m.attach_output = output;
  m.joint_name = id + "_joint";
  m.link_name = id + "_link";
  m.limits = JointLimits{-1, 1, 2, 10};
  m.mass = 1.0;
  m.inertia = {0.01, 0, 0, 0.01, 0, 0.01};
  for (const auto& o : outs) m.outputs.push_back({o, Origin{Vec3(0.1, 0, 0), Vec3::Zero()}});
  return {m, id + ".module"};
}

TEST(ModuleAssembly, FindsTheChainWhateverOrderTheModulesCameIn) {
  std::vector<SourcedModule> present = {tiny("c", "b"), tiny("a", "base"), tiny("b", "a")};
  auto arm = assemble(present);
  ASSERT_TRUE(arm) << arm.error().message;
  ASSERT_EQ(arm->modules.size(), 3u);
  EXPECT_EQ(arm->modules[0].description.id, "a");
  EXPECT_EQ(arm->modules[1].description.id, "b");
  EXPECT_EQ(arm->modules[2].description.id, "c");
  EXPECT_EQ(arm->tip_link(), "c.out");
  // Three 0.1 m outputs: the flange is at most 0.3 m from joint 1.
  EXPECT_DOUBLE_EQ(reach_bound(*arm), 0.3);
  std::reverse(present.begin(), present.end());
  auto again = assemble(present);
  ASSERT_TRUE(again);
  EXPECT_EQ(joined_urdf(*again, "x"), joined_urdf(*arm, "x"));
}

TEST(ModuleAssembly, AModuleOnANamedOutputOfAModuleWithTwo) {
  auto arm = assemble({tiny("a", "base", {"left", "right"}), tiny("b", "a", {"out"}, "right")});
  ASSERT_TRUE(arm) << arm.error().message;
  EXPECT_EQ(arm->outputs[0], "right");
  const std::string urdf = joined_urdf(*arm, "x");
  EXPECT_TRUE(Contains(urdf, "<link name=\"a.right\"/>"));
  EXPECT_EQ(urdf.find("a.left"), std::string::npos);
}

TEST(ModuleAssembly, WhatIsNotAnArmIsRefusedNamingTheModules) {
  struct Case {
    std::vector<SourcedModule> present;
    std::string expected;
  };
  auto renamed = [](SourcedModule m, const std::string& joint) {
    m.description.joint_name = joint;
    return m;
  };
  const std::vector<Case> cases = {
      {{tiny("a", "base"), tiny("a", "base")},
       "modules 'a' (a.module) and 'a' (a.module) have the same identifier"},
      {{tiny("a", "base"), tiny("b", "a"), tiny("c", "a")},
       "modules b, c are all mounted on output 'out' of module 'a'"},
      {{tiny("a", "base"), tiny("b", "base")}, "modules a, b are all mounted on the base"},
      {{tiny("a", "base"), tiny("c", "b")},
       "module 'c' (c.module) attaches to 'b', which is not present: the chain has a gap"},
      {{tiny("a", "base"), tiny("b", "c"), tiny("c", "b")},
       "modules b, c attach to each other and not to the base: they form a cycle (b on c, c on b)"},
      {{tiny("a", "b"), tiny("b", "a")}, "no module is mounted on the base"},
      {{tiny("a", "base"), tiny("b", "a", {"out"}, "side")},
       "module 'b' (b.module) attaches to output 'side' of module 'a' (a.module), which has no "
       "such output"},
      {{tiny("a", "base", {"l", "r"}), tiny("b", "a", {"out"}, "l"), tiny("c", "a", {"out"}, "r")},
       "module 'a' has modules on two outputs ('b' on 'l', 'c' on 'r')"},
      {{tiny("a", "base"), renamed(tiny("b", "a"), "a_joint")},
       "modules 'a' (a.module) and 'b' (b.module) both use the joint name 'a_joint'"},
      {{}, "no module is present"},
  };
  for (const auto& c : cases) {
    auto arm = assemble(c.present);
    ASSERT_FALSE(arm) << c.expected;
    EXPECT_TRUE(Contains(arm.error().message, c.expected));
  }
}

}  // namespace
}  // namespace jb::modules
