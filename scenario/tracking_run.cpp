#include "jointblocks/scenario/tracking_run.hpp"

#include "lockstep_devices.hpp"
#include "simulator_device.hpp"
#include "tracking_record.hpp"

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include <unistd.h>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/remote_drive.hpp"
#include "jointblocks/common/child_process.hpp"
#include "jointblocks/common/realtime.hpp"
#include "jointblocks/dds/dds_transport.hpp"
#include "jointblocks/dds/presence.hpp"
#include "jointblocks/distributed/device_outcome.hpp"
#include "jointblocks/distributed/joint_state_feed.hpp"
#include "jointblocks/distributed/peer_watch.hpp"
#include "jointblocks/distributed/start_barrier.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/task_space.hpp"
#include "jointblocks/robot/tracking.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"

namespace jb::scenario {

using blocks::DriveRegistry;
using blocks::joint_block_registry;
using blocks::joint_types_dir;

namespace {

/// The largest position error of a kinematic rehearsal of the path from q0 (the same DP,
/// tracking law and rate limits, integrated without dynamics): how well a start suits the path.
double rehearse(const Chain& chain, std::span<const double> q0, const ControllerSystemOptions& c,
                double duration) {
  const auto n = static_cast<std::size_t>(chain.size());
  std::vector<double> q(q0.begin(), q0.end()), qdot(n);
  const Mat3 R = forward_kinematics(chain, q).R;
  std::vector<PathSegment> segments;
  for (std::size_t s = 0; s + 1 < c.points.size(); ++s)
    segments.push_back({{R, c.points[s]},
                        {R, c.points[s + 1]},
                        c.durations.size() == 1 ? c.durations[0] : c.durations[s],
                        TimeLaw::Quintic});
  auto path = CartesianPath::create(segments);
  if (!path) return std::numeric_limits<double>::infinity();
  DpWorkspace ws;
  const double dt = static_cast<double>(c.dt_ns) / 1e9;
  double worst = 0.0;
  for (double t = 0.0; t <= duration; t += dt) {
    dp_backward(chain, q, {c.lambda, c.threshold}, ws, c.task);
    const Waypoint w = path->at(t);
    worst = std::max(worst, (ws.base_to_tip.p - w.pose.p).norm());
    const Twist xref = tracking_reference(ws.base_to_tip, w, {c.psi, c.nu, c.max_speed}).xref;
    dp_forward(chain, ws, xref, c.iterations, IterationMode::Folded, qdot);
    for (std::size_t i = 0; i < n; ++i)
      q[i] += dt * limit_joint_rate(qdot[i], q[i], chain.joints[i].limits).rate;
  }
  return worst;
}

}  // namespace

namespace {

/// The start: the path's first point, at rest; from the seed if there is one, else the best of
/// starts found from spread-out seeds.
Result<PoseSolution> choose_start(const TrackingTask& task, const Chain& sim_chain,
                                  const Chain& controller_chain, const ControllerSystemOptions& c,
                                  double duration) {
  // In the orientation of the seed if it can be, else in whatever orientation reaches it.
  auto start_at = [&](std::span<const double> seed) {
    Pose start = forward_kinematics(sim_chain, seed);
    start.p = c.points.front();
    PoseSolution s = solve_pose(sim_chain, start, seed);
    if (!(s.position_error < 1e-6 && s.orientation_error < 1e-6))
      s = solve_pose(sim_chain, start, seed, 500, /*position_only=*/true);
    return s;
  };
  PoseSolution q0;
  if (!task.start.empty()) {
    // Given: checked, never moved (a re-formed arm starts exactly where it was held).
    q0.q = task.start;
    q0.position_error = (forward_kinematics(sim_chain, q0.q).p - c.points.front()).norm();
    if (!(q0.position_error < 1e-6))
      return Error{"the start given puts the flange " + std::to_string(q0.position_error * 1e3) +
                   " mm from the path's first point"};
  } else if (!task.seed.empty()) {
    q0 = start_at(task.seed);
  } else {
    // No seed: among starts found from spread-out seeds, the one whose kinematic rehearsal of
    // the path tracks it best (then the one farthest from a singularity).
    std::mt19937 random(7);
    int outside_limits = 0;  // starts that reach the first point, but not the rest
    double best = -1.0;
    double best_error = std::numeric_limits<double>::infinity();
    for (int trial = 0; trial < 32; ++trial) {
      std::vector<double> seed;
      for (const auto& j : sim_chain.joints) {
        const double lo = std::isfinite(j.limits.lower) ? j.limits.lower : -3.14;
        const double hi = std::isfinite(j.limits.upper) ? j.limits.upper : 3.14;
        seed.push_back(std::uniform_real_distribution<double>(lo, hi)(random));
      }
      PoseSolution s = start_at(seed);
      if (!(s.position_error < 1e-6)) continue;
      // With the timing checked, a start from which the path leaves a joint's limits is no
      // start (the check would refuse it).
      if (task.timing != TimingCheck::Off &&
          rehearse_timing(controller_chain, s.q, c).outside_joint >= 0) {
        ++outside_limits;
        continue;
      }
      const double error = rehearse(sim_chain, s.q, c, duration);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian(sim_chain, s.q));
      const double sigma = svd.singularValues().minCoeff();
      if (error < best_error - 1e-6 || (error < best_error + 1e-6 && sigma > best)) {
        best = sigma;
        best_error = std::min(best_error, error);
        q0 = std::move(s);
      }
    }
    if (best < 0.0 && outside_limits > 0)
      return Error{"none of the " + std::to_string(outside_limits) +
                   " starts found on the path's first point keeps every joint within its "
                   "limits along the path; give a start to search from (--seed)"};
    if (best < 0.0) q0.position_error = std::numeric_limits<double>::infinity();
  }
  if (!(q0.position_error < 1e-6)) {
    return Error{
        "the path's first point is out of reach (no configuration places the flange "
        "there; closest " +
        std::to_string(q0.position_error * 1e3) + " mm); choose another start or --seed"};
  }

  return q0;
}

/// The timing check (TimingCheck): whether the path can be followed within the joints' rate
/// limits in its durations; Auto stretches them to the shortest that can, Check refuses.
Result<PathTiming> fit_timing(const TrackingTask& task, const Chain& controller_chain,
                              const PoseSolution& q0, ControllerSystemOptions& options,
                              double& duration) {
  PathTiming timing;
  if (task.timing != TimingCheck::Off) {
    timing = rehearse_timing(controller_chain, q0.q, options);
    if (task.timing == TimingCheck::Auto || timing.worst_ratio > 1.0 || timing.outside_joint >= 0) {
      auto scale = shortest_duration_scale(controller_chain, q0.q, options);
      if (!scale) return scale.error();
      if (task.timing == TimingCheck::Check && timing.worst_joint >= 0 &&
          timing.worst_ratio > 1.0) {
        const auto i = static_cast<std::size_t>(timing.worst_joint);
        const JointModel& j = controller_chain.joints[i];
        char text[400];
        std::snprintf(text, sizeof text,
                      "the line cannot be followed in %g s: joint '%s' would need %.3g %s at "
                      "t = %.3f s, above its limit of %.3g; it can in %.2f s (--duration %.2f, "
                      "or --duration auto)",
                      duration, controller_chain.joint_names[i].c_str(), timing.worst_rate,
                      j.is_revolute() ? "rad/s" : "m/s", timing.worst_time, j.limits.velocity,
                      duration * *scale, duration * *scale);
        return Error{text};
      }
      if (task.timing == TimingCheck::Auto) {
        for (double& d : options.durations) d *= *scale;
        duration = path_duration(options);
        timing = rehearse_timing(controller_chain, q0.q, options);
      }
    }
  }
  return timing;
}

}  // namespace

Result<PreparedController> prepare_controller(const TrackingTask& task) {
  auto controller_chain = load_robot(task.controller_model, task.base_link, task.tip_link);
  if (!controller_chain) return controller_chain.error();
  auto sim_chain = load_robot(task.sim_model, task.base_link, task.tip_link);
  if (!sim_chain) return sim_chain.error();
  const int n = sim_chain->size();
  if (controller_chain->size() != n) {
    return Error{task.controller_model + " has " + std::to_string(controller_chain->size()) +
                 " joints, " + task.sim_model + " has " + std::to_string(n)};
  }
  if (auto d = check_drivable(*controller_chain, task.controller_model); !d) return d.error();
  ControllerSystemOptions c = task.controller;
  if (task.choose_task) c.task = task_the_arm_can_hold(*controller_chain);
  if (task.world_yaw) {
    auto k = flange_axis_along_base_z(*controller_chain);
    if (!k) return Error{"--task with yaw: " + k.error().message};
    c.task(3 + *k) = 1.0;
  }
  if (c.points.size() < 2) return Error{"the path needs at least two points"};
  if (!task.seed.empty() && task.seed.size() != static_cast<std::size_t>(n)) {
    return Error{"the seed has " + std::to_string(task.seed.size()) + " values for a robot of " +
                 std::to_string(n) + " joints"};
  }
  for (const auto* v : {&task.start, &task.start_rates})
    if (!v->empty() && v->size() != static_cast<std::size_t>(n))
      return Error{std::string(v == &task.start ? "the start" : "the start's rates") + " has " +
                   std::to_string(v->size()) + " values for a robot of " + std::to_string(n) +
                   " joints"};
  if (!task.start_rates.empty() && task.start.empty())
    return Error{"the start's rates are given without the start"};
  for (const auto* v : {&task.start, &task.start_rates})
    for (double x : *v)
      if (!std::isfinite(x)) return Error{"the start and its rates must be finite"};
  if (!(task.settle >= 0.0 && task.settle < 3600.0))
    return Error{"the settling time must be between 0 and 3600 s"};
  if (c.dt_ns <= 0) return Error{"the control period must be positive"};
  if (c.durations.size() != 1 && c.durations.size() + 1 != c.points.size())
    return Error{"the path has " + std::to_string(c.points.size() - 1) + " segments and " +
                 std::to_string(c.durations.size()) + " durations"};
  for (double d : c.durations)
    if (!(d > 0.0 && d < 3600.0)) return Error{"a segment's duration must be between 0 and 3600 s"};
  double duration = 0.0;
  for (std::size_t s = 0; s + 1 < c.points.size(); ++s)
    duration += c.durations.size() == 1 ? c.durations[0] : c.durations.at(s);

  auto q0 = choose_start(task, *sim_chain, *controller_chain, c, duration);
  if (!q0) return q0.error();
  ControllerSystemOptions options = c;
  auto timing = fit_timing(task, *controller_chain, *q0, options, duration);
  if (!timing) return timing.error();
  if (task.distribution.enabled) options.devices = DeviceLayout::PerJoint;
  options.q0 = q0->q;
  options.qd0 = task.start_rates;
  options.model = task.sim_model;
  if (!task.system_dir.empty()) {
    // Relative to the file's folder, as SIM_CONTROL resolves it: the file runs from anywhere.
    const auto model = std::filesystem::absolute(task.sim_model).lexically_normal();
    const auto dir = std::filesystem::absolute(task.system_dir).lexically_normal();
    const auto relative = model.lexically_relative(dir);
    options.model = (relative.empty() ? model : relative).generic_string();
  }
  const long cycles = static_cast<long>(
      std::llround((duration + task.settle) * 1e9 / static_cast<double>(c.dt_ns)));
  options.cycles = static_cast<std::uint32_t>(cycles);
  options.base_link = task.base_link;
  options.tip_link = task.tip_link;
  PreparedController out;
  out.system_text = controller_system_xml(*controller_chain, options);
  out.controller_chain = std::move(*controller_chain);
  out.sim_chain = std::move(*sim_chain);
  out.q0 = std::move(*q0);
  out.options = std::move(options);
  out.cycles = cycles;
  out.timing = *timing;
  return out;
}

Result<TrackingRecord> run_tracking(const TrackingTask& task,
                                    const std::filesystem::path& system_file,
                                    const std::function<void(long, long)>& progress) {
  TrackingTask here = task;
  if (here.system_dir.empty()) here.system_dir = system_file.parent_path();
  auto prepared = prepare_controller(here);
  if (!prepared) return prepared.error();
  return run_tracking(here, *prepared, system_file, progress);
}

Result<TrackingRecord> run_tracking(const TrackingTask& task, const PreparedController& prepared,
                                    const std::filesystem::path& system_file,
                                    const std::function<void(long, long)>& progress) {
  const Chain* controller_chain = &prepared.controller_chain;
  const Chain* sim_chain = &prepared.sim_chain;
  const int n = sim_chain->size();
  const ControllerSystemOptions& c = prepared.options;  // the durations --duration auto chose
  const PoseSolution& q0 = prepared.q0;
  const long cycles = prepared.cycles;
  TrackingRecord rec;
  rec.system_text = prepared.system_text;
  {
    std::ofstream out(system_file);
    out << rec.system_text;
    if (!out) return Error{"cannot write " + system_file.string()};
  }

  BulletArmOptions arm_options;
  arm_options.time_step = static_cast<double>(c.dt_ns) / 1e9;
  arm_options.gravity = c.gravity;
  auto arm = SimulatedArm::create(*sim_chain, q0.q, arm_options, prepared.options.qd0);
  if (!arm) return Error{task.sim_model + ": " + arm.error().message};
  // The arm is this run's system's own: another run in the process may have an arm of that name.
  auto services = std::make_shared<rt::SystemServices>();
  blocks::drive_registry(*services).add(c.drive, *arm);

  rt::SystemOptions so;
  so.services = services;
  so.registry = &joint_block_registry();
  so.type_path = {joint_types_dir()};
  // Distributed: this process is the simulator's device (simulator_device.hpp); declared before
  // the system, it outlives it, and the guard below closes its DDS side after the system stops.
  const bool distributed = task.distribution.enabled;
  SimulatorDevice device;
  std::string failure;    // a device that failed during the run (the watchdog's report)
  long failed_cycle = 0;  // the cycle that did not complete
  if (distributed)
    if (auto r = device.open(task, system_file, so); !r) return r.error();
  auto sys = rt::System::load(system_file, so);
  if (!sys) return sys.error();
  struct Closer {
    SimulatorDevice& device;
    rt::System& system;
    ~Closer() { device.close(system); }
  } closer{device, **sys};
  if (distributed)
    if (auto r = device.start(task, **sys, system_file, c.dt_ns); !r) return r.error();
  const std::unique_ptr<blocks::DriveLinks>& drive_links = device.drive_links;

  auto probes = find_probes(**sys, c.application, n);
  if (!probes) return probes.error();
  // In a distributed run the planner, the reference and the joints run elsewhere: the waypoint
  // and its line come from the same path computed here (the same code and numbers as the
  // planner's), and what only the joints know (their desired rates, damping and rate limits)
  // comes with their torques (DriveServer::reported_*).
  std::optional<CartesianPath> path;
  if (distributed) {
    auto made = reference_path(c, *controller_chain, q0.q);
    if (!made) return made.error();
    path = std::move(*made);
  }

  if (task.prepare) task.prepare(**arm);
  rec.n = n;
  rec.rate_limited.assign(static_cast<std::size_t>(n), 0);
  rec.joint_names = sim_chain->joint_names;
  rec.q0 = q0.q;
  rec.duration = path_duration(c);
  rec.timing = prepared.timing;
  rec.start_error = q0.position_error;
  for (const auto& j : sim_chain->joints) rec.limits.push_back(j.limits);
  const blocks::DriveServer* reporter =
      distributed && drive_links && !drive_links->servers().empty()
          ? drive_links->servers().front().get()
          : nullptr;
  if (distributed && !reporter) return Error{"the simulator's device serves no drive"};
  (*arm)->set_observer(
      cycle_recorder(rec, *probes, reporter, path ? &*path : nullptr, c, cycles, progress));

  double rate = 0.0;  // distributed: cycles per second of wall time
  if (!distributed) {
    (*sys)->start_manual();  // runs the initialisation and every cycle, then returns
  } else {
    (*sys)->start();
    rate = watch_lockstep(task, **arm, *drive_links->servers().front(), device.children, cycles,
                          failure, failed_cycle);
  }
  (*sys)->stop();
  if (drive_links)
    for (const auto& server : drive_links->servers()) server->stop_watch();
  (*arm)->set_observer({});
  if (distributed) {
    // The cycles the controller completed (after a fault, the hold's steps are not theirs).
    const long controlled = failure.empty() ? (*arm)->steps() : failed_cycle - 1;
    DistributedStats d = stop_and_count(task, **sys, *drive_links, device.children,
                                        device.child_devices, failure, controlled, cycles);
    d.cycles_per_s = rate;
    if (!failure.empty() && failed_cycle >= 1 &&
        static_cast<std::size_t>(failed_cycle) <= rec.t.size())
      d.failed_at_s = rec.t[static_cast<std::size_t>(failed_cycle - 1)];
    rec.distributed = d;
  }
  if (!failure.empty()) {
    // What was recorded up to the fault and during the hold; the caller reports the failure.
    finish_record(rec, **arm, c);
    return rec;
  }

  if ((*arm)->steps() != cycles) {
    std::string why = failed_statuses(**sys, probes->status_blocks);
    return Error{"the controller ran " + std::to_string((*arm)->steps()) + " of " +
                 std::to_string(cycles) + " cycles" + (why.empty() ? "" : ": " + why)};
  }
  finish_record(rec, **arm, c);
  return rec;
}

}  // namespace jb::scenario

namespace jb::scenario {

TrackingTask paper_scara_task(const std::filesystem::path& examples) {
  TrackingTask t;
  t.controller_model = (examples / "robots" / "scara_dh.csv").string();
  t.sim_model = (examples / "robots" / "scara.urdf").string();
  t.seed = {0.3, 0.5, 0.0, 0.2};  // elbow bent one way: the start is 0.7 mm inside the reach
  ControllerSystemOptions& c = t.controller;
  c.system = "ScaraLine";
  c.application = "ScaraLine";
  c.comment =
      "The SCARA line-tracking controller of the paper (Sec. V, Fig. 4), in one device:\n"
      "     four JOINT_MODULEs between FIRST_LINK and LAST_LINK, each given only its own DH row,\n"
      "     mass properties and limits; PATH_PLANNER and ERROR_VAL at the base; SIM_CONTROL steps\n"
      "     the Bullet simulation once all four torques of a cycle are written.\n"
      "     Generated by `jb demo scara` (which runs exactly this file by default); run it alone,\n"
      "     from any folder, with: jb run examples/scara_line.sys (MODEL is relative to this file)";
  c.points = {Vec3(0.738, 0.307, 0.160), Vec3(-0.338, -0.728, 0.160)};
  c.durations = {1.0};
  c.law = "QUINTIC";
  return t;
}

}  // namespace jb::scenario
