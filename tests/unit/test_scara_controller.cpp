// The joint-module controller end to end: the SCARA application (examples/scara_line.sys) loaded
// through the XML loader, driving Bullet's btMultiBody in torque mode along the paper's line.
// Checks the targets, that the block network computes bit for bit what the robot core's
// functions compute in a plain loop, that RING and FOLDED agree, and the safety behaviour.
#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "external_data.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/tracking.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/scenario/tracking_run.hpp"
#include "jointblocks/sim/bullet_arm.hpp"

namespace jb::scenario {
namespace {

namespace fs = std::filesystem;
using blocks::DriveRegistry;
using blocks::joint_block_registry;
using blocks::joint_types_dir;

fs::path temp_file(const std::string& name) {
  // One folder per process: ctest runs these tests as processes at once, and several write the
  // same run's system file (one could read it half-written by another).
  const fs::path dir = fs::temp_directory_path() / ("jb_test_scara_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The paper's task, run once per test binary with the defaults (nu = 450) and once with nu = 0.
const TrackingRecord& paper_run(double nu) {
  static std::map<double, TrackingRecord> runs;
  auto it = runs.find(nu);
  if (it != runs.end()) return it->second;
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.controller.nu = nu;
  auto r = run_tracking(task, temp_file("scara_nu" + std::to_string(nu) + ".sys"));
  EXPECT_TRUE(r) << r.error().message;
  return runs[nu] = r ? std::move(*r) : TrackingRecord{};
}

/// The SCARA's DH table with one row's limits changed, written to a temporary file.
fs::path scara_table_with(const std::string& limits, const std::string& replacement,
                          const std::string& name) {
  std::string table = read(JB_EXAMPLES_DIR "/robots/scara_dh.csv");
  const auto at = table.find(limits);
  EXPECT_NE(at, std::string::npos) << limits;
  if (at != std::string::npos) table.replace(at, limits.size(), replacement);
  const fs::path file = temp_file(name);
  std::ofstream(file) << table;
  return file;
}

double max_of(const std::vector<double>& v, const std::vector<char>* mask = nullptr,
              bool when = false) {
  double m = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!mask || static_cast<bool>((*mask)[k]) == when) m = std::max(m, v[k]);
  return m;
}

TEST(ControllerSystem, NamesAndStringsRoundTripThroughTheXml) {
  // Whatever the model's names and paths hold, the file says exactly that: a joint named
  // a&b"c' is that joint's comment, a model path with quotes and dollars is that path.
  auto chain = load_robot(JB_EXAMPLES_DIR "/robots/scara_dh.csv");
  ASSERT_TRUE(chain);
  const std::string nasty = "a&b\"c'<d>";
  chain->joint_names[0] = nasty;
  ControllerSystemOptions o;
  o.system = "S";
  o.application = "App";
  o.comment = "made by a test -- with & and <tags>-";
  o.model = "/tmp/it's $5/robot.urdf";
  o.points = {Vec3(0.7, 0.3, 0.16), Vec3(0.6, 0.2, 0.16)};
  const std::string text = controller_system_xml(*chain, o);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto* net = doc.FirstChildElement("System")
                        ->FirstChildElement("Application")
                        ->FirstChildElement("SubAppNetwork");
  std::string comment, model;
  for (auto* fb = net->FirstChildElement("FB"); fb; fb = fb->NextSiblingElement("FB")) {
    if (std::string(fb->Attribute("Name")) == "J1") comment = fb->Attribute("Comment");
    for (auto* p = fb->FirstChildElement("Parameter"); p; p = p->NextSiblingElement("Parameter"))
      if (std::string(p->Attribute("Name")) == "MODEL") model = p->Attribute("Value");
  }
  EXPECT_EQ(comment, "joint " + nasty);
  std::string parsed;
  ASSERT_EQ(rt::find_builtin_type("STRING")->parse(model, &parsed), "") << model;
  EXPECT_EQ(parsed, o.model);
  // And the runtime's loader reads the same file.
  auto spec = rt::parse_system(text, "gen.sys", rt::TypeLibrary{});
  ASSERT_TRUE(spec) << spec.error().message;
}

/// The flange's distance from the straight line through the task's two points, computed here
/// and not by the controller (whose PATH_PLANNER's line a wrong planner would move with it).
std::vector<double> distances_from_the_line(const TrackingRecord& r, const TrackingTask& task) {
  const Vec3 a = task.controller.points.front();
  const Vec3 d = (task.controller.points.back() - a).normalized();
  std::vector<double> out;
  for (const Vec3& x : r.x) out.push_back((x - a - d * d.dot(x - a)).norm());
  return out;
}

TEST(ScaraController, TheExampleIsExactlyWhatTheDemoRuns) {
  // As the demo writes it into examples/: MODEL relative to that folder.
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.system_dir = JB_EXAMPLES_DIR;
  auto prepared = scenario::prepare_controller(task);
  ASSERT_TRUE(prepared) << prepared.error().message;
  EXPECT_EQ(prepared->system_text, read(JB_EXAMPLES_DIR "/scara_line.sys"))
      << "examples/scara_line.sys is out of date: regenerate it with jb demo scara and copy "
         "out/scara/controller.sys";
}

TEST(ScaraController, MeetsThePapersTargetsInTorqueMode) {
  const TrackingRecord& r = paper_run(450.0);
  const TrackingRecord& plain = paper_run(0.0);
  ASSERT_EQ(r.t.size(), 1500u);
  EXPECT_LT(r.start_error, 1e-9);
  // The figures of README.md and docs/results.md, each bound with a margin of about 25 % (the
  // run is deterministic; the margin covers other compilers and libm): where no joint is damped
  // the flange stays within 0.027 mm of the line (the paper's target: 0.1 mm); over the whole
  // run within 0.125 mm.
  const std::vector<double> deviation =
      distances_from_the_line(r, paper_scara_task(JB_EXAMPLES_DIR));
  for (std::size_t k = 0; k < deviation.size(); ++k)
    ASSERT_NEAR(deviation[k], r.deviation[k], 1e-12) << k;  // the recorded one is this one
  const auto undamped = std::count(r.damped.begin(), r.damped.end(), 0);
  EXPECT_GT(undamped, 700);  // 52 % of the cycles (docs/results.md: joint 1 damped 48 %)
  EXPECT_LT(max_of(deviation, &r.damped, false), 0.034e-3);
  EXPECT_LT(max_of(deviation), 0.16e-3);
  // The end is 2.6 mm outside the reach: the final error (2.79 mm) is what the reach allows.
  EXPECT_GT(r.final_error, 2.6e-3);
  EXPECT_LT(r.final_error, 2.9e-3);
  // nu = 450 cuts the maximum deviation 7.7-fold against nu = 0 (the paper's Fig. 3).
  EXPECT_GT(max_of(plain.deviation), 6.0 * max_of(r.deviation));
  // Joint rates bounded by the limits, torques finite and within the effort limits.
  const auto n = static_cast<std::size_t>(r.n);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_LE(std::abs(r.qd[k * n + i]), r.limits[i].velocity) << k << " " << i;
      ASSERT_TRUE(std::isfinite(r.tau[k * n + i]));
      ASSERT_LE(std::abs(r.tau[k * n + i]), r.limits[i].effort);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(r.events.torque_saturations[i], 0);
    EXPECT_EQ(r.events.nonfinite_torques[i], 0);
  }
}

TEST(ScaraController, TheBlockNetworkComputesWhatTheRobotCoreComputes) {
  // The same controller as a plain loop over the robot core's whole-chain functions, against its
  // own Bullet arm: every torque of every cycle must be the same double.
  const TrackingRecord& r = paper_run(450.0);
  const TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  const ControllerSystemOptions& c = task.controller;
  auto controller = load_robot(task.controller_model);
  auto plant = load_robot(task.sim_model);
  ASSERT_TRUE(controller && plant);
  auto arm = BulletArm::create(*plant);
  ASSERT_TRUE(arm);
  const int n = controller->size();
  const auto nn = static_cast<std::size_t>(n);
  std::vector<double> q = r.q0, qd(nn, 0.0), qdot(nn), qdd(nn), tau(nn), previous(nn, 0.0);
  (*arm)->set_state(q, qd);
  (*arm)->get_state(q, qd);
  DpWorkspace dp;
  DynamicsWorkspace dyn;
  const DampingParams damping{c.lambda, c.threshold};
  std::optional<CartesianPath> path;
  const double dt = static_cast<double>(c.dt_ns) / 1e9;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    dp_backward(*controller, q, damping, dp);
    if (!path) {
      const Mat3 R = dp.base_to_tip.R;
      path = CartesianPath::line({R, c.points[0]}, {R, c.points[1]}, c.durations[0]).value();
    }
    const Waypoint w = path->at(static_cast<double>(k) * dt);
    const Twist xref = tracking_reference(dp.base_to_tip, w, {c.psi, c.nu, c.max_speed}).xref;
    dp_forward(*controller, dp, xref, c.iterations, IterationMode::Folded, qdot);
    for (std::size_t i = 0; i < nn; ++i) {
      const double rate = limit_joint_rate(qdot[i], q[i], controller->joints[i].limits).rate;
      qdd[i] = commanded_acceleration(rate, previous[i], qd[i], dt, c.kd);
      previous[i] = rate;
    }
    inverse_dynamics(*controller, q, qd, qdd, c.gravity, tau, dyn);
    for (std::size_t i = 0; i < nn; ++i) {
      ASSERT_EQ(r.tau[k * nn + i], tau[i]) << "cycle " << k << ", joint " << i + 1;
      ASSERT_EQ(r.qd_des[k * nn + i], previous[i]) << "cycle " << k << ", joint " << i + 1;
    }
    (*arm)->set_torques(tau);
    (*arm)->step();
    (*arm)->get_state(q, qd);
  }
}

TEST(ScaraController, RingModeFollowsTheSamePathAsFoldedMode) {
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.controller.mode = "RING";
  auto ring = run_tracking(task, temp_file("scara_ring.sys"));
  ASSERT_TRUE(ring) << ring.error().message;
  const TrackingRecord& folded = paper_run(450.0);
  ASSERT_EQ(ring->t.size(), folded.t.size());
  double dx = 0.0;
  for (std::size_t k = 0; k < folded.t.size(); ++k)
    dx = std::max(dx, (ring->x[k] - folded.x[k]).norm());
  // The two differ by round-off in each cycle, through a closed loop of 1500 cycles.
  EXPECT_LT(dx, 1e-9);
}

// The disturbance of five frozen readings, as measured (4.58 mm at most, 20 cycles beyond the
// healthy run's 0.125 mm), with a margin of about 20 % and 2x.
constexpr std::size_t kRecovery = 100;  // cycles after the fault that may differ from a healthy run
constexpr double kDisturbance = 5.5e-3;  // m
constexpr int kDisturbedCycles = 40;

TEST(ScaraController, ANanFromASensorIsHeldAndNeverReachesTheDrive) {
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.prepare = [](SimulatedArm& arm) { arm.inject_reading_fault(1, 300, 5); };
  auto r = run_tracking(task, temp_file("scara_nan.sys"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->events.nonfinite_readings[1], 5);
  // Not even SET_TORQUE's input saw a NaN (it counts every one it replaces), so none reached
  // the drive either.
  for (int held : r->events.nonfinite_torques) EXPECT_EQ(held, 0);
  for (double tau : r->tau) ASSERT_TRUE(std::isfinite(tau));
  for (const Vec3& x : r->x) ASSERT_TRUE(x.allFinite());
  // Five cycles with the elbow's reading frozen disturb the path, briefly: outside a window
  // after the fault the flange is as close to the line as in the healthy run.
  const std::vector<double> deviation = distances_from_the_line(*r, task);
  const double healthy = max_of(paper_run(450.0).deviation);
  double before = 0.0, after = 0.0, during = 0.0;
  int disturbed = 0;
  for (std::size_t k = 0; k < deviation.size(); ++k) {
    double& span = k < 300 ? before : k < 300 + kRecovery ? during : after;
    span = std::max(span, deviation[k]);
    disturbed += deviation[k] > 1.1 * healthy;
  }
  EXPECT_LE(before, healthy * 1.0000001);
  EXPECT_LT(after, 1.1 * healthy);
  EXPECT_LT(during, kDisturbance);
  EXPECT_LT(disturbed, kDisturbedCycles);
}

TEST(ScaraController, TorquesBeyondTheEffortLimitAreClamped) {
  // The same robot with a weak shoulder drive (25 N m instead of 600).
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.controller_model =
      scara_table_with("-2.9,2.9,12.0,600.0", "-2.9,2.9,12.0,25.0", "scara_weak.csv").string();
  auto r = run_tracking(task, temp_file("scara_weak.sys"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->events.torque_saturations[0], 0);
  const auto n = static_cast<std::size_t>(r->n);
  for (std::size_t k = 0; k < r->t.size(); ++k) ASSERT_LE(std::abs(r->tau[k * n]), 25.0);
}

TEST(ScaraController, AJointAtItsLimitIsHeldThere) {
  // The path needs the elbow at up to 2.39 rad; this one stops at 1.5.
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.controller_model =
      scara_table_with("-2.6,2.6,12.0,150.0", "-1.5,1.5,12.0,150.0", "scara_limited.csv").string();
  auto r = run_tracking(task, temp_file("scara_limited.sys"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->rate_limited[1], 0);
  const auto n = static_cast<std::size_t>(r->n);
  double q2 = 0.0;
  for (std::size_t k = 0; k < r->t.size(); ++k) q2 = std::max(q2, std::abs(r->q[k * n + 1]));
  EXPECT_LT(q2, 1.5 + 0.02);  // at most one cycle's overshoot of the limit
  for (double tau : r->tau) ASSERT_TRUE(std::isfinite(tau));
}

TEST(ScaraController, AWaypointFarOutsideTheWorkspaceSaturatesTheCorrection) {
  TrackingTask task = paper_scara_task(JB_EXAMPLES_DIR);
  task.controller.points.back() = Vec3(1.5, 0.6, 0.16);  // 0.8 m beyond the reach
  auto r = run_tracking(task, temp_file("scara_far.sys"));
  ASSERT_TRUE(r) << r.error().message;
  int saturated = 0;
  for (char s : r->saturated) saturated += s;
  EXPECT_GT(saturated, 0);
  const auto n = static_cast<std::size_t>(r->n);
  for (std::size_t k = 0; k < r->t.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(std::isfinite(r->tau[k * n + i]));
      ASSERT_LE(std::abs(r->qd[k * n + i]), r->limits[i].velocity * 1.01);
    }
  // It stops at the reach, as close as it can.
  EXPECT_NEAR(r->final_position.head<2>().norm(), 0.8, 2e-3);
}

TEST(ScaraController, ABadParameterStopsTheStartAndNamesTheBlock) {
  std::string text = read(JB_EXAMPLES_DIR "/scara_line.sys");
  // Joint 2's link gets a negative mass.
  const std::string j2 = "<FB Name=\"J2\"";
  const auto at = text.find("<Parameter Name=\"MASS\"", text.find(j2));
  ASSERT_NE(at, std::string::npos);
  const auto end = text.find("/>", at);
  text.replace(at, end - at, "<Parameter Name=\"MASS\" Value=\"-3.0\"");
  const fs::path file = temp_file("scara_bad_mass.sys");
  std::ofstream(file) << text;
  auto plant = load_robot(JB_EXAMPLES_DIR "/robots/scara.urdf");
  auto arm = SimulatedArm::create(*plant, {});
  ASSERT_TRUE(arm);
  rt::SystemOptions options;
  options.services = std::make_shared<rt::SystemServices>();
  blocks::drive_registry(*options.services).add("arm", *arm);
  options.registry = &joint_block_registry();
  options.type_path = {joint_types_dir()};
  auto sys = rt::System::load(file, options);
  ASSERT_TRUE(sys) << sys.error().message;
  (*sys)->start_manual();
  EXPECT_EQ((*arm)->steps(), 0);  // the arm never moved
  rt::Block* prm = (*sys)->find("ScaraLine.J2.PRM");
  ASSERT_NE(prm, nullptr);
  const auto& status = *static_cast<const std::string*>(
      prm->data_output_storage(prm->interface().find_data_output("STATUS")));
  EXPECT_NE(status.find("ScaraLine.J2.PRM"), std::string::npos) << status;
  EXPECT_NE(status.find("mass"), std::string::npos) << status;
  (*sys)->stop();
}

TEST(ScaraController, TheSevenAxisArmFromItsUrdf) {
  // The same blocks and generator, nothing specific to the arm: the KUKA iiwa along a line in
  // front of it (FRAMES parameters from the URDF).
  JB_REQUIRE_EXTERNAL("robots/kuka_iiwa/model.urdf");
  TrackingTask task;
  task.controller_model = task.sim_model = test::external("robots/kuka_iiwa/model.urdf");
  // No seed: the start is searched for (the configuration whose rehearsal tracks best).
  task.controller.application = task.controller.system = "Iiwa";
  task.controller.points = {Vec3(0.55, -0.3, 0.45), Vec3(0.45, 0.35, 0.6)};
  task.controller.durations = {1.0};
  auto r = run_tracking(task, temp_file("iiwa.sys"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->n, 7);
  EXPECT_NE(r->system_text.find("KIND\" Value=\"&apos;FRAMES&apos;\""), std::string::npos);
  // Its first joint is damped throughout: joints 2-7 already span the task space, which leaves
  // joint 1's column nothing to add (s_1 = 0). So the whole path is held to 0.1 mm.
  for (std::size_t k = 0; k < r->t.size(); ++k) ASSERT_GT(r->p[k * 7], 0.0) << "cycle " << k;
  EXPECT_LT(max_of(r->deviation), 0.1e-3);
  EXPECT_LT(r->final_error, 0.1e-3);
  for (double tau : r->tau) ASSERT_TRUE(std::isfinite(tau));
}

TEST(ScaraController, TheSevenAxisArmOfTheReadmeFromItsDhTable) {
  // The README's 7-axis example: the project's own iiwa 14 (examples/robots/iiwa14_dh.csv, data
  // sheet limits of 75-135 deg/s), its line in 2 s.
  TrackingTask task;
  task.controller_model = task.sim_model = JB_EXAMPLES_DIR "/robots/iiwa14_dh.csv";
  task.controller.application = task.controller.system = "Iiwa14";
  task.controller.points = {Vec3(0.55, -0.3, 0.45), Vec3(0.45, 0.35, 0.6)};
  task.controller.durations = {2.0};
  auto r = run_tracking(task, temp_file("iiwa14.sys"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->n, 7);
  // docs/results.md: 0.0009 mm from the line, final error 0.0000 mm; bounds with margin.
  EXPECT_LT(max_of(r->deviation), 0.005e-3);
  EXPECT_LT(r->final_error, 0.01e-3);
  for (int limited : r->rate_limited) EXPECT_EQ(limited, 0);
  for (double tau : r->tau) ASSERT_TRUE(std::isfinite(tau));
}

}  // namespace
}  // namespace jb::scenario
