#include "tracking_record.hpp"

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/tracking.hpp"

namespace jb::scenario {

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

}  // namespace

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

Result<Probes> find_probes(const rt::System& sys, const std::string& application, int n) {
  const std::string app = application + ".";
  Probes p;
  auto xd = output_of<Mat4>(sys, app + "PLAN", "XD");
  auto line_o = output_of<Vec3>(sys, app + "PLAN", "LINE_O");
  auto line_d = output_of<Vec3>(sys, app + "PLAN", "LINE_D");
  auto sat = output_of<bool>(sys, app + "ERR", "SATURATED");
  if (!xd) return xd.error();
  if (!line_o) return line_o.error();
  if (!line_d) return line_d.error();
  if (!sat) return sat.error();
  p.xd = *xd;
  p.line_o = *line_o;
  p.line_d = *line_d;
  p.saturated = *sat;
  p.status_blocks = {app + "SIM", app + "PLAN", app + "FIRST"};
  for (int i = 0; i < n; ++i) {
    const std::string j = app + "J" + std::to_string(i + 1);
    auto a = output_of<double>(sys, j + ".DYN.RL", "QD_CMD");
    auto b = output_of<double>(sys, j + ".KIN.BW", "P");
    auto l = output_of<bool>(sys, j + ".DYN.RL", "LIMITED");
    if (!a) return a.error();
    if (!b) return b.error();
    if (!l) return l.error();
    p.qd_des.push_back(*a);
    p.damping.push_back(*b);
    p.limited.push_back(*l);
    for (const char* part : {".GET", ".PRM", ".SET"}) p.status_blocks.push_back(j + part);
  }
  return p;
}

Result<CartesianPath> reference_path(const ControllerSystemOptions& c, const Chain& controller,
                                     std::span<const double> q0) {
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
  made->hold_orientation(forward_kinematics(controller, q0).R);
  return std::move(*made);
}

std::function<void(const blocks::SimulatedArm&)> cycle_recorder(
    TrackingRecord& rec, const Probes& probes, const blocks::DriveServer* reporter,
    const CartesianPath* path, const ControllerSystemOptions& c, long cycles,
    const std::function<void(long, long)>& progress) {
  const int n = rec.n;
  const auto N = static_cast<std::size_t>(cycles);
  const auto nn = static_cast<std::size_t>(n);
  for (auto* v : {&rec.t, &rec.deviation}) v->reserve(N);
  for (auto* v : {&rec.q, &rec.qd, &rec.qd_des, &rec.tau, &rec.p}) v->reserve(N * nn);
  rec.x.reserve(N);
  rec.x_des.reserve(N);
  rec.damped.reserve(N);
  rec.saturated.reserve(N);
  const double dt = static_cast<double>(c.dt_ns) / 1e9;
  return
      [&rec, &probes, reporter, path, n, N, dt, cycles, progress](const blocks::SimulatedArm& a) {
        if (rec.t.size() >= N) return;  // a hold after a fault: no more than the run's length
        rec.t.push_back(a.time());
        bool damped = false;
        for (int i = 0; i < n; ++i) {
          const auto k = static_cast<std::size_t>(i);
          rec.q.push_back(a.q()[k]);
          rec.qd.push_back(a.qd()[k]);
          const double rate = reporter ? reporter->reported_rates()[k] : *probes.qd_des[k];
          const double p = reporter ? reporter->reported_damping()[k] : *probes.damping[k];
          const bool rate_limited =
              reporter ? reporter->reported_limited()[k] != 0 : *probes.limited[k];
          rec.qd_des.push_back(rate);
          rec.tau.push_back(a.applied_torques()[k]);
          rec.p.push_back(p);
          damped = damped || p > 0.0;
          rec.rate_limited[k] += rate_limited ? 1 : 0;
        }
        const Vec3 x = a.flange_pose().p;
        rec.x.push_back(x);
        Waypoint w;
        if (path) {
          const Waypoint here = path->at(static_cast<double>(a.steps()) * dt);
          rec.x_des.push_back(here.pose.p);
          w.line_origin = here.line_origin;
          w.line_direction = here.line_direction;
        } else {
          rec.x_des.push_back(probes.xd->topRightCorner<3, 1>());
          w.line_origin = *probes.line_o;
          w.line_direction = *probes.line_d;
        }
        rec.deviation.push_back(distance_from_line(x, w));
        rec.damped.push_back(damped ? 1 : 0);
        rec.saturated.push_back(*probes.saturated ? 1 : 0);
        const long k = a.steps() + 1;
        if (progress && k % 100 == 0) progress(k, cycles);
      };
}

void finish_record(TrackingRecord& rec, const blocks::SimulatedArm& arm,
                   const ControllerSystemOptions& c) {
  rec.events = arm.events();
  rec.cycle_times = arm.cycle_times();
  rec.start_lateness = arm.start_lateness();
  rec.final_position = arm.flange_pose().p;
  rec.final_q.assign(arm.q().begin(), arm.q().end());
  rec.final_error = (rec.final_position - c.points.back()).norm();
}

}  // namespace jb::scenario
