// The task `--task auto` chooses from the chain, and the base's yaw as an axis of the flange:
// on the arms of examples/robots and on edits of them, each with the components its joints can
// control everywhere and no more.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/task_space.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

Chain load(const std::string& path) {
  auto c = load_robot(path);
  EXPECT_TRUE(c) << c.error().message;
  return c ? *c : Chain{};
}

/// examples/robots/scara.urdf with one edit (which must apply).
Chain scara_edited(const std::string& from, const std::string& to) {
  std::ifstream in(test::examples("robots/scara.urdf"));
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const auto path = std::filesystem::temp_directory_path() / "jb_task_space_scara.urdf";
  std::ofstream(path) << text;
  return load(path.string());
}

/// The first `n` rows of examples/robots/arm5_dh.csv (base yaw, shoulder, elbow, wrist pitch,
/// wrist roll), as a chain.
Chain arm5_first(int n) {
  Chain c = load(test::examples("robots/arm5_dh.csv"));
  c.joints.resize(static_cast<std::size_t>(n));
  c.joint_names.resize(static_cast<std::size_t>(n));
  return c;
}

Vec6 task(std::initializer_list<double> s) {
  Vec6 v;
  int k = 0;
  for (double x : s) v(k++) = x;
  return v;
}

TEST(TaskSpace, SixOrMoreJointsTrackThePose) {
  EXPECT_EQ(task_the_arm_can_hold(load(test::examples("robots/iiwa14_dh.csv"))), pose_task());
  EXPECT_EQ(task_the_arm_can_hold(load(test::examples("robots/ur5_dh.csv"))), pose_task());
}

TEST(TaskSpace, ScaraLikeArmsTrackThePoseOnlyWithAJointToTurnTheTool) {
  // The paper's SCARA: four joints, rank 4 (x, y, z and the yaw); its rotations about the
  // horizontal have zero rows and zero error, so the pose is the paper's task.
  const Chain scara = load(test::examples("robots/scara.urdf"));
  EXPECT_EQ(generic_rank(scara), 4);
  EXPECT_EQ(task_the_arm_can_hold(scara), pose_task());
  // Without its tool roll (q3 fixed): three joints, all of them needed for the position; asked
  // for the yaw too, the joints would trade position for it.
  const Chain three =
      scara_edited(R"(<joint name="q3" type="revolute">)", R"(<joint name="q3" type="fixed">)");
  ASSERT_EQ(three.size(), 3);
  EXPECT_EQ(generic_rank(three), 3);
  EXPECT_EQ(task_the_arm_can_hold(three), position_task());
}

TEST(TaskSpace, FewerJointsTrackThePositionAndTheRotationsTheyHaveJointsFor) {
  // Five joints (yaw, three pitches, roll): the position and the roll about the flange's z.
  EXPECT_EQ(task_the_arm_can_hold(arm5_first(5)), task({1, 1, 1, 0, 0, 1}));
  // Four (yaw, three pitches): rank 4; the position and the rotation about the last pitch
  // axis, an axis of the flange frame.
  const Chain four = arm5_first(4);
  EXPECT_EQ(generic_rank(four), 4);
  const Vec6 t4 = task_the_arm_can_hold(four);
  EXPECT_EQ(t4.head<3>(), Vec3::Ones());
  EXPECT_EQ(t4.tail<3>().sum(), 1.0);
  const std::vector<double> q{0.3, 0.5, -0.7, 0.2};
  int k = 0;
  t4.tail<3>().maxCoeff(&k);
  const Vec3 axis_in_base = forward_kinematics(four, q).R.col(k);
  const auto J = jacobian(four, q);
  EXPECT_NEAR(std::abs(axis_in_base.dot(J.col(3).tail<3>().normalized())), 1.0, 1e-12);
  // Three (yaw, shoulder, elbow): every joint goes to the position, none to spare.
  EXPECT_EQ(generic_rank(arm5_first(3)), 3);
  EXPECT_EQ(task_the_arm_can_hold(arm5_first(3)), position_task());
}

TEST(TaskSpace, TheBasesYawIsAFlangeAxisOnlyWhereEveryRevoluteJointTurnsAboutAVerticalLine) {
  // The SCARA: the flange frame's axis along the base's z, in every configuration.
  const Chain scara = load(test::examples("robots/scara.urdf"));
  auto k = flange_axis_along_base_z(scara);
  ASSERT_TRUE(k) << k.error().message;
  for (const std::vector<double>& q :
       {std::vector<double>{0.0, 0.0, 0.0, 0.0}, std::vector<double>{1.1, -2.0, 0.7, 0.2}}) {
    EXPECT_NEAR(std::abs(forward_kinematics(scara, q).R.col(*k).z()), 1.0, 1e-12);
  }
  // The 5-joint arm: its shoulder turns about a horizontal line; a yaw of the world is about no
  // fixed axis of its flange.
  auto five = flange_axis_along_base_z(arm5_first(5));
  ASSERT_FALSE(five);
  EXPECT_NE(five.error().message.find("joint 'shoulder' does not"), std::string::npos)
      << five.error().message;
}

}  // namespace
}  // namespace jb
