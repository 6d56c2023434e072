#include "jointblocks/scenario/tracking_run.hpp"

#include "lockstep_devices.hpp"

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
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/task_space.hpp"
#include "jointblocks/robot/tracking.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/scenario/device_outcome.hpp"
#include "jointblocks/scenario/joint_state_feed.hpp"
#include "jointblocks/scenario/peer_watch.hpp"
#include "jointblocks/scenario/start_barrier.hpp"

namespace jb::scenario {

using blocks::DriveRegistry;
using blocks::joint_block_registry;
using blocks::joint_types_dir;

namespace {

/// Read access to one data output of a built block (the recorder's view; no copies).
template <class T>
Result<const T*> output_of(const rt::System& sys, const std::string& path, const char* port) {
  rt::Block* b = sys.find(path);
  if (!b) return Error{"the controller has no block '" + path + "'"};
  const int i = b->interface().find_data_output(port);
  if (i < 0) return Error{"block '" + path + "' has no output " + port};
  return static_cast<const T*>(b->data_output_storage(i));
}

/// Every STATUS output that is neither empty nor OK: why a controller did not start.
std::string failed_statuses(const rt::System& sys, const std::vector<std::string>& paths) {
  std::string out;
  for (const auto& path : paths) {
    rt::Block* b = sys.find(path);
    if (!b) continue;
    const int i = b->interface().find_data_output("STATUS");
    if (i < 0) continue;
    const auto& s = *static_cast<const std::string*>(b->data_output_storage(i));
    if (s.empty() || s == "OK" || s.find("QI is FALSE") != std::string::npos) continue;
    out += (out.empty() ? "" : "; ") + s;
  }
  return out;
}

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

  // The start: the first point, at rest; in the orientation of the seed if it can be, else in
  // whatever orientation reaches it.
  auto start_at = [&](std::span<const double> seed) {
    Pose start = forward_kinematics(*sim_chain, seed);
    start.p = c.points.front();
    PoseSolution s = solve_pose(*sim_chain, start, seed);
    if (!(s.position_error < 1e-6 && s.orientation_error < 1e-6))
      s = solve_pose(*sim_chain, start, seed, 500, /*position_only=*/true);
    return s;
  };
  PoseSolution q0;
  if (!task.seed.empty()) {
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
      for (const auto& j : sim_chain->joints) {
        const double lo = std::isfinite(j.limits.lower) ? j.limits.lower : -3.14;
        const double hi = std::isfinite(j.limits.upper) ? j.limits.upper : 3.14;
        seed.push_back(std::uniform_real_distribution<double>(lo, hi)(random));
      }
      PoseSolution s = start_at(seed);
      if (!(s.position_error < 1e-6)) continue;
      // With the timing checked, a start from which the path leaves a joint's limits is no
      // start (the check would refuse it).
      if (task.timing != TimingCheck::Off &&
          rehearse_timing(*controller_chain, s.q, c).outside_joint >= 0) {
        ++outside_limits;
        continue;
      }
      const double error = rehearse(*sim_chain, s.q, c, duration);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian(*sim_chain, s.q));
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

  ControllerSystemOptions options = c;
  PathTiming timing;
  if (task.timing != TimingCheck::Off) {
    timing = rehearse_timing(*controller_chain, q0.q, options);
    if (task.timing == TimingCheck::Auto || timing.worst_ratio > 1.0 || timing.outside_joint >= 0) {
      auto scale = shortest_duration_scale(*controller_chain, q0.q, options);
      if (!scale) return scale.error();
      if (task.timing == TimingCheck::Check && timing.worst_joint >= 0 &&
          timing.worst_ratio > 1.0) {
        const auto i = static_cast<std::size_t>(timing.worst_joint);
        const JointModel& j = controller_chain->joints[i];
        char text[400];
        std::snprintf(text, sizeof text,
                      "the line cannot be followed in %g s: joint '%s' would need %.3g %s at "
                      "t = %.3f s, above its limit of %.3g; it can in %.2f s (--duration %.2f, "
                      "or --duration auto)",
                      duration, controller_chain->joint_names[i].c_str(), timing.worst_rate,
                      j.is_revolute() ? "rad/s" : "m/s", timing.worst_time, j.limits.velocity,
                      duration * *scale, duration * *scale);
        return Error{text};
      }
      if (task.timing == TimingCheck::Auto) {
        for (double& d : options.durations) d *= *scale;
        duration = path_duration(options);
        timing = rehearse_timing(*controller_chain, q0.q, options);
      }
    }
  }
  if (task.distribution.enabled) options.devices = DeviceLayout::PerJoint;
  options.q0 = q0.q;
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
  out.q0 = std::move(q0);
  out.options = std::move(options);
  out.cycles = cycles;
  out.timing = timing;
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
  auto arm = SimulatedArm::create(*sim_chain, q0.q, arm_options);
  if (!arm) return Error{task.sim_model + ": " + arm.error().message};
  // The arm is this run's system's own: another run in the process may have an arm of that name.
  auto services = std::make_shared<rt::SystemServices>();
  blocks::drive_registry(*services).add(c.drive, *arm);

  rt::SystemOptions so;
  so.services = services;
  so.registry = &joint_block_registry();
  so.type_path = {joint_types_dir()};
  // Distributed: this process is the simulator's device; the transport and the drive link live
  // until the system has stopped (declared first, they go last).
  const bool distributed = task.distribution.enabled;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::DdsTransport> transport;
  std::unique_ptr<blocks::DriveLinks> drive_links;
  std::unique_ptr<JointStateFeed> joint_states;  // ROS 2's /joint_states, every 10th cycle
  std::unique_ptr<dds::Presence> presence;
  std::vector<ChildProcess> children;
  std::vector<std::string> child_devices;
  std::string failure;    // a device that failed during the run (the watchdog's report)
  long failed_cycle = 0;  // the cycle that did not complete
  std::string partition = task.distribution.partition;
  if (distributed) {
    if (partition.empty()) partition = dds::own_partition("demo");
    if (task.distribution.rt) {
      // Before the participant's and the resources' threads: they inherit it. Not pinned: a
      // process pinned to a busy CPU waits there while the other idles (docs/performance.md).
      if (const std::string missing = make_realtime(50, -1); !missing.empty())
        std::fprintf(stderr, "jb: warning: --rt: %s; running without\n", missing.c_str());
    }
    if (auto topic = dds::joint_state_topic(task.distribution.ros_namespace); !topic)
      return topic.error();
    dds::DdsOptions dds_options;
    dds_options.domain = task.distribution.domain;
    dds_options.partition = partition;
    auto p = dds::Participant::create(dds_options);
    if (!p) return p.error();
    participant = std::move(*p);
    transport = std::make_unique<dds::DdsTransport>(*participant, system_file.stem().string());
    so.device = "Sim";
    so.transport = transport.get();
  }
  auto sys = rt::System::load(system_file, so);
  if (!sys) return sys.error();
  // However this returns: the system stops, then DDS goes (its threads call into the links,
  // drives and presence), and only then what those callbacks use.
  struct DdsLast {
    rt::System& system;
    std::unique_ptr<JointStateFeed>& joint_states;
    std::unique_ptr<dds::Presence>& presence;
    std::unique_ptr<dds::DdsTransport>& transport;
    std::unique_ptr<dds::Participant>& participant;
    ~DdsLast() {
      system.stop();
      joint_states.reset();
      presence.reset();
      transport.reset();
      participant.reset();
    }
  } dds_last{**sys, joint_states, presence, transport, participant};
  if (distributed) {
    auto d = blocks::DriveLinks::open(**sys, *transport, std::chrono::milliseconds(200));
    if (!d) return d.error();
    drive_links = std::move(*d);
    joint_states = std::make_unique<JointStateFeed>(*participant, *drive_links, 10,
                                                    task.distribution.ros_namespace);
    // Every other device: a `jb run --device` of its own, on the same file and partition.
    if (auto r = spawn_devices(task, **sys, system_file, partition, children, child_devices); !r)
      return r.error();
    auto p = dds::Presence::create(*participant, system_file.stem().string(), "Sim");
    if (!p) return p.error();
    presence = std::move(*p);
    auto ready = start_barrier(
        *(*sys)->links(), drive_links.get(), *presence,
        std::chrono::milliseconds(static_cast<long>(task.distribution.wait_s * 1000)));
    if (!ready)
      return Error{"the simulator's device: " + ready.error().message + " after " +
                   std::to_string(task.distribution.wait_s) + " s (see " +
                   task.distribution.logs.string() + ")"};
    // The watchdog on the cycle numbers (the heartbeat names whom to blame).
    dds::Presence* heard = presence.get();
    for (const auto& server : drive_links->servers())
      server->watch(
          std::chrono::microseconds(static_cast<long>(task.distribution.watchdog_s * 1e6)),
          std::chrono::microseconds(static_cast<long>(c.dt_ns / 1000)),
          [heard] { return silent_peer(*heard, 3, true); });
  }

  const std::string app = c.application + ".";
  auto xd = output_of<Mat4>(**sys, app + "PLAN", "XD");
  auto line_o = output_of<Vec3>(**sys, app + "PLAN", "LINE_O");
  auto line_d = output_of<Vec3>(**sys, app + "PLAN", "LINE_D");
  auto sat = output_of<bool>(**sys, app + "ERR", "SATURATED");
  if (!xd) return xd.error();
  if (!line_o) return line_o.error();
  if (!line_d) return line_d.error();
  if (!sat) return sat.error();
  std::vector<const double*> qd_des, damping;
  std::vector<const bool*> limited;
  std::vector<std::string> status_blocks = {app + "SIM", app + "PLAN", app + "FIRST"};
  for (int i = 0; i < n; ++i) {
    const std::string j = app + "J" + std::to_string(i + 1);
    auto a = output_of<double>(**sys, j + ".DYN.RL", "QD_CMD");
    auto b = output_of<double>(**sys, j + ".KIN.BW", "P");
    if (!a) return a.error();
    if (!b) return b.error();
    auto l = output_of<bool>(**sys, j + ".DYN.RL", "LIMITED");
    if (!l) return l.error();
    qd_des.push_back(*a);
    damping.push_back(*b);
    limited.push_back(*l);
    for (const char* part : {".GET", ".PRM", ".SET"}) status_blocks.push_back(j + part);
  }
  // In a distributed run the planner, the reference and the joints run elsewhere: the waypoint
  // and its line come from the same path computed here (the same code and numbers as the
  // planner's), and what only the joints know (their desired rates, damping and rate limits)
  // comes with their torques (DriveServer::reported_*).
  std::optional<CartesianPath> path;
  if (distributed) {
    std::vector<PathSegment> segments;
    const TimeLaw law = c.law == "COSINE"   ? TimeLaw::Cosine
                        : c.law == "LINEAR" ? TimeLaw::Linear
                                            : TimeLaw::Quintic;
    for (std::size_t s = 0; s + 1 < c.points.size(); ++s) {
      PathSegment seg;
      seg.from.p = c.points[s];
      seg.to.p = c.points[s + 1];
      seg.duration = c.durations.size() == 1 ? c.durations[0] : c.durations[s];
      seg.law = law;
      segments.push_back(seg);
    }
    auto made = CartesianPath::create(std::move(segments));
    if (!made) return made.error();
    path = std::move(*made);
    path->hold_orientation(forward_kinematics(*controller_chain, q0.q).R);
  }
  const double dt = static_cast<double>(c.dt_ns) / 1e9;

  if (task.prepare) task.prepare(**arm);
  rec.n = n;
  rec.rate_limited.assign(static_cast<std::size_t>(n), 0);
  rec.joint_names = sim_chain->joint_names;
  rec.q0 = q0.q;
  rec.duration = path_duration(c);
  rec.timing = prepared.timing;
  rec.start_error = q0.position_error;
  for (const auto& j : sim_chain->joints) rec.limits.push_back(j.limits);
  const auto N = static_cast<std::size_t>(cycles);
  const auto nn = static_cast<std::size_t>(n);
  for (auto* v : {&rec.t, &rec.deviation}) v->reserve(N);
  for (auto* v : {&rec.q, &rec.qd, &rec.qd_des, &rec.tau, &rec.p}) v->reserve(N * nn);
  rec.x.reserve(N);
  rec.x_des.reserve(N);
  rec.damped.reserve(N);
  rec.saturated.reserve(N);
  const blocks::DriveServer* reporter =
      distributed && drive_links && !drive_links->servers().empty()
          ? drive_links->servers().front().get()
          : nullptr;
  if (distributed && !reporter) return Error{"the simulator's device serves no drive"};
  (*arm)->set_observer([&](const SimulatedArm& a) {
    if (rec.t.size() >= N) return;  // a hold after a fault: no more than the run's length
    rec.t.push_back(a.time());
    bool damped = false;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      rec.q.push_back(a.q()[k]);
      rec.qd.push_back(a.qd()[k]);
      const double rate = reporter ? reporter->reported_rates()[k] : *qd_des[k];
      const double p = reporter ? reporter->reported_damping()[k] : *damping[k];
      const bool rate_limited = reporter ? reporter->reported_limited()[k] != 0 : *limited[k];
      rec.qd_des.push_back(rate);
      rec.tau.push_back(a.applied_torques()[k]);
      rec.p.push_back(p);
      damped = damped || p > 0.0;
      rec.rate_limited[k] += rate_limited ? 1 : 0;
    }
    const Vec3 x = a.flange_pose().p;
    rec.x.push_back(x);
    Waypoint w;
    if (distributed) {
      const Waypoint here = path->at(static_cast<double>(a.steps()) * dt);
      rec.x_des.push_back(here.pose.p);
      w.line_origin = here.line_origin;
      w.line_direction = here.line_direction;
    } else {
      rec.x_des.push_back((**xd).topRightCorner<3, 1>());
      w.line_origin = **line_o;
      w.line_direction = **line_d;
    }
    rec.deviation.push_back(distance_from_line(x, w));
    rec.damped.push_back(damped ? 1 : 0);
    rec.saturated.push_back(**sat ? 1 : 0);
    const long k = a.steps() + 1;
    if (progress && k % 100 == 0) progress(k, cycles);
  });

  double rate = 0.0;  // distributed: cycles per second of wall time
  if (!distributed) {
    (*sys)->start_manual();  // runs the initialisation and every cycle, then returns
  } else {
    (*sys)->start();
    rate = watch_lockstep(task, **arm, *drive_links->servers().front(), children, cycles, failure,
                          failed_cycle);
  }
  (*sys)->stop();
  if (drive_links)
    for (const auto& server : drive_links->servers()) server->stop_watch();
  (*arm)->set_observer({});
  if (distributed) {
    // The cycles the controller completed (after a fault, the hold's steps are not theirs).
    const long controlled = failure.empty() ? (*arm)->steps() : failed_cycle - 1;
    DistributedStats d = stop_and_count(task, **sys, *drive_links, children, child_devices, failure,
                                        controlled, cycles);
    d.cycles_per_s = rate;
    rec.distributed = d;
  }
  if (!failure.empty()) {
    // What was recorded up to the fault and during the hold; the caller reports the failure.
    rec.events = (*arm)->events();
    rec.cycle_times = (*arm)->cycle_times();
    rec.start_lateness = (*arm)->start_lateness();
    rec.final_position = (*arm)->flange_pose().p;
    rec.final_q.assign((*arm)->q().begin(), (*arm)->q().end());
    rec.final_error = (rec.final_position - c.points.back()).norm();
    return rec;
  }

  if ((*arm)->steps() != cycles) {
    std::string why = failed_statuses(**sys, status_blocks);
    return Error{"the controller ran " + std::to_string((*arm)->steps()) + " of " +
                 std::to_string(cycles) + " cycles" + (why.empty() ? "" : ": " + why)};
  }
  rec.events = (*arm)->events();
  rec.cycle_times = (*arm)->cycle_times();
  rec.start_lateness = (*arm)->start_lateness();
  rec.final_position = (*arm)->flange_pose().p;
  rec.final_q.assign((*arm)->q().begin(), (*arm)->q().end());
  rec.final_error = (rec.final_position - c.points.back()).norm();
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
