// The distributed inverse kinematics against references this project did not write: Eigen's
// complete orthogonal decomposition (least squares / pseudo-inverse) and finite differences.
#include <gtest/gtest.h>

#include <limits>

#include <Eigen/QR>
#include <numbers>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/joint_transform.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

using test::FrameKind;

Eigen::VectorXd as_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

TEST(BellDamping, ShapeOfTheBell) {
  const DampingParams p{0.5, 0.2};
  EXPECT_DOUBLE_EQ(bell_damping(0.0, p), 0.25);
  EXPECT_NEAR(bell_damping(0.1, p), 0.125, 1e-15);
  EXPECT_EQ(bell_damping(0.2, p), 0.0);
  EXPECT_EQ(bell_damping(1.0, p), 0.0);
  for (double s = 0.0; s < 0.2; s += 0.01) EXPECT_GE(bell_damping(s, p), bell_damping(s + 0.01, p));
  EXPECT_EQ(bell_damping(0.0, DampingParams{0.5, 0.0}), 0.0);  // threshold 0: damping off
}

TEST(Kinematics, BackwardPhaseEndsWithTheForwardKinematics) {
  std::mt19937 rng(1);
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    const Chain c = test::random_chain(6, kind, rng);
    const auto q = test::random_vector(6, rng, 2.0);
    DpWorkspace ws;
    dp_backward(c, q, {}, ws);
    // Reference: the product of 4x4 homogeneous matrices, eq. (1).
    Mat4 T = Mat4::Identity();
    for (int i = 0; i < 6; ++i) T = T * joint_transform(c.joints[i], q[i]).matrix();
    EXPECT_LT((ws.base_to_tip.matrix() - T).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(Kinematics, DhJointMatchesEquation2) {
  const DhParameters dh{0.3, 0.2, 0.5, -0.7};
  const double q = 0.4;
  const Pose A = joint_transform(joint_from_dh(JointType::Revolute, dh), q);
  const double t = dh.theta + q, ca = std::cos(dh.alpha), sa = std::sin(dh.alpha);
  Mat4 ref;
  ref << std::cos(t), -std::sin(t) * ca, std::sin(t) * sa, dh.a * std::cos(t), std::sin(t),
      std::cos(t) * ca, -std::cos(t) * sa, dh.a * std::sin(t), 0, sa, ca, dh.d, 0, 0, 0, 1;
  EXPECT_LT((A.matrix() - ref).cwiseAbs().maxCoeff(), 1e-15);
  // Prismatic: q adds to d.
  const Pose B = joint_transform(joint_from_dh(JointType::Prismatic, dh), q);
  Mat4 ref_b = ref;
  const double tb = dh.theta;
  ref_b << std::cos(tb), -std::sin(tb) * ca, std::sin(tb) * sa, dh.a * std::cos(tb), std::sin(tb),
      std::cos(tb) * ca, -std::cos(tb) * sa, dh.a * std::sin(tb), 0, sa, ca, dh.d + q, 0, 0, 0, 1;
  EXPECT_LT((B.matrix() - ref_b).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Kinematics, JacobianColumnsEqualFiniteDifferencesOfForwardKinematics) {
  std::mt19937 rng(2);
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = 2 + trial % 8;
      const Chain c = test::random_chain(n, kind, rng);
      auto q = test::random_vector(n, rng, 2.0);
      const auto J = jacobian(c, q);
      const double h = 1e-6;
      for (int i = 0; i < n; ++i) {
        auto qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Pose Tp = forward_kinematics(c, qp), Tm = forward_kinematics(c, qm);
        Twist fd;
        fd.head<3>() = (Tp.p - Tm.p) / (2 * h);
        fd.tail<3>() = rotation_log(Tp.R * Tm.R.transpose()) / (2 * h);
        EXPECT_LT((J.col(i) - fd).norm(), 1e-7 * std::max(1.0, fd.norm()))
            << "chain of " << n << ", column " << i;
      }
    }
  }
}

// p = 0 and a full column rank: one pass of the DP is the least-squares solution.
TEST(Kinematics, UndampedDpEqualsLeastSquaresFromCompleteOrthogonalDecomposition) {
  std::mt19937 rng(3);
  int checked = 0;
  for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
    for (int n = 2; n <= 6; ++n) {
      for (int trial = 0; trial < 40; ++trial) {
        const Chain c = test::random_chain(n, kind, rng);
        const auto q = test::random_vector(n, rng, 3.0);
        const auto J = jacobian(c, q);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
        const double cond = svd.singularValues()(0) / svd.singularValues()(n - 1);
        if (!(cond < 1e4)) continue;  // nearly singular: both solvers lose digits
        const Twist x = test::random_twist(rng);
        const Eigen::VectorXd ls = J.completeOrthogonalDecomposition().solve(x);
        for (auto mode : {IterationMode::Ring, IterationMode::Folded}) {
          std::vector<double> qdot(n);
          DpWorkspace ws;
          const Twist residual = dp_solve(c, q, x, DpOptions{1, {}, mode}, qdot, ws);
          EXPECT_LT((as_vector(qdot) - ls).norm(), 1e-9 * std::max(1.0, ls.norm()))
              << "n = " << n << " trial " << trial;
          EXPECT_LT((residual - (x - J * as_vector(qdot))).norm(), 1e-12 * (1 + x.norm()));
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300);
}

// A task of the position alone (V_(n+1) = diag(1, 1, 1, 0, 0, 0)): the DP solves the least
// squares problem of the selected rows, S J qdot = S x, against Eigen; the rows it does not
// select never change a rate; RING and FOLDED agree with damping on.
TEST(Kinematics, ATaskIsTheLeastSquaresOfItsSelectedRows) {
  // The position alone, and the position with one rotation about a flange axis (what --task
  // xyz,rz asks): the rates are Eigen's least-squares solution of the selected rows, and what
  // the unselected rows hold never reaches them.
  std::mt19937 rng(8);
  for (const Vec6& task : {position_task(), (Vec6() << 1, 1, 1, 0, 0, 1).finished(),
                           (Vec6() << 1, 1, 1, 1, 0, 0).finished()}) {
    const Mat6 S = task.asDiagonal();
    const int k = static_cast<int>(task.sum());
    std::vector<int> rows;
    for (int r = 0; r < 6; ++r)
      if (task(r) != 0.0) rows.push_back(r);
    int unique = 0, redundant = 0;
    for (auto kind : {FrameKind::Dh, FrameKind::Urdf}) {
      for (int n = 2; n <= 7; ++n) {
        for (int trial = 0; trial < 30; ++trial) {
          const Chain c = test::random_chain(n, kind, rng);
          const auto q = test::random_vector(n, rng, 3.0);
          // The selection is of the flange frame's components: the oracle works there.
          Mat6 R6 = Mat6::Zero();
          R6.topLeftCorner<3, 3>() = R6.bottomRightCorner<3, 3>() = forward_kinematics(c, q).R;
          const Eigen::MatrixXd JF = R6.transpose() * jacobian(c, q);
          const Eigen::MatrixXd SJ = S * JF;
          Eigen::MatrixXd selected(k, n);
          for (int r = 0; r < k; ++r) selected.row(r) = SJ.row(rows[static_cast<std::size_t>(r)]);
          Eigen::JacobiSVD<Eigen::MatrixXd> svd(selected);
          const int rank = std::min(n, k);
          const double cond = svd.singularValues()(0) / svd.singularValues()(rank - 1);
          if (!(cond < 1e4)) continue;
          const Twist x = test::random_twist(rng);
          std::vector<double> qdot(n), other(n);
          DpWorkspace ws;
          dp_solve(c, q, x, DpOptions{1, {}, IterationMode::Folded, task}, qdot, ws);
          if (n <= k) {
            // One least-squares solution: Eigen's, of the selected rows.
            const Eigen::VectorXd ls =
                SJ.completeOrthogonalDecomposition().solve(S * R6.transpose() * x);
            EXPECT_LT((as_vector(qdot) - ls).norm(), 1e-9 * std::max(1.0, ls.norm()))
                << "task " << task.transpose() << ", n = " << n << " trial " << trial;
            ++unique;
          } else {
            // Redundant for the task: the selected rows are met exactly.
            EXPECT_LT((S * R6.transpose() * (x - jacobian(c, q) * as_vector(qdot))).norm(),
                      1e-9 * (1 + x.norm()))
                << "task " << task.transpose() << ", n = " << n << " trial " << trial;
            ++redundant;
          }
          // Whatever the unselected rows hold, the rates are the same.
          Twist y_flange = R6.transpose() * x;
          const Twist noise = test::random_twist(rng) * 100.0;
          for (int r = 0; r < 6; ++r)
            if (task(r) == 0.0) y_flange(r) = noise(r);
          const Twist y = R6 * y_flange;
          // Exactly so where the selection is closed under rotations of the flange frame (the
          // position: F_0 -> F_n never mixes v and w); with one rotation about a flange axis the
          // noise of the other two reaches it through the rounding of that rotation only,
          // about machine epsilon times its size, amplified by the condition number.
          const bool closed = task.tail<3>().sum() == 0.0 || task.tail<3>().sum() == 3.0;
          const double leak = closed ? 0.0 : 1e-14 * cond * noise.norm();
          dp_solve(c, q, y, DpOptions{1, {}, IterationMode::Folded, task}, other, ws);
          EXPECT_LT((as_vector(qdot) - as_vector(other)).norm(),
                    1e-12 * (1 + as_vector(qdot).norm()) + leak);
          // RING (the full residual returned every pass) and FOLDED give the same rates.
          const DampingParams d{0.2, 0.1};
          std::vector<double> ring(n), folded(n);
          // (From the noisy reference where no rotation mixes it in; else from the plain one,
          // the round-off of twenty passes' rotations of the noise being no test of RING.)
          const Twist& z = closed ? y : x;
          dp_solve(c, q, z, DpOptions{20, d, IterationMode::Ring, task}, ring, ws);
          dp_solve(c, q, z, DpOptions{20, d, IterationMode::Folded, task}, folded, ws);
          EXPECT_LT((as_vector(ring) - as_vector(folded)).norm(),
                    1e-11 * (1 + as_vector(ring).norm()))
              << "task " << task.transpose() << ", n = " << n << " trial " << trial;
        }
      }
    }
    EXPECT_GT(unique, 60) << task.transpose();
    EXPECT_GT(redundant, 100) << task.transpose();
  }
}

TEST(Kinematics, AWeightedTaskIsEigensWeightedLeastSquares) {
  // Weights w over the flange-frame components (--task 1,1,1,0.01,0.01,0.01): the rates
  // minimise |diag(w)^1/2 (x - J qdot)| (Eigen's least squares of the scaled rows); a zero
  // weight's component never reaches them; RING (the true residual every pass) and FOLDED (the
  // series of the residual map, not of V_1 = diag(sqrt w) P) give the same rates.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> log_weight(-3.0, 1.0);
  int unique = 0, redundant = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const int n = 2 + trial % 6;  // 2..7
    const Chain c = test::random_chain(n, trial % 2 ? FrameKind::Dh : FrameKind::Urdf, rng);
    const auto q = test::random_vector(n, rng, 3.0);
    Vec6 w;
    for (int k = 0; k < 6; ++k) w(k) = std::pow(10.0, log_weight(rng));
    if (trial % 3 == 0) w((trial / 3) % 6) = 0.0;  // some with a component not tracked at all
    Mat6 R6 = Mat6::Zero();
    R6.topLeftCorner<3, 3>() = R6.bottomRightCorner<3, 3>() = forward_kinematics(c, q).R;
    const Eigen::MatrixXd JF = R6.transpose() * jacobian(c, q);
    const Mat6 D = w.cwiseSqrt().asDiagonal();
    const Eigen::MatrixXd DJ = D * JF;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(DJ);
    const int rank = std::min(n, static_cast<int>((w.array() > 0.0).count()));
    const double cond = svd.singularValues()(0) / svd.singularValues()(rank - 1);
    if (!(cond < 1e4)) continue;
    const Twist x = test::random_twist(rng);
    std::vector<double> qdot(n);
    DpWorkspace ws;
    dp_solve(c, q, x, DpOptions{1, {}, IterationMode::Folded, w}, qdot, ws);
    if (n <= rank) {
      const Eigen::VectorXd ls = DJ.completeOrthogonalDecomposition().solve(D * R6.transpose() * x);
      EXPECT_LT((as_vector(qdot) - ls).norm(), 1e-9 * std::max(1.0, ls.norm()))
          << "w " << w.transpose() << ", n = " << n << " trial " << trial;
      ++unique;
    } else {
      // Joints to spare: every component of non-zero weight is met exactly.
      EXPECT_LT((D * R6.transpose() * (x - jacobian(c, q) * as_vector(qdot))).norm(),
                1e-9 * (1 + x.norm()))
          << "w " << w.transpose() << ", n = " << n << " trial " << trial;
      ++redundant;
    }
    const DampingParams d{0.2, 0.1};
    std::vector<double> ring(n), folded(n);
    dp_solve(c, q, x, DpOptions{20, d, IterationMode::Ring, w}, ring, ws);
    dp_solve(c, q, x, DpOptions{20, d, IterationMode::Folded, w}, folded, ws);
    EXPECT_LT((as_vector(ring) - as_vector(folded)).norm(), 1e-10 * (1 + as_vector(ring).norm()))
        << "w " << w.transpose() << ", n = " << n << " trial " << trial;
  }
  EXPECT_GT(unique, 60);
  EXPECT_GT(redundant, 20);
  // A weight that is no weight gives no rate.
  const Chain c = test::random_chain(3, FrameKind::Dh, rng);
  std::vector<double> qdot(3);
  DpWorkspace ws;
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    Vec6 w = Vec6::Ones();
    w(4) = bad;
    dp_solve(c, std::vector<double>{0.1, 0.2, 0.3}, Twist::Ones(),
             DpOptions{1, {}, IterationMode::Folded, w}, qdot, ws);
    EXPECT_TRUE(std::isnan(qdot[0])) << bad;
  }
}

// The DP's pass is linear in its input; so is the pseudo-inverse: more iterations with p = 0
// change nothing.
TEST(Kinematics, UndampedIterationsDoNotChangeTheLeastSquaresSolution) {
  std::mt19937 rng(4);
  const Chain c = test::random_chain(4, FrameKind::Urdf, rng);
  const auto q = test::random_vector(4, rng);
  const Twist x = test::random_twist(rng);
  DpWorkspace ws;
  std::vector<double> one(4), many(4);
  dp_solve(c, q, x, DpOptions{1, {}, IterationMode::Ring}, one, ws);
  dp_solve(c, q, x, DpOptions{50, {}, IterationMode::Ring}, many, ws);
  EXPECT_LT((as_vector(one) - as_vector(many)).norm(), 1e-10 * as_vector(one).norm());
}

// Redundant chains with the bell damping on: the residual after M iterations is V_1^M xref
// and it shrinks geometrically until it reaches 1e-9 of |xref|.
TEST(Kinematics, RedundantDampedResidualIsV1PowerMAndConverges) {
  std::mt19937 rng(5);
  int checked = 0;
  for (int n = 7; n <= 12; ++n) {
    for (int trial = 0; trial < 5; ++trial) {
      const Chain c = test::random_chain(n, FrameKind::Urdf, rng, 0.1);
      const auto q = test::random_vector(n, rng, 3.0);
      const auto J = jacobian(c, q);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      if (svd.singularValues()(5) < 1e-2) continue;  // keep xref reachable
      const Twist x = test::random_twist(rng);
      const DpOptions base{1, DampingParams{0.3, 0.2}, IterationMode::Ring};
      DpWorkspace ws;
      dp_backward(c, q, base.damping, ws);
      int damped = 0;
      for (int i = 0; i < n; ++i) damped += ws.joints[i].damping > 0 ? 1 : 0;
      EXPECT_GT(damped, 0) << "the damping is meant to be active here";

      Mat6 Vm = Mat6::Identity();
      double previous = x.norm();
      int reached = -1;
      for (int M = 1; M <= 4000; ++M) {
        Vm = ws.V1_in_base() * Vm;
        if (M != 1 && M != 2 && M != 5 && M % 25 != 0) continue;
        std::vector<double> qdot(n);
        const Twist r = dp_forward(c, ws, x, M, IterationMode::Ring, qdot);
        const Twist r_true = x - J * as_vector(qdot);
        ASSERT_LT((r - r_true).norm(), 1e-9 * x.norm());
        ASSERT_LT((r - Vm * x).norm(), 1e-9 * x.norm() + 1e-9 * r.norm()) << "M = " << M;
        EXPECT_LE(r.norm(), previous * (1 + 1e-9)) << "n = " << n << " M = " << M;
        previous = r.norm();
        if (r.norm() < 1e-9 * x.norm()) {
          reached = M;
          break;
        }
      }
      EXPECT_GT(reached, 0) << "n = " << n << ": residual " << previous << " after 4000 iterations";
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);  // of 30 trials; the rest were near-singular draws, skipped
}

TEST(Kinematics, RingModeEqualsFoldedModeWithDamping) {
  std::mt19937 rng(6);
  const auto scara = load_robot(test::examples("robots/scara.urdf"));
  ASSERT_TRUE(scara) << scara.error().message;
  std::vector<Chain> chains = {*scara};
  for (int n = 3; n <= 9; n += 3) chains.push_back(test::random_chain(n, FrameKind::Urdf, rng));
  for (const Chain& c : chains) {
    for (int trial = 0; trial < 10; ++trial) {
      auto q = test::random_vector(c.size(), rng, 2.0);
      if (&c == &chains[0]) q[1] = 1e-3 * (trial + 1);  // SCARA near the stretched singularity
      const Twist x = test::random_twist(rng);
      for (int M : {1, 2, 20, 100}) {
        std::vector<double> ring(c.size()), folded(c.size());
        DpWorkspace ws;
        const DampingParams d{0.2, 0.1};
        const Twist r1 = dp_solve(c, q, x, DpOptions{M, d, IterationMode::Ring}, ring, ws);
        const Twist r2 = dp_solve(c, q, x, DpOptions{M, d, IterationMode::Folded}, folded, ws);
        const double scale = as_vector(ring).norm();
        EXPECT_LE((as_vector(ring) - as_vector(folded)).norm(), 1e-12 * scale)
            << c.name << " M = " << M;
        EXPECT_LE((r1 - r2).norm(), 1e-12 * std::max(x.norm(), scale));
      }
    }
  }
}

TEST(Kinematics, DampingBoundsJointRatesAtTheStretchedScaraSingularity) {
  const auto c = load_robot(test::examples("robots/scara.urdf"));
  ASSERT_TRUE(c);
  // Stretched arm (q2 = 0) with a radial velocity request: undamped, the elbow rate diverges.
  const std::vector<double> q = {0.0, 1e-6, 0.0, 0.24};
  Twist x = Twist::Zero();
  x(0) = 0.1;
  std::vector<double> undamped(4), damped(4);
  DpWorkspace ws;
  dp_solve(*c, q, x, DpOptions{20, {}, IterationMode::Folded}, undamped, ws);
  dp_solve(*c, q, x, DpOptions{20, DampingParams{0.1, 0.05}, IterationMode::Folded}, damped, ws);
  EXPECT_GT(std::abs(undamped[1]), 1e3);
  EXPECT_LT(std::abs(damped[1]), 10.0);
  EXPECT_GT(ws.joints[0].damping + ws.joints[1].damping, 0.0);
}

TEST(PoseError, ZeroForEqualPosesAndTheRotationVectorOtherwise) {
  Pose a;
  a.R = rpy_to_matrix(0.1, -0.4, 2.0);
  a.p = Vec3(1, 2, 3);
  EXPECT_LT(pose_error(a, a).norm(), 1e-15);
  Pose b = a;
  b.p += Vec3(0.1, -0.2, 0.3);
  const Vec3 w = Vec3(0.3, -0.2, 0.5);
  b.R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * a.R;
  const Twist e = pose_error(a, b);
  EXPECT_LT((e.head<3>() - Vec3(0.1, -0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT((e.tail<3>() - w).norm(), 1e-14);
  // Near pi the rotation vector keeps its length.
  const Vec3 axis = Vec3(1, 2, -1).normalized();
  b.R = Eigen::AngleAxisd(std::numbers::pi - 1e-9, axis).toRotationMatrix() * a.R;
  EXPECT_NEAR(pose_error(a, b).tail<3>().norm(), std::numbers::pi - 1e-9, 1e-12);
}

TEST(FoldedReference, IsTheGeometricSeries) {
  std::mt19937 rng(7);
  Mat6 V = Mat6::Random() * 0.3;
  const Twist x = test::random_twist(rng);
  Mat6 S = Mat6::Zero(), P = Mat6::Identity();
  for (int k = 0; k < 30; ++k) {
    S += P;
    P = V * P;
  }
  EXPECT_LT((folded_reference(V, x, 30) - S * x).norm(), 1e-13);
  EXPECT_EQ(folded_reference(V, x, 1), x);
  // Above the crossover the series is summed by doubling: every M up to 300 against the sum.
  S.setZero();
  P.setIdentity();
  for (int M = 1; M <= 300; ++M) {
    S += P;
    P = V * P;
    EXPECT_LT((folded_reference(V, x, M) - S * x).norm(), 1e-13 * (S * x).norm()) << "M = " << M;
  }
}

}  // namespace
}  // namespace jb
