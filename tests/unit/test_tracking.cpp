// The laws around the distributed algorithms: time laws and straight-line paths (against finite
// differences of themselves), the tracking reference of eq. (8)/(10), the joint-rate limits and
// the start-configuration search.
#include <gtest/gtest.h>

#include <cmath>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/tracking.hpp"

namespace jb {
namespace {

class TimeLaws : public ::testing::TestWithParam<TimeLaw> {};

TEST_P(TimeLaws, DerivativesAreThoseOfTheLaw) {
  const double h = 1e-6;
  for (double u = 0.01; u < 1.0; u += 0.0731) {
    const auto a = evaluate_time_law(GetParam(), u - h);
    const auto b = evaluate_time_law(GetParam(), u + h);
    const auto m = evaluate_time_law(GetParam(), u);
    EXPECT_NEAR(m.ds, (b.s - a.s) / (2 * h), 1e-6) << u;
    EXPECT_NEAR(m.dds, (b.ds - a.ds) / (2 * h), 1e-5) << u;
  }
  EXPECT_DOUBLE_EQ(evaluate_time_law(GetParam(), 0.0).s, 0.0);
  EXPECT_DOUBLE_EQ(evaluate_time_law(GetParam(), 1.0).s, 1.0);
}

INSTANTIATE_TEST_SUITE_P(All, TimeLaws,
                         ::testing::Values(TimeLaw::Quintic, TimeLaw::Cosine, TimeLaw::Linear));

TEST(TimeLaws, SmoothLawsStartAndEndAtRest) {
  for (TimeLaw law : {TimeLaw::Quintic, TimeLaw::Cosine}) {
    EXPECT_NEAR(evaluate_time_law(law, 1e-9).ds, 0.0, 1e-6);
    EXPECT_NEAR(evaluate_time_law(law, 1.0 - 1e-9).ds, 0.0, 1e-6);
  }
  // The quintic also starts without an acceleration step.
  EXPECT_NEAR(evaluate_time_law(TimeLaw::Quintic, 1e-9).dds, 0.0, 1e-6);
  EXPECT_NEAR(evaluate_time_law(TimeLaw::Quintic, 1.0 - 1e-9).dds, 0.0, 1e-6);
}

Pose pose_at(const Vec3& p, const Mat3& R) {
  return {R, p};
}

TEST(CartesianPath, WaypointTwistIsTheRateOfItsPose) {
  const Pose a = pose_at({0.7, 0.3, 0.2}, rpy_to_matrix(0.1, -0.2, 0.3));
  const Pose b = pose_at({-0.3, -0.7, 0.4}, rpy_to_matrix(-0.4, 0.5, 2.0));
  const Pose c = pose_at({0.1, 0.1, 0.1}, rpy_to_matrix(0.0, 0.0, 0.0));
  auto path = CartesianPath::create({{a, b, 1.0, TimeLaw::Quintic}, {b, c, 0.5, TimeLaw::Cosine}});
  ASSERT_TRUE(path) << path.error().message;
  EXPECT_DOUBLE_EQ(path->duration(), 1.5);
  const double h = 1e-6;
  for (double t = 0.05; t < 1.5; t += 0.113) {
    const Waypoint w = path->at(t);
    const Waypoint w0 = path->at(t - h);
    const Waypoint w1 = path->at(t + h);
    const Vec3 v = (w1.pose.p - w0.pose.p) / (2 * h);
    const Vec3 omega = rotation_log(w1.pose.R * w0.pose.R.transpose()) / (2 * h);
    EXPECT_NEAR((w.twist.head<3>() - v).norm(), 0.0, 1e-6) << t;
    EXPECT_NEAR((w.twist.tail<3>() - omega).norm(), 0.0, 1e-6) << t;
    // On the segment it is in (a to b for t < 1, b to c after), and the line it reports is
    // that segment's.
    const Vec3 from = t < 1.0 ? a.p : b.p, to = t < 1.0 ? b.p : c.p;
    const Vec3 d = (to - from).normalized();
    const Vec3 off = w.pose.p - from;
    EXPECT_NEAR((off - d * d.dot(off)).norm(), 0.0, 1e-12) << t;
    EXPECT_GE(d.dot(off), -1e-12) << t;
    EXPECT_LE(d.dot(off), (to - from).norm() + 1e-12) << t;
    EXPECT_NEAR((w.line_origin - from).norm(), 0.0, 1e-15) << t;
    EXPECT_NEAR((w.line_direction - d).norm(), 0.0, 1e-15) << t;
  }
  EXPECT_NEAR((path->at(0.0).pose.p - a.p).norm(), 0.0, 1e-15);
  EXPECT_NEAR((path->at(1.0).pose.R - b.R).norm(), 0.0, 1e-12);
  const Waypoint end = path->at(2.0);
  EXPECT_TRUE(end.finished);
  EXPECT_NEAR((end.pose.p - c.p).norm(), 0.0, 1e-15);
  EXPECT_EQ(end.twist.norm(), 0.0);
}

TEST(CartesianPath, BadSegmentsAreNamed) {
  const Pose a = pose_at({0, 0, 0}, Mat3::Identity());
  const Pose b = pose_at({1, 0, 0}, Mat3::Identity());
  auto r = CartesianPath::create({{a, b, -1.0, TimeLaw::Quintic}});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("segment 1: duration"), std::string::npos) << r.error().message;
  r = CartesianPath::create({{a, b, 1.0, TimeLaw::Quintic}, {a, b, 1.0, TimeLaw::Quintic}});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("segment 2: does not start where segment 1 ends"),
            std::string::npos)
      << r.error().message;
  Pose bad = b;
  bad.p.x() = std::nan("");
  EXPECT_FALSE(CartesianPath::create({{a, bad, 1.0, TimeLaw::Quintic}}));
}

TEST(CartesianPath, HoldingAnOrientationInPlaceEqualsCreatingWithIt) {
  // PATH_PLANNER builds its path at INIT and sets the flange's orientation at the first request:
  // the result must be the path created with that orientation, bit for bit.
  const Mat3 R = rpy_to_matrix(3.14159, 0.0, 0.3);
  const Vec3 p0(0.7, 0.3, 0.16), p1(0.2, -0.4, 0.16), p2(-0.3, -0.7, 0.2);
  auto held = CartesianPath::create(
      {{pose_at(p0, Mat3::Identity()), pose_at(p1, Mat3::Identity()), 0.6, TimeLaw::Quintic},
       {pose_at(p1, Mat3::Identity()), pose_at(p2, Mat3::Identity()), 0.4, TimeLaw::Cosine}});
  auto made = CartesianPath::create({{pose_at(p0, R), pose_at(p1, R), 0.6, TimeLaw::Quintic},
                                     {pose_at(p1, R), pose_at(p2, R), 0.4, TimeLaw::Cosine}});
  ASSERT_TRUE(held && made);
  ASSERT_TRUE(held->hold_orientation(R));
  for (double t = -0.01; t < 1.02; t += 0.01) {
    const Waypoint a = held->at(t), b = made->at(t);
    EXPECT_EQ(a.pose.matrix(), b.pose.matrix()) << t;
    EXPECT_EQ(a.twist, b.twist) << t;
    EXPECT_EQ(a.line_direction, b.line_direction) << t;
  }
  Mat3 sheared = R;
  sheared(0, 1) += 0.1;
  EXPECT_FALSE(held->hold_orientation(sheared));
  EXPECT_EQ(held->at(0.5).pose.matrix(), made->at(0.5).pose.matrix());  // unchanged
}

TEST(Tracking, OrthogonalErrorIsTheOffsetAcrossTheLine) {
  Waypoint w;
  w.pose.p = Vec3(0.5, 0.0, 0.0);
  w.line_origin = Vec3::Zero();
  w.line_direction = Vec3::UnitX();
  w.twist << 0.3, 0, 0, 0, 0, 0;
  Pose actual;
  actual.p = Vec3(0.4, 0.002, -0.001);  // behind the waypoint and off the line
  TrackingGains g{50.0, 0.0, 0.0};
  const TrackingReference r0 = tracking_reference(actual, w, g);
  EXPECT_NEAR((r0.orthogonal_error - Vec3(0, -0.002, 0.001)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r0.xref.head<3>() - (w.twist.head<3>() + 50.0 * (w.pose.p - actual.p))).norm(), 0.0,
              1e-14);
  g.nu = 450.0;
  const TrackingReference r1 = tracking_reference(actual, w, g);
  // nu adds only across the line: the component along it is unchanged.
  EXPECT_DOUBLE_EQ(r1.xref(0), r0.xref(0));
  EXPECT_NEAR(r1.xref(1) - r0.xref(1), 450.0 * -0.002, 1e-12);
  EXPECT_NEAR(distance_from_line(actual.p, w), std::hypot(0.002, 0.001), 1e-15);
}

TEST(Tracking, AnUnreachableWaypointIsSaturated) {
  Waypoint w;
  w.pose.p = Vec3(10.0, 0.0, 0.0);
  w.line_direction = Vec3::UnitX();
  const TrackingReference r = tracking_reference(Pose{}, w, {50.0, 450.0, 0.5});
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.xref.head<3>().norm(), 0.5, 1e-12);
}

TEST(Tracking, JointRateLimits) {
  const JointLimits l{-1.0, 1.0, 2.0, 10.0};
  EXPECT_EQ(limit_joint_rate(1.5, 0.0, l).rate, 1.5);
  EXPECT_FALSE(limit_joint_rate(1.5, 0.0, l).limited);
  EXPECT_EQ(limit_joint_rate(3.0, 0.0, l).rate, 2.0);
  EXPECT_EQ(limit_joint_rate(-3.0, 0.0, l).rate, -2.0);
  EXPECT_TRUE(limit_joint_rate(-3.0, 0.0, l).limited);
  // At a limit: no further out, back in is fine.
  EXPECT_EQ(limit_joint_rate(0.5, 1.0, l).rate, 0.0);
  EXPECT_EQ(limit_joint_rate(-0.5, 1.0, l).rate, -0.5);
  EXPECT_EQ(limit_joint_rate(-0.5, -1.2, l).rate, 0.0);
  // Near one: braking, at most the rate that reaches it in the horizon (20 ms).
  EXPECT_DOUBLE_EQ(limit_joint_rate(2.0, 0.99, l).rate, 0.01 / 0.02);
  EXPECT_TRUE(limit_joint_rate(2.0, 0.99, l).limited);
  EXPECT_EQ(limit_joint_rate(-2.0, 0.99, l).rate, -2.0);
}

TEST(Tracking, CommandedAccelerationReachesTheRateInOneStepAtKdOneOverDt) {
  const double dt = 1e-3;
  // qd_{k+1} = qd + dt qdd = qd_des + (qd_des - qd_des_prev): the desired rate plus its trend.
  const double qdd = commanded_acceleration(1.0, 0.9, 0.7, dt, 1.0 / dt);
  EXPECT_NEAR(0.7 + dt * qdd, 1.0 + (1.0 - 0.9), 1e-12);
}

TEST(SolvePose, ReachesAPoseOfTheScara) {
  auto chain = load_robot(JB_EXAMPLES_DIR "/robots/scara.urdf");
  ASSERT_TRUE(chain) << chain.error().message;
  const std::vector<double> seed = {0.3, 0.5, 0.0, 0.2};
  Pose target = forward_kinematics(*chain, seed);
  target.p = Vec3(0.738, 0.307, 0.160);  // 0.7 mm inside the reach
  const PoseSolution s = solve_pose(*chain, target, seed);
  EXPECT_LT(s.position_error, 1e-9);
  EXPECT_LT(s.orientation_error, 1e-9);
  EXPECT_NEAR((forward_kinematics(*chain, s.q).p - target.p).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace jb
