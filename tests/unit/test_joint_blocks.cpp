// Each joint-module block in isolation (the runtime's harness, no thread): its outputs against
// the robot core's own steps, its INIT checks, and the guards of the drive blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <tuple>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/joint_transform.hpp"
#include "jointblocks/robot/tracking.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::blocks {
namespace {

using rt::BlockHarness;
using rt::EmittedEvent;

std::unique_ptr<BlockHarness> harness(const std::string& type) {
  auto h = BlockHarness::create(type, joint_block_registry());
  EXPECT_TRUE(h) << h.error().message;
  return std::move(h).value();
}

TEST(Initialize, SendsTheDhJointToKinematicsAndDynamics) {
  auto h = harness("INITIALIZE");
  h->set("THETA", "0.1");
  h->set("D", "0.4");
  h->set("A", "0.4");
  h->set("ALPHA", "3.141592653589793");
  h->set("MASS", "4.0");
  h->set("COM", "[-0.2, 0.0, 0.0]");
  h->set("INERTIA", "[0.004, 0.0, 0.001, 0.055, 0.0, 0.056]");
  h->set("Q_MIN", "-2.9");
  h->set("Q_MAX", "2.9");
  auto out = h->fire("INIT");
  ASSERT_EQ(out.size(), 2u);  // KIN.PARAMS, DYN.PARAMS; INITO only after both ACKs
  EXPECT_EQ(out[0].event, "KIN.PARAMS");
  EXPECT_EQ(out[1].event, "DYN.PARAMS");
  LinkInertial link;
  link.mass = 4.0;
  link.com = Vec3(-0.2, 0, 0);
  link.inertia << 0.004, 0, 0.001, 0, 0.055, 0, 0.001, 0, 0.056;
  const JointModel j = joint_from_dh(JointType::Revolute, {0.1, 0.4, 0.4, 3.141592653589793}, link);
  EXPECT_EQ(out[0]["KIN.BEFORE"].as<Mat4>(), j.before.matrix());
  EXPECT_EQ(out[0]["KIN.AFTER"].as<Mat4>(), j.after.matrix());
  EXPECT_EQ(out[1]["DYN.INERTIA"].as<Mat3>(), link.inertia);
  EXPECT_EQ(out[1]["DYN.Q_MAX"].as<double>(), 2.9);
  EXPECT_TRUE(h->fire("KIN.ACK").empty());
  auto done = h->fire("DYN.ACK");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0]["QO"].as<bool>());
}

TEST(Initialize, CompletesOnlyTheLatestInitAndIgnoresStrayAcks) {
  auto h = harness("INITIALIZE");
  h->set("MASS", "1.0");
  EXPECT_TRUE(h->fire("KIN.ACK").empty());  // nothing asked for: ignored, counts for nothing
  EXPECT_EQ(h->fire("INIT").size(), 2u);    // PARAMS on KIN and DYN
  EXPECT_EQ(h->fire("INIT").size(), 2u);    // again, before the first INIT's answers
  EXPECT_TRUE(h->fire("KIN.ACK").empty());  // the first INIT's answers complete nothing
  EXPECT_TRUE(h->fire("DYN.ACK").empty());
  EXPECT_TRUE(h->fire("KIN.ACK").empty());
  auto done = h->fire("DYN.ACK");  // the second INIT's: now both have its parameters
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].event, "INITO");
  EXPECT_TRUE(done[0]["QO"].as<bool>());
  // A good INIT overtaken by a failing one: its late answers do not turn the failure into OK.
  EXPECT_EQ(h->fire("INIT").size(), 2u);
  h->set("MASS", "-1.0");
  auto failed = h->fire("INIT");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_FALSE(failed[0]["QO"].as<bool>());
  EXPECT_TRUE(h->fire("KIN.ACK").empty());
  EXPECT_TRUE(h->fire("DYN.ACK").empty());
}

TEST(Initialize, UrdfJointEqualsTheImportersJoint) {
  auto h = harness("INITIALIZE");
  h->set("KIND", "'URDF'");
  h->set("XYZ", "[0.1, 0.2, 0.3]");
  h->set("RPY", "[0.3, -0.2, 0.1]");
  h->set("AXIS", "[0.0, 1.0, 1.0]");
  h->set("IS_REVOLUTE", "FALSE");
  h->set("MASS", "1.0");
  h->set("INERTIA", "[0.01, 0.0, 0.0, 0.01, 0.0, 0.01]");
  auto out = h->fire("INIT");
  ASSERT_EQ(out.size(), 2u);
  const JointModel j = joint_from_origin_axis(
      JointType::Prismatic, {rpy_to_matrix(0.3, -0.2, 0.1), Vec3(0.1, 0.2, 0.3)}, Vec3(0, 1, 1));
  EXPECT_EQ(out[0]["KIN.BEFORE"].as<Mat4>(), j.before.matrix());
  EXPECT_FALSE(out[0]["KIN.REVOLUTE"].as<bool>());
}

TEST(Initialize, BadParametersFailWithTheBlockNamed) {
  struct Case {
    const char* port;
    const char* value;
    const char* message;
  };
  for (const Case& c : {Case{"KIND", "'DHX'", "KIND is 'DHX'"}, Case{"MASS", "-1.0", "mass"},
                        Case{"THETA", "1.0E400", "must be finite"},
                        Case{"Q_MIN", "3.0", "lower limit is above the upper limit"},
                        Case{"INERTIA", "[1.0, 0.0, 0.0, 0.1, 0.0, 0.1]", "triangle"}}) {
    auto h = harness("INITIALIZE");
    h->set("MASS", "1.0");
    h->set("INERTIA", "[0.1, 0.0, 0.0, 0.1, 0.0, 0.1]");
    if (std::string(c.port) == "THETA") {
      // An overflowing literal is refused by the literal parser itself.
      EXPECT_THROW(h->set(c.port, c.value), std::invalid_argument);
      continue;
    }
    h->set(c.port, c.value);
    if (std::string(c.port) == "Q_MIN") h->set("Q_MAX", "1.0");
    auto out = h->fire("INIT");
    ASSERT_EQ(out.size(), 1u) << c.port;  // INITO only: nothing sent on
    EXPECT_EQ(out[0].event, "INITO");
    EXPECT_FALSE(out[0]["QO"].as<bool>());
    const auto& status = out[0]["STATUS"].as<std::string>();
    EXPECT_NE(status.find("INITIALIZE"), std::string::npos) << status;  // the block's name
    EXPECT_NE(status.find(c.message), std::string::npos) << status;
  }
}

TEST(JointTransform, IsTheJointsOwnTransform) {
  auto h = harness("JOINT_TRANSFORM");
  const JointModel j = joint_from_dh(JointType::Revolute, {0.2, 0.1, 0.4, 1.0});
  h->set_value("PRM.BEFORE", j.before.matrix());
  h->set_value("PRM.AFTER", j.after.matrix());
  h->set("PRM.REVOLUTE", "TRUE");
  auto ack = h->fire("PRM.PARAMS");
  ASSERT_EQ(ack.size(), 1u);
  EXPECT_EQ(ack[0].event, "PRM.ACK");
  h->set("Q", "0.7");
  auto out = h->fire("REQ");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["A"].as<Mat4>(), joint_transform(j, 0.7).matrix());
  EXPECT_EQ(out[0]["AXIS"].as<Vec3>(), j.axis());
}

TEST(KinematicsSteps, BackwardAndForwardAreTheDpSteps) {
  const JointModel j = joint_from_dh(JointType::Revolute, {0.0, 0.0, 0.4, 0.3});
  const Pose A = joint_transform(j, 0.4);
  KinematicsBackwardMessage in;
  in.tip = {rpy_to_matrix(0.1, 0.2, 0.3), Vec3(0.4, 0.1, -0.2)};
  in.V = Mat6::Identity();
  in.V(0, 0) = 0.3;
  in.V(2, 5) = 0.1;
  KinematicsBackwardMessage out;
  JointKinematics state;
  kinematics_backward_step(j, A, {0.2, 0.15}, in, out, state);

  auto bw = harness("KIN_BACKWARD");
  bw->set_value("A", A.matrix());
  bw->set_value("AXIS", j.axis());
  bw->set_value("POINT", j.axis_point());
  bw->set("REVOLUTE", "TRUE");
  bw->set_value("TIP_IN", in.tip.matrix());
  bw->set_value("V_IN", in.V);
  auto b = bw->fire("REQ");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0]["TIP"].as<Mat4>(), out.tip.matrix());
  EXPECT_EQ(b[0]["V"].as<Mat6>(), out.V);
  EXPECT_EQ(b[0]["P"].as<double>(), state.damping);
  EXPECT_EQ(b[0]["S"].as<double>(), state.s);

  auto fw = harness("KIN_FORWARD");
  fw->set_value("A", A.matrix());
  fw->set_value("H", b[0]["H"].as<Vec6>());
  fw->set_value("ZETA", b[0]["ZETA"].as<Vec6>());
  EXPECT_TRUE(fw->fire("RESET").empty());
  Twist eps;
  eps << 0.1, -0.2, 0.05, 0.0, 0.01, 0.3;
  double qdot = 0.0;
  Twist expected = kinematics_forward_step(state, eps, qdot);
  fw->set_value("EPS_IN", eps);
  auto f1 = fw->fire("REQ");
  ASSERT_EQ(f1.size(), 1u);
  EXPECT_EQ(f1[0]["EPS"].as<Vec6>(), expected);
  EXPECT_EQ(f1[0]["QDOT"].as<double>(), qdot);
  // A second pass accumulates; RESET starts again from zero.
  expected = kinematics_forward_step(state, eps, qdot);
  EXPECT_EQ(fw->fire("REQ")[0]["QDOT"].as<double>(), qdot);
  fw->fire("RESET");
  EXPECT_EQ(fw->fire("REQ")[0]["QDOT"].as<double>(), state.zeta.dot(eps));
}

TEST(DynamicsSteps, RneStepIsTheRneStep) {
  LinkInertial link{2.0, Vec3(0.1, 0.0, 0.02), Vec3(0.02, 0.03, 0.04).asDiagonal()};
  const JointModel j = joint_from_dh(JointType::Revolute, {0.0, 0.1, 0.3, 0.5}, link);
  auto h = harness("RNE_STEP");
  h->set_value("PRM.BEFORE", j.before.matrix());
  h->set_value("PRM.AFTER", j.after.matrix());
  h->set("PRM.REVOLUTE", "TRUE");
  h->set("PRM.MASS", "2.0");
  h->set_value("PRM.COM", link.com);
  h->set_value("PRM.INERTIA", link.inertia);
  auto init = h->fire("PRM.PARAMS");
  ASSERT_EQ(init.size(), 2u);  // PRM.ACK, INITO with the limits
  const Pose A = joint_transform(j, 0.3);
  LinkMotion in;
  in.w = Vec3(0.1, 0.2, 0.3);
  in.dw = Vec3(-0.1, 0.0, 0.4);
  in.dv = Vec3(0.0, 0.0, 9.81);
  JointDynamics state;
  const LinkMotion m = rne_forward_step(j, A, 0.5, -1.0, in, state);
  h->set_value("A", A.matrix());
  h->set("QD", "0.5");
  h->set("QDD", "-1.0");
  h->set_value("W_IN", in.w);
  h->set_value("DW_IN", in.dw);
  h->set_value("DV_IN", in.dv);
  auto f = h->fire("FWD");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0]["W"].as<Vec3>(), m.w);
  EXPECT_EQ(f[0]["DV"].as<Vec3>(), m.dv);
  double tau = 0.0;
  const Wrench w = rne_backward_step(j, state, {Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3)}, tau);
  h->set_value("F_IN", Vec3(1, 2, 3));
  h->set_value("N_IN", Vec3(0.1, 0.2, 0.3));
  auto b = h->fire("BWD");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0]["TAU"].as<double>(), tau);
  EXPECT_EQ(b[0]["N"].as<Vec3>(), w.n);
}

TEST(RateLaw, AppliesTheLimitsAndTheLaw) {
  auto h = harness("RATE_LAW");
  h->set("Q_MIN", "-1.0");
  h->set("Q_MAX", "1.0");
  h->set("QD_MAX", "2.0");
  h->set("KD", "100.0");
  h->fire("INIT");
  h->set("QD_DES", "1.5");
  h->set("QD", "1.0");
  auto a = h->fire("REQ");
  EXPECT_FALSE(a[0]["LIMITED"].as<bool>());
  EXPECT_DOUBLE_EQ(a[0]["QDD"].as<double>(), 1.5 / 1e-3 + 100.0 * 0.5);
  h->set("QD_DES", "5.0");
  auto b = h->fire("REQ");
  EXPECT_TRUE(b[0]["LIMITED"].as<bool>());
  EXPECT_EQ(b[0]["QD_CMD"].as<double>(), 2.0);
  h->set("Q", "1.0");  // at the upper limit: no further
  auto c = h->fire("REQ");
  EXPECT_EQ(c[0]["QD_CMD"].as<double>(), 0.0);
}

TEST(RateLaw, RefusesABadLimitPeriodOrGainAndThenHoldsTheJoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [port, value, message] :
       {std::tuple{"DT", rt::Value::of(rt::Time{0}), "DT must be positive"},
        std::tuple{"KD", rt::Value::of(-1.0), "KD must be finite and not negative"},
        std::tuple{"Q_MIN", rt::Value::of(nan), "Q_MIN is not a number"},
        std::tuple{"Q_MAX", rt::Value::of(nan), "Q_MAX is not a number"},
        std::tuple{"Q_MIN", rt::Value::of(2.0), "Q_MIN (2.000000) is above Q_MAX (1.000000)"},
        std::tuple{"QD_MAX", rt::Value::of(-2.0), "QD_MAX must be positive"},
        std::tuple{"QD_MAX", rt::Value::of(nan), "QD_MAX must be positive"}}) {
    auto h = harness("RATE_LAW");
    h->set("Q_MIN", "-1.0");
    h->set("Q_MAX", "1.0");
    h->set(port, value);
    auto out = h->fire("INIT");
    ASSERT_EQ(out.size(), 1u);
    EXPECT_FALSE(out[0]["QO"].as<bool>()) << port;
    EXPECT_NE(out[0]["STATUS"].as<std::string>().find(message), std::string::npos)
        << out[0]["STATUS"].as<std::string>();
    // No limit is silently disabled: after a failed INIT the joint is commanded to stay still.
    h->set("QD_DES", "0.5");
    auto req = h->fire("REQ");
    ASSERT_EQ(req.size(), 1u);
    EXPECT_EQ(req[0]["QD_CMD"].as<double>(), 0.0) << port;
    EXPECT_TRUE(req[0]["LIMITED"].as<bool>()) << port;
  }
}

TEST(RateLaw, ANanDesiredRateStopsTheJointAndDoesNotEnterTheNextCycle) {
  auto h = harness("RATE_LAW");
  h->set("KD", "100.0");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  h->set("QD", "0.0");
  h->set_value("QD_DES", std::numeric_limits<double>::quiet_NaN());
  auto a = h->fire("REQ");
  EXPECT_EQ(a[0]["QD_CMD"].as<double>(), 0.0);
  EXPECT_TRUE(a[0]["LIMITED"].as<bool>());
  EXPECT_TRUE(std::isfinite(a[0]["QDD"].as<double>()));
  // The next cycle's feed-forward starts from the stop, not from NaN.
  h->set("QD_DES", "0.5");
  auto b = h->fire("REQ");
  EXPECT_DOUBLE_EQ(b[0]["QDD"].as<double>(), 0.5 / 1e-3 + 100.0 * 0.5);
}

class DriveBlocks : public ::testing::Test {
 protected:
  void SetUp() override {
    auto chain = load_robot(JB_EXAMPLES_DIR "/robots/scara.urdf");
    ASSERT_TRUE(chain) << chain.error().message;
    auto a = SimulatedArm::create(*chain, std::vector<double>{0.1, 0.2, 0.3, 0.1});
    ASSERT_TRUE(a) << a.error().message;
    arm = *a;
  }
  /// A block alone, in a system whose drive 'test_arm' is the fixture's arm.
  std::unique_ptr<BlockHarness> harness(const std::string& type) {
    auto h = blocks::harness(type);
    if (h) drive_registry(h->services()).add("test_arm", arm);
    return h;
  }
  std::shared_ptr<SimulatedArm> arm;
};

TEST_F(DriveBlocks, GetAngleReadsAndHoldsThroughANonFiniteReading) {
  auto h = harness("GET_ANGLE");
  h->set("DRIVE", "'test_arm'");
  h->set("JOINT", "2");
  EXPECT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  auto r = h->fire("REQ");
  EXPECT_DOUBLE_EQ(r[0]["Q"].as<double>(), 0.2);
  EXPECT_FALSE(r[0]["FAULT"].as<bool>());
  arm->inject_reading_fault(1, 0, 1);  // the sensor of joint 2 returns NaN now
  auto f = h->fire("REQ");
  EXPECT_TRUE(f[0]["FAULT"].as<bool>());
  EXPECT_DOUBLE_EQ(f[0]["Q"].as<double>(), 0.2);  // the last good value, at rest
  EXPECT_EQ(f[0]["QD"].as<double>(), 0.0);
  EXPECT_EQ(arm->events().nonfinite_readings[1], 1);
}

TEST_F(DriveBlocks, GetAngleRefusesAJointTheDriveDoesNotHave) {
  auto h = harness("GET_ANGLE");
  h->set("DRIVE", "'test_arm'");
  h->set("JOINT", "5");
  auto out = h->fire("INIT");
  EXPECT_FALSE(out[0]["QO"].as<bool>());
  EXPECT_NE(out[0]["STATUS"].as<std::string>().find("JOINT 5 is not an axis of 'test_arm' (1..4)"),
            std::string::npos)
      << out[0]["STATUS"].as<std::string>();
  h->set("DRIVE", "'nobody'");
  h->set("JOINT", "1");
  EXPECT_NE(h->fire("INIT")[0]["STATUS"].as<std::string>().find("no drive named 'nobody'"),
            std::string::npos);
}

TEST_F(DriveBlocks, SetTorqueNeverPassesANanAndClampsToTheEffortLimit) {
  auto h = harness("SET_TORQUE");
  h->set("DRIVE", "'test_arm'");
  h->set("JOINT", "1");
  h->set("TAU_MAX", "100.0");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  h->set("TAU", "12.5");
  auto ok = h->fire("REQ");
  EXPECT_EQ(ok[0]["TAU_APPLIED"].as<double>(), 12.5);
  h->set_value("TAU", std::numeric_limits<double>::quiet_NaN());
  auto nan = h->fire("REQ");
  EXPECT_TRUE(nan[0]["FAULT"].as<bool>());
  EXPECT_EQ(nan[0]["TAU_APPLIED"].as<double>(), 12.5);  // held
  h->set_value("TAU", std::numeric_limits<double>::infinity());
  EXPECT_EQ(h->fire("REQ")[0]["TAU_APPLIED"].as<double>(), 12.5);
  h->set("TAU", "-250.0");
  auto big = h->fire("REQ");
  EXPECT_TRUE(big[0]["SATURATED"].as<bool>());
  EXPECT_EQ(big[0]["TAU_APPLIED"].as<double>(), -100.0);
  EXPECT_EQ(arm->events().nonfinite_torques[0], 2);
  EXPECT_EQ(arm->events().torque_saturations[0], 1);
  EXPECT_FALSE(arm->all_torques_written());  // joints 2-4 have not written
}

TEST_F(DriveBlocks, AJointModuleThatFailsASecondInitLeavesItsDriveUnbound) {
  // JOINT_MODULE's INIT chain: GET -> PRM (INITIALIZE) -> READY (F_AND of PRM.QO and DYN.QO) ->
  // SET. A second INIT whose parameters fail must not leave SET bound to the first INIT's model.
  rt::TypeLibrary types;
  types.registry = &joint_block_registry();
  rt::TypeLoader loader({joint_types_dir()});
  rt::NetworkSpec s;
  s.blocks.push_back({"J",
                      "JOINT_MODULE",
                      {{"DRIVE", "'test_arm'", {}}, {"JOINT", "1", {}}, {"MASS", "1.5", {}}},
                      {},
                      {}});
  auto resolved = loader.resolve(s, types);
  ASSERT_TRUE(resolved) << resolved.error().message;
  rt::Device device("dev", true);
  drive_registry(device.services()).add("test_arm", arm);
  rt::Resource& res = device.add_resource("RES");
  rt::Placement placement;
  placement.default_resource = &res;
  auto built = rt::build_network(s, types, placement);
  ASSERT_TRUE(built) << built.error().message;
  rt::Block* get = built->find("J.GET");
  rt::Block* prm = built->find("J.PRM");
  rt::Block* set = built->find("J.SET");
  ASSERT_TRUE(get && prm && set);
  auto output = [](rt::Block* b, const char* port) -> const void* {
    return b->data_output_storage(b->interface().find_data_output(port));
  };
  auto init = [&] {
    res.enqueue({get, static_cast<std::uint32_t>(get->interface().find_event_input("INIT"))});
    res.run_until_idle();
    return *static_cast<const bool*>(output(set, "QO"));
  };
  res.start_manual();
  EXPECT_TRUE(init()) << *static_cast<const std::string*>(output(set, "STATUS"));
  // The same module, its mass now negative (a parameter written where the loader puts it).
  *static_cast<double*>(prm->data_input_storage(prm->interface().find_data_input("MASS"))) = -1.0;
  EXPECT_FALSE(init());
  EXPECT_FALSE(*static_cast<const bool*>(output(prm, "QO")));
  EXPECT_NE(static_cast<const std::string*>(output(prm, "STATUS"))->find("mass is negative"),
            std::string::npos)
      << *static_cast<const std::string*>(output(prm, "STATUS"));
}

TEST(FirstLink, CountsTheRingIterationsThenStartsTheDynamics) {
  auto h = harness("FIRST_LINK");
  h->set("ITERATIONS", "3");
  h->set("MODE", "'RING'");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  Pose tip{rpy_to_matrix(0.0, 0.0, 0.5), Vec3(0.5, 0.1, 0.2)};
  h->set_value("Tip.TIP", tip.matrix());
  h->set_value("Tip.V", Mat6(0.5 * Mat6::Identity()));
  auto pose = h->fire("Tip.BWD");
  ASSERT_EQ(pose.size(), 1u);
  EXPECT_EQ(pose[0].event, "POSE_REQ");
  Twist xref;
  xref << 0.1, 0.0, 0.0, 0.0, 0.0, 0.2;
  h->set_value("XREF", xref);
  auto first = h->fire("ERR");
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].event, "Tip.FWD");
  EXPECT_EQ(first[0]["Tip.EPS"].as<Vec6>(), xref);
  Twist eps_n;
  eps_n << 0.01, 0.02, 0.0, 0.0, 0.0, 0.03;
  h->set_value("EPS_N", eps_n);
  auto second = h->fire("RING");
  ASSERT_EQ(second[0].event, "Tip.FWD");
  EXPECT_EQ(second[0]["Tip.EPS"].as<Vec6>(), rotate_twist(tip.R, eps_n));  // F_n into F_0
  EXPECT_EQ(h->fire("RING")[0].event, "Tip.FWD");                          // pass 3
  auto dyn = h->fire("RING");  // after the third pass: the dynamics
  ASSERT_EQ(dyn.size(), 1u);
  EXPECT_EQ(dyn[0].event, "DynTip.FWD");
  EXPECT_EQ(dyn[0]["DynTip.DV"].as<Vec3>(), Vec3(0.0, 0.0, 9.81));  // gravity as -g
  EXPECT_EQ(h->fire("DynTip.BWD")[0].event, "DONE");
}

TEST(FirstLink, WithWeightsTheFoldedSeriesIsOfTheResidualMap) {
  // Weights w leave V_1 = diag(sqrt(w)) P, P the residual map of one pass; the folded start is
  // the series of P (on the components of non-zero weight), as M ring passes would give.
  auto h = harness("FIRST_LINK");
  h->set("ITERATIONS", "20");
  h->set("TASK", "[1.0, 1.0, 1.0, 0.04, 0.0, 0.25]");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Mat6 P = 0.4 * Mat6::Identity();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) P(r, c) += u(rng);
  P.row(4).setZero();  // weight 0: the backward phase leaves that row zero
  const Vec6 sqrt_w = (Vec6() << 1.0, 1.0, 1.0, 0.2, 0.0, 0.5).finished();
  Pose tip{rpy_to_matrix(0.2, -0.4, 0.5), Vec3(0.5, 0.1, 0.2)};
  h->set_value("Tip.TIP", tip.matrix());
  h->set_value("Tip.V", Mat6(sqrt_w.asDiagonal() * P));
  h->fire("Tip.BWD");
  Twist xref;
  xref << 0.1, 0.2, -0.1, 0.3, 0.0, 0.2;
  h->set_value("XREF", xref);
  const Twist expected = folded_reference_in_base(P, tip.R, xref, 20);
  const Twist got = h->fire("ERR")[0]["Tip.EPS"].as<Vec6>();
  EXPECT_LT((got - expected).norm(), 1e-14 * expected.norm()) << got.transpose();
  // Read as a selection (V_1 as it is), the start would be another.
  EXPECT_GT((folded_reference_in_base(sqrt_w.asDiagonal() * P, tip.R, xref, 20) - expected).norm(),
            1e-3);
  // A weight that is no weight stops the block at INIT, naming the port.
  h->set("TASK", "[1.0, 1.0, 1.0, -1.0, 0.0, 0.0]");
  auto init = h->fire("INIT");
  EXPECT_FALSE(init[0]["QO"].as<bool>());
  EXPECT_NE(init[0]["STATUS"].as<std::string>().find("TASK"), std::string::npos);
}

TEST(FirstLink, FoldedModeStartsFromTheSeries) {
  auto h = harness("FIRST_LINK");
  h->set("ITERATIONS", "20");
  h->fire("INIT");
  Mat6 V = 0.3 * Mat6::Identity();
  V(0, 1) = 0.2;
  Pose tip{rpy_to_matrix(0.2, 0.0, 0.5), Vec3(0.5, 0.1, 0.2)};
  h->set_value("Tip.TIP", tip.matrix());
  h->set_value("Tip.V", V);
  h->fire("Tip.BWD");
  Twist xref;
  xref << 0.1, 0.2, 0.0, 0.0, 0.0, 0.2;
  h->set_value("XREF", xref);
  auto out = h->fire("ERR");
  // One pass, and the dynamics right behind it (each joint's rate is final after its forward step).
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].event, "Tip.FWD");
  EXPECT_EQ(out[0]["Tip.EPS"].as<Vec6>(), folded_reference_in_base(V, tip.R, xref, 20));
  EXPECT_EQ(out[1].event, "DynTip.FWD");
  EXPECT_EQ(out[1]["DynTip.DV"].as<Vec3>(), Vec3(0.0, 0.0, 9.81));
  // The cycle ends when both the residual and the dynamics are back, in either order.
  EXPECT_TRUE(h->fire("RING").empty());
  auto done = h->fire("DynTip.BWD");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].event, "DONE");
  h->fire("ERR");
  EXPECT_TRUE(h->fire("DynTip.BWD").empty());
  auto late = h->fire("RING");
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].event, "DONE");
}

TEST(FirstLink, RejectsABadMode) {
  auto h = harness("FIRST_LINK");
  h->set("MODE", "'SPIRAL'");
  auto out = h->fire("INIT");
  EXPECT_FALSE(out[0]["QO"].as<bool>());
  EXPECT_NE(out[0]["STATUS"].as<std::string>().find("MODE is 'SPIRAL'"), std::string::npos);
}

TEST(LastLink, StartsTheBackwardPhaseWithItsTaskAndRefusesOneThatIsNot) {
  auto h = harness("LAST_LINK");
  h->set("TASK", "[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]");
  auto bw = h->fire("KIN_BW");
  ASSERT_EQ(bw.size(), 1u);
  EXPECT_EQ(bw[0]["Base.V"].as<Mat6>(), Mat6(position_task().asDiagonal()));
  // Weights: V_(n+1) = diag(sqrt(w)), the weighted least squares' start.
  h->set("TASK", "[1.0, 1.0, 1.0, 0.25, 0.0, 4.0]");
  EXPECT_EQ(h->fire("KIN_BW")[0]["Base.V"].as<Mat6>(),
            Mat6((Vec6() << 1.0, 1.0, 1.0, 0.5, 0.0, 2.0).finished().asDiagonal()));
  // A negative weight: NaN, so that nothing downstream drives from it.
  h->set("TASK", "[1.0, 1.0, 1.0, -0.5, 0.0, 0.0]");
  EXPECT_TRUE(std::isnan(h->fire("KIN_BW")[0]["Base.V"].as<Mat6>()(3, 3)));
}

TEST(LastLink, StartsTheBackwardPhaseAndReflectsTheDynamics) {
  auto h = harness("LAST_LINK");
  auto bw = h->fire("KIN_BW");
  ASSERT_EQ(bw.size(), 1u);
  EXPECT_EQ(bw[0]["Base.TIP"].as<Mat4>(), Mat4::Identity());
  EXPECT_EQ(bw[0]["Base.V"].as<Mat6>(), Mat6::Identity());
  h->set_value("TIP_F", Vec3(0, 0, -5));
  h->fire("KIN_BW");  // samples the tool wrench
  auto dyn = h->fire("DynBase.FWD");
  EXPECT_EQ(dyn[0]["DynBase.F"].as<Vec3>(), Vec3(0, 0, -5));
}

TEST(ErrorVal, IsTheTrackingReference) {
  auto h = harness("ERROR_VAL");
  Pose actual;
  actual.p = Vec3(0.4, 0.002, 0.1);
  Pose desired;
  desired.p = Vec3(0.5, 0.0, 0.1);
  h->set_value("POSE", actual.matrix());
  h->set_value("XD", desired.matrix());
  h->set_value("LINE_O", Vec3(0, 0, 0.1));
  h->set_value("LINE_D", Vec3(1, 0, 0));
  h->set("PSI", "50.0");
  h->set("NU", "450.0");
  h->set("MAX_SPEED", "100.0");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());  // the gains are taken at INIT
  auto out = h->fire("REQ");
  Waypoint w;
  w.pose = desired;
  w.line_origin = Vec3(0, 0, 0.1);
  w.line_direction = Vec3(1, 0, 0);
  const TrackingReference r = tracking_reference(actual, w, {50.0, 450.0, 100.0});
  EXPECT_EQ(out[0]["XREF"].as<Vec6>(), r.xref);
  EXPECT_EQ(out[0]["E_PERP"].as<Vec3>(), Vec3(0, -0.002, 0));
  // A broken pose upstream commands no motion, and says so.
  Mat4 bad = actual.matrix();
  bad(0, 3) = std::numeric_limits<double>::quiet_NaN();
  h->set_value("POSE", bad);
  auto nan = h->fire("REQ");
  EXPECT_EQ(nan[0]["XREF"].as<Vec6>(), Vec6::Zero());
  EXPECT_TRUE(nan[0]["SATURATED"].as<bool>());
}

TEST(PathPlanner, OneWaypointPerRequestHoldingTheOrientation) {
  auto h = harness("PATH_PLANNER");
  h->set("POINTS", "'0.7 0.3 0.16; -0.3 -0.7 0.16'");
  h->set("DURATIONS", "'1.0'");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  Pose actual{rpy_to_matrix(3.14159, 0.0, 0.3), Vec3(0.7, 0.3, 0.16)};
  h->set_value("POSE", actual.matrix());
  auto path = CartesianPath::line({actual.R, Vec3(0.7, 0.3, 0.16)},
                                  {actual.R, Vec3(-0.3, -0.7, 0.16)}, 1.0);
  for (int k = 0; k < 5; ++k) {
    auto out = h->fire("REQ");
    const Waypoint w = path->at(k * 1e-3);
    EXPECT_EQ(out[0]["XD"].as<Mat4>(), w.pose.matrix()) << k;
    EXPECT_EQ(out[0]["XD_DOT"].as<Vec6>(), w.twist) << k;
  }
}

TEST(ErrorVal, RefusesBadGainsAtInitAndThenCommandsNoMotion) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [port, value, message] :
       {std::tuple{"PSI", nan, "PSI must be finite and not negative"},
        std::tuple{"PSI", -1.0, "PSI must be finite and not negative"},
        std::tuple{"NU", nan, "NU must be finite and not negative"},
        std::tuple{"MAX_SPEED", 0.0, "MAX_SPEED must be finite and positive"},
        std::tuple{"MAX_SPEED", nan, "MAX_SPEED must be finite and positive"}}) {
    auto h = harness("ERROR_VAL");
    h->set(port, rt::Value::of(value));
    auto out = h->fire("INIT");
    ASSERT_EQ(out.size(), 1u);
    EXPECT_FALSE(out[0]["QO"].as<bool>()) << port;
    EXPECT_NE(out[0]["STATUS"].as<std::string>().find(message), std::string::npos)
        << out[0]["STATUS"].as<std::string>();
    Pose desired;
    desired.p = Vec3(0.5, 0, 0.1);
    h->set_value("XD", desired.matrix());
    auto req = h->fire("REQ");
    EXPECT_EQ(req[0]["XREF"].as<Vec6>(), Vec6::Zero()) << port;
  }
}

TEST(PathPlanner, AHoldKeepsTheFlangeWhereItWas) {
  // Not initialised: PATH_PLANNER holds, and ERROR_VAL fed by it commands no motion at the held
  // point and a pull back to it (not towards the base) once the flange has drifted.
  auto plan = harness("PATH_PLANNER");
  auto err = harness("ERROR_VAL");
  ASSERT_TRUE(err->fire("INIT")[0]["QO"].as<bool>());
  const Pose at{rpy_to_matrix(3.14159, 0.0, 0.3), Vec3(0.6, 0.3, 0.16)};
  auto step = [&](const Pose& flange) {
    plan->set_value("POSE", flange.matrix());
    auto w = plan->fire("REQ");
    EXPECT_EQ(w.size(), 1u);
    EXPECT_FALSE(w[0]["QO"].as<bool>());
    EXPECT_NE(w[0]["STATUS"].as<std::string>().find("not initialised; holding"), std::string::npos);
    EXPECT_TRUE(w[0]["FINISHED"].as<bool>());
    err->set_value("POSE", flange.matrix());
    for (const char* port : {"XD", "XD_DOT", "LINE_O", "LINE_D"}) err->set(port, w[0][port]);
    return err->fire("REQ")[0]["XREF"].as<Vec6>();
  };
  EXPECT_LT(step(at).norm(), 1e-12);  // at the held point: stay
  Pose drifted = at;
  drifted.p += Vec3(0.0002, -0.0004, 0.0);  // small enough not to saturate (MAX_SPEED 0.5)
  const Vec6 back = step(drifted);
  const Vec3 to_hold = at.p - drifted.p;
  // The correction points back at the held point (psi + nu times the offset), nothing else.
  EXPECT_LT((back.head<3>() - (50.0 + 450.0) * to_hold).norm(), 1e-9) << back.transpose();
}

TEST(PathPlanner, BadParametersAreNamed) {
  struct Case {
    const char* points;
    const char* durations;
    const char* message;
  };
  for (const Case& c :
       {Case{"'0.7 0.3; 0 0 0'", "'1.0'", "POINTS: '0.7 0.3' has 2 numbers"},
        Case{"'0.7 0.3 x; 0 0 0'", "'1.0'", "POINTS: 'x' is not a finite number"},
        Case{"'0 0 0'", "'1.0'", "at least two points"},
        Case{"'0 0 0; 1 0 0'", "'-1.0'", "duration must be positive"},
        Case{"'0 0 0; 1 0 0; 1 1 0'", "'1.0; 2.0; 3.0'", "3 values for 2 segments"}}) {
    auto h = harness("PATH_PLANNER");
    h->set("POINTS", c.points);
    h->set("DURATIONS", c.durations);
    auto out = h->fire("INIT");
    EXPECT_FALSE(out[0]["QO"].as<bool>()) << c.points;
    EXPECT_NE(out[0]["STATUS"].as<std::string>().find(c.message), std::string::npos)
        << out[0]["STATUS"].as<std::string>();
  }
}

TEST(SimControl, StepsOnlyWhenEveryJointHasWritten) {
  auto chain = load_robot(JB_EXAMPLES_DIR "/robots/scara.urdf");
  ASSERT_TRUE(chain);
  auto arm = SimulatedArm::create(*chain, {});
  ASSERT_TRUE(arm);
  auto h = harness("SIM_CONTROL");
  drive_registry(h->services()).add("sim_test", *arm);
  h->set("DRIVE", "'sim_test'");
  h->set("CYCLES", "2");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  EXPECT_EQ(h->fire("START")[0].event, "CYCLE");
  for (int j = 0; j < 3; ++j) {
    (*arm)->write(j, 0.0);
    EXPECT_TRUE(h->fire("TORQUE").empty()) << j;  // not all four yet
  }
  (*arm)->write(3, 0.0);
  auto next = h->fire("TORQUE");
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].event, "CYCLE");
  EXPECT_EQ((*arm)->steps(), 1);
  for (int j = 0; j < 4; ++j) (*arm)->write(j, 0.0);
  EXPECT_EQ(h->fire("TORQUE")[0].event, "DONE");  // CYCLES = 2
}

TEST(SimControl, PacedCyclesBeginAtTheirTimeNotBefore) {
  // The harness's clock is virtual: a paced cycle whose torques are in begins when the clock
  // reaches k DT, and not a moment before; one whose torques come late begins at once.
  auto chain = load_robot(JB_EXAMPLES_DIR "/robots/scara.urdf");
  ASSERT_TRUE(chain);
  auto arm = SimulatedArm::create(*chain, {});
  ASSERT_TRUE(arm);
  auto h = harness("SIM_CONTROL");
  drive_registry(h->services()).add("paced_test", *arm);
  h->set("DRIVE", "'paced_test'");
  h->set("DT", "T#2ms");
  h->set("CYCLES", "3");
  h->set("PACED", "TRUE");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  auto all_torques = [&] {
    for (int j = 0; j < 4; ++j) (*arm)->write(j, 0.0);
    return h->fire("TORQUE");
  };
  EXPECT_EQ(h->fire("START")[0].event, "CYCLE");  // cycle 1 at t = 0
  EXPECT_TRUE(all_torques().empty());             // stepped; cycle 2 is due at 2 ms
  EXPECT_EQ((*arm)->steps(), 1);
  EXPECT_TRUE(h->advance(rt::Time{1'999'999}).empty());
  auto second = h->advance(rt::Time{1});
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].event, "CYCLE");
  EXPECT_EQ(second[0]["K"].as<std::uint32_t>(), 1u);
  // Late: the torques of cycle 2 come at 5 ms, after cycle 3 was due (4 ms): no wait.
  EXPECT_TRUE(h->advance(rt::Time{3'000'000}).empty());
  auto third = all_torques();
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].event, "CYCLE");
  EXPECT_EQ(all_torques()[0].event, "DONE");
}

TEST(SimControl, MakesTheArmFromItsModel) {
  auto h = harness("SIM_CONTROL");
  h->set("DRIVE", "'from_model'");
  h->set("MODEL", "'" JB_EXAMPLES_DIR "/robots/scara.urdf'");
  h->set("Q0", "'0.1 0.2 0.3 0.1'");
  ASSERT_TRUE(h->fire("INIT")[0]["QO"].as<bool>());
  auto arm = drive_registry(h->services()).find_arm("from_model");
  ASSERT_TRUE(arm);
  EXPECT_DOUBLE_EQ(arm->q()[2], 0.3);
  h->set("Q0", "'0.1 0.2'");
  auto bad = h->fire("INIT");
  EXPECT_FALSE(bad[0]["QO"].as<bool>());
  EXPECT_NE(bad[0]["STATUS"].as<std::string>().find("2 values for a robot of 4 joints"),
            std::string::npos)
      << bad[0]["STATUS"].as<std::string>();
}

}  // namespace
}  // namespace jb::blocks

namespace jb::blocks {
namespace {

TEST(JointBlockTypes, TheTypeFilesInTheRepositoryAreTheBlocksInterfaces) {
  // blocks/joint/types holds an .fbt per C++ block (what `jb types --export` writes, for the
  // 4diac IDE): each must still be the block's interface, with the adapters declared.
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(joint_types_dir())) {
    const std::string name = entry.path().stem().string();
    if (entry.path().extension() != ".fbt" || !joint_block_registry().contains(name)) continue;
    rt::TypeLibrary types;
    types.registry = &joint_block_registry();
    auto tf = rt::load_type_file(entry.path(), types);
    ASSERT_TRUE(tf) << tf.error().message;
    auto made = joint_block_registry().create(name);
    ASSERT_TRUE(made);
    const rt::BlockInterface& ours = (*made)->interface();
    const rt::BlockInterface& file = tf->interface;
    // The adapters' own ports (Plug.Port) are not listed in a type file.
    auto own = [](const auto& ports) {
      std::vector<std::string> out;
      for (const auto& p : ports)
        if (p.name.find('.') == std::string::npos) out.push_back(p.name);
      return out;
    };
    EXPECT_EQ(own(ours.event_inputs), own(file.event_inputs)) << name;
    EXPECT_EQ(own(ours.event_outputs), own(file.event_outputs)) << name;
    EXPECT_EQ(own(ours.data_inputs), own(file.data_inputs)) << name;
    EXPECT_EQ(own(ours.data_outputs), own(file.data_outputs)) << name;
    for (std::size_t i = 0; i < std::min(ours.data_inputs.size(), file.data_inputs.size()); ++i) {
      if (ours.data_inputs[i].name.find('.') != std::string::npos) break;
      EXPECT_EQ(ours.data_inputs[i].type->name(), file.data_inputs[i].type->name()) << name;
      EXPECT_EQ(ours.data_inputs[i].initial, file.data_inputs[i].initial) << name;
    }
    auto adapters = [](const auto& list) {
      std::vector<std::string> out;
      for (const auto& a : list) out.push_back(a.name + ":" + a.adapter_type);
      return out;
    };
    EXPECT_EQ(adapters(ours.plugs), adapters(file.plugs)) << name;
    EXPECT_EQ(adapters(ours.sockets), adapters(file.sockets)) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 13);
}

TEST(ChainDelimiters, FirstLinksTaskMustBeLastLinksInTheFile) {
  auto spec = [](const std::string& first_task, const std::string& last_task,
                 const std::string& connections = "") {
    auto param = [](const std::string& v) {
      return v.empty() ? std::string() : "<Parameter Name=\"TASK\" Value=\"" + v + "\"/>";
    };
    const std::string text =
        "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>\n"
        "<FB Name=\"FIRST\" Type=\"FIRST_LINK\">" +
        param(first_task) +
        "</FB>\n"
        "<FB Name=\"LAST\" Type=\"LAST_LINK\">\n" +
        param(last_task) + "</FB>\n" + connections + "</SubAppNetwork></Application></System>";
    rt::TypeLibrary types;
    types.registry = &joint_block_registry();
    auto s = rt::parse_system(text, "arm.sys", types);
    if (!s) return Result<bool>(Error{"the test's file does not parse: " + s.error().message});
    return check_chain_tasks(*s);
  };
  EXPECT_TRUE(spec("[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]", "[1, 1, 1, 0, 0, 0]"));  // the same values
  EXPECT_TRUE(spec("", ""));                                                  // both at the default
  auto differ = spec("[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]", "[1.0, 1.0, 1.0, 0.01, 0.01, 0.01]");
  ASSERT_FALSE(differ);
  EXPECT_NE(differ.error().message.find("arm.sys:4"), std::string::npos) << differ.error().message;
  EXPECT_NE(differ.error().message.find("LAST_LINK 'LAST'"), std::string::npos);
  EXPECT_NE(differ.error().message.find("FIRST_LINK 'FIRST'"), std::string::npos);
  // One given, the other left at its default (all ones): they differ too.
  EXPECT_FALSE(spec("", "[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]"));
  // A short array keeps the rest of the default, as the runtime applies it: [1, 1, 1] is all
  // ones, the default; and it is not [1, 1, 1, 0, 0, 0].
  EXPECT_TRUE(spec("[1.0, 1.0, 1.0]", ""));
  EXPECT_FALSE(spec("[1.0, 1.0, 1.0]", "[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]"));
  // A TASK that does not parse is named.
  auto bad = spec("[1.0, one]", "");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("block 'FIRST': TASK"), std::string::npos)
      << bad.error().message;
  // One that comes by a connection is known only at run time: not checked.
  EXPECT_TRUE(spec("", "[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]",
                   "<DataConnections><Connection Source=\"X.T\" Destination=\"FIRST.TASK\"/>"
                   "</DataConnections>"));
}

}  // namespace
}  // namespace jb::blocks
