// Speed of the robot core's per-joint steps and of the whole torque cycle, for the SCARA and a
// 7-DOF arm (the KUKA iiwa 14 of examples/robots/iiwa14_dh.csv), next to DART's inverse dynamics
// measured in the same run.
//
//   build/bin/bench_robot --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/joint_transform.hpp"
#include "jointblocks/robot/kinematics_steps.hpp"
#ifdef JB_HAVE_DART
#include "dart_chain.hpp"
#endif

namespace jb {
namespace {

const Chain& robot(int which) {
  static const Chain scara = *load_robot(std::string(JB_EXAMPLES_DIR) + "/robots/scara.urdf");
  static const Chain iiwa = *load_robot(std::string(JB_EXAMPLES_DIR) + "/robots/iiwa14_dh.csv");
  return which == 0 ? scara : iiwa;
}
const char* robot_name(int which) {
  return which == 0 ? "scara" : "iiwa14";
}

struct State {
  std::vector<double> q, qd, qdd, qdot, tau;
  Twist xref;
  explicit State(int n) : q(n), qd(n), qdd(n), qdot(n), tau(n) {
    for (int i = 0; i < n; ++i) {
      q[i] = 0.3 + 0.1 * i;
      qd[i] = 0.2 - 0.05 * i;
      qdd[i] = 1.0 + 0.1 * i;
    }
    xref << 0.1, -0.2, 0.05, 0.0, 0.0, 0.1;
  }
};

const DampingParams kDamping{0.1, 0.05};

void BM_KinematicsBackwardPhase(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  st.SetLabel(robot_name(static_cast<int>(st.range(0))));
  State s(c.size());
  auto ws = std::make_unique<DpWorkspace>();
  for (auto _ : st) {
    dp_backward(c, s.q, kDamping, *ws);
    benchmark::DoNotOptimize(ws->V1.data());
    benchmark::ClobberMemory();
  }
}

void BM_KinematicsForwardPass(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  st.SetLabel(robot_name(static_cast<int>(st.range(0))));
  State s(c.size());
  auto ws = std::make_unique<DpWorkspace>();
  dp_backward(c, s.q, kDamping, *ws);
  for (auto _ : st) {
    Twist eps = s.xref;
    for (int i = 0; i < c.size(); ++i) eps = kinematics_forward_step(ws->joints[i], eps, s.qdot[i]);
    benchmark::DoNotOptimize(eps.data());
    benchmark::ClobberMemory();
  }
}

/// The same pass with each joint's forward map formed (as ring mode does for M > 2).
void BM_KinematicsForwardPassMapped(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  st.SetLabel(robot_name(static_cast<int>(st.range(0))));
  State s(c.size());
  auto ws = std::make_unique<DpWorkspace>();
  dp_backward(c, s.q, kDamping, *ws);
  for (int i = 0; i < c.size(); ++i) prepare_forward_map(ws->joints[i]);
  for (auto _ : st) {
    Twist eps = s.xref;
    for (int i = 0; i < c.size(); ++i) eps = kinematics_forward_step(ws->joints[i], eps, s.qdot[i]);
    benchmark::DoNotOptimize(eps.data());
    benchmark::ClobberMemory();
  }
}

void BM_FoldedStart(benchmark::State& st) {
  const Chain& c = robot(0);
  State s(c.size());
  auto ws = std::make_unique<DpWorkspace>();
  dp_backward(c, s.q, kDamping, *ws);
  const int M = static_cast<int>(st.range(0));
  for (auto _ : st) {
    Twist x = folded_reference_in_base(ws->V1, ws->base_to_tip.R, s.xref, M);
    benchmark::DoNotOptimize(x.data());
  }
}

void BM_Rne(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  st.SetLabel(robot_name(static_cast<int>(st.range(0))));
  State s(c.size());
  const Vec3 g(0, 0, -9.81);
  auto dyn = std::make_unique<DynamicsWorkspace>();
  for (auto _ : st) {
    inverse_dynamics(c, s.q, s.qd, s.qdd, g, s.tau, *dyn);
    benchmark::DoNotOptimize(s.tau.data());
    benchmark::ClobberMemory();
  }
}

/// One control cycle of the paper's controller, run joint by joint with the per-joint steps as
/// the joint modules run them: GetAngle has given q_i; each joint computes its own A_i(q_i) once
/// (Kinematics and Dynamics of one joint share it); backward phase; pose error and reference
/// twist at joint 1; M forward iterations (ring, or folded from S_M xref); desired
/// accelerations; RNE forward and backward.
void BM_TorqueCycle(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  const int n = c.size();
  const int M = static_cast<int>(st.range(1));
  const auto mode = st.range(2) == 0 ? IterationMode::Ring : IterationMode::Folded;
  st.SetLabel(std::string(robot_name(static_cast<int>(st.range(0)))) + " M=" + std::to_string(M) +
              (mode == IterationMode::Ring ? " ring" : " folded"));
  State s(n);
  auto ws = std::make_unique<DpWorkspace>();
  auto dyn = std::make_unique<DynamicsWorkspace>();
  Pose target = forward_kinematics(c, s.q);
  target.p += Vec3(0.001, -0.001, 0.0005);
  const Vec3 g(0, 0, -9.81);
  const double psi = 50.0, dt = 1e-3;
  KinematicsBackwardMessage msg[2];
  for (auto _ : st) {
    // Backward phase, joint n .. 1.
    msg[0] = KinematicsBackwardMessage{};
    int cur = 0;
    for (int i = n - 1; i >= 0; --i) {
      const JointModel& j = c.joints[i];
      kinematics_backward_step(j, joint_transform(j, s.q[i]), kDamping, msg[cur], msg[1 - cur],
                               ws->joints[i]);
      cur = 1 - cur;
    }
    ws->base_to_tip = msg[cur].tip;
    ws->V1 = msg[cur].V;
    // ErrorVal and FirstLink, then the forward iterations.
    const Twist xref = s.xref + psi * pose_error(ws->base_to_tip, target);
    dp_forward(c, *ws, xref, M, mode, s.qdot);
    // Dynamics: RNE on the desired rates, each joint with the A_i it already has.
    LinkMotion motion = base_motion(g);
    for (int i = 0; i < n; ++i) {
      s.qdd[i] = (s.qdot[i] - s.qd[i]) / dt;
      motion = rne_forward_step(c.joints[i], ws->joints[i].A, s.qdot[i], s.qdd[i], motion,
                                dyn->joints[i]);
    }
    Wrench w;
    for (int i = n - 1; i >= 0; --i)
      w = rne_backward_step(c.joints[i], dyn->joints[i], w, s.tau[i]);
    benchmark::DoNotOptimize(s.tau.data());
    benchmark::ClobberMemory();
  }
}

BENCHMARK(BM_KinematicsBackwardPhase)->Arg(0)->Arg(1);
BENCHMARK(BM_KinematicsForwardPass)->Arg(0)->Arg(1);
BENCHMARK(BM_KinematicsForwardPassMapped)->Arg(0)->Arg(1);
BENCHMARK(BM_FoldedStart)->Arg(20)->Arg(32)->Arg(48)->Arg(64)->Arg(100);
BENCHMARK(BM_Rne)->Arg(0)->Arg(1);
BENCHMARK(BM_TorqueCycle)->ArgsProduct({{0, 1}, {20, 100}, {0, 1}});

#ifdef JB_HAVE_DART
void BM_DartInverseDynamics(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  st.SetLabel(robot_name(static_cast<int>(st.range(0))));
  State s(c.size());
  auto skel = test::make_dart_skeleton(c, Vec3(0, 0, -9.81));
  const int n = c.size();
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), n);
  const Eigen::VectorXd qd = Eigen::Map<const Eigen::VectorXd>(s.qd.data(), n);
  const Eigen::VectorXd qdd = Eigen::Map<const Eigen::VectorXd>(s.qdd.data(), n);
  for (auto _ : st) {
    // Setting the state is part of the cost: DART caches kinematics per state.
    skel->setPositions(q);
    skel->setVelocities(qd);
    skel->setAccelerations(qdd);
    skel->computeInverseDynamics();
    double f = skel->getForce(0);  // not getForces(): see test_dart_oracle.cpp
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_DartInverseDynamics)->Arg(0)->Arg(1);
#endif

}  // namespace
}  // namespace jb
