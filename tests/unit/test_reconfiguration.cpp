// Reconfiguration: changing the modules is editing the robot's description and generating the
// controller again, nothing else. Each variant here is a URDF edit of an arm this project runs,
// whose regenerated controller (the same generator, loader and blocks as jb gen / jb demo) then
// tracks its line in torque mode on Bullet.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "external_data.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/scenario/tracking_run.hpp"

namespace jb {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text` with `from` replaced by `to` (once, and it must be there), written to a file.
std::string edited(std::string text, const std::string& from, const std::string& to,
                   const std::string& name) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

/// `what`: the task (none: --task auto's choice from the chain).
Result<scenario::TrackingRecord> track(const std::string& urdf, const Vec3& from, const Vec3& to,
                                       const std::string& name,
                                       const std::optional<Vec6>& what = pose_task()) {
  scenario::TrackingTask task;
  task.choose_task = !what;
  if (what) task.controller.task = *what;
  task.controller_model = task.sim_model = urdf;
  task.controller.system = task.controller.application = name;
  task.controller.points = {from, to};
  task.timing = scenario::TimingCheck::Auto;
  return scenario::run_tracking(task, std::filesystem::temp_directory_path() / (name + ".sys"));
}

double max_of(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

TEST(Reconfiguration, TheScaraWithAModuleAddedAtTheFlange) {
  // A fifth module, a tool roll about the quill's axis 5 cm below it, between the quill and the
  // flange: the chain and its controller grow by one joint module.
  const std::string urdf = edited(read(JB_EXAMPLES_DIR "/robots/scara.urdf"),
                                  R"(  <joint name="flange_joint" type="fixed">
    <parent link="quill"/>)",
                                  R"(  <joint name="q5" type="revolute">
    <parent link="quill"/>
    <child link="tool_module"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="10.0" effort="10.0"/>
  </joint>
  <link name="tool_module">
    <inertial>
      <origin xyz="0.02 0 0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="tool_module"/>)",
                                  "jb_scara_plus_module.urdf");
  // The paper's line, 5 cm lower (the flange is): measured 0.117 mm from the line, bound as the
  // SCARA's own (0.16 mm); the end is outside the reach as in the paper's task (2.79 mm).
  auto r = track(urdf, Vec3(0.738, 0.307, 0.110), Vec3(-0.338, -0.728, 0.110), "ScaraPlus");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->n, 5);
  EXPECT_EQ(r->joint_names.back(), "q5");
  EXPECT_LT(max_of(r->deviation), 0.16e-3);
  EXPECT_LT(r->final_error, 3e-3);
  for (int limited : r->rate_limited) EXPECT_EQ(limited, 0);
}

TEST(Reconfiguration, TheScaraWithoutItsToolRoll) {
  // q3 locked (type fixed): three joints, the position of the flange and no yaw to hold; the
  // paper's line with the task the generator chooses for it (the position: test_task_space).
  // Measured 0.121 mm from it; bound 0.16 mm as the SCARA's.
  const std::string urdf =
      edited(read(JB_EXAMPLES_DIR "/robots/scara.urdf"), R"(<joint name="q3" type="revolute">)",
             R"(<joint name="q3" type="fixed">)", "jb_scara_no_roll.urdf");
  auto r = track(urdf, Vec3(0.738, 0.307, 0.160), Vec3(-0.338, -0.728, 0.160), "ScaraThree",
                 std::nullopt);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->n, 3);
  EXPECT_NE(r->system_text.find(R"(Name="TASK" Value="[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]")"),
            std::string::npos);
  EXPECT_LT(max_of(r->deviation), 0.16e-3);
  EXPECT_LT(r->final_error, 3e-3);  // the end is outside the reach, as in the paper's task
  for (int limited : r->rate_limited) EXPECT_EQ(limited, 0);
}

TEST(Reconfiguration, TheIiwaWithAJointFixed) {
  // The iiwa of bullet3's URDF with its redundant third joint locked (type fixed): a 6-joint arm.
  JB_REQUIRE_EXTERNAL("robots/kuka_iiwa/model.urdf");
  const std::string urdf =
      edited(read(test::external("robots/kuka_iiwa/model.urdf")),
             R"(<joint name="lbr_iiwa_joint_3" type="revolute">)",
             R"(<joint name="lbr_iiwa_joint_3" type="fixed">)", "jb_iiwa_joint3_fixed.urdf");
  // The README's iiwa line: measured 0.038 mm from it; bound 0.06 mm.
  auto r = track(urdf, Vec3(0.55, -0.3, 0.45), Vec3(0.45, 0.35, 0.6), "IiwaSix");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->n, 6);
  for (const std::string& name : r->joint_names) EXPECT_NE(name, "lbr_iiwa_joint_3");
  EXPECT_LT(max_of(r->deviation), 0.06e-3);
  EXPECT_LT(r->final_error, 1e-6);
  for (int limited : r->rate_limited) EXPECT_EQ(limited, 0);
}

}  // namespace
}  // namespace jb
