#include "jointblocks/scenario/path_timing.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/cartesian_path.hpp"
#include "jointblocks/robot/tracking.hpp"

namespace jb::scenario {

double path_duration(const ControllerSystemOptions& c) {
  double total = 0.0;
  for (std::size_t s = 0; s + 1 < c.points.size(); ++s)
    total += c.durations.size() == 1  ? c.durations[0]
             : s < c.durations.size() ? c.durations[s]
                                      : 0.0;
  return total;
}

PathTiming rehearse_timing(const Chain& chain, std::span<const double> q0,
                           const ControllerSystemOptions& c) {
  PathTiming out;
  out.duration = path_duration(c);
  const auto n = static_cast<std::size_t>(chain.size());
  std::vector<double> q(q0.begin(), q0.end()), qdot(n);
  // The planner holds the start's orientation along the line, as the run does.
  const Mat3 R = forward_kinematics(chain, q).R;
  const TimeLaw law = c.law == "COSINE"   ? TimeLaw::Cosine
                      : c.law == "LINEAR" ? TimeLaw::Linear
                                          : TimeLaw::Quintic;
  std::vector<PathSegment> segments;
  for (std::size_t s = 0; s + 1 < c.points.size(); ++s)
    segments.push_back({{R, c.points[s]},
                        {R, c.points[s + 1]},
                        c.durations.size() == 1 ? c.durations[0] : c.durations[s],
                        law});
  auto path = CartesianPath::create(segments);
  if (!path) {
    out.worst_ratio = std::numeric_limits<double>::infinity();
    return out;
  }
  DpWorkspace ws;
  const double dt = static_cast<double>(c.dt_ns) / 1e9;
  const auto steps = static_cast<long>(std::ceil(out.duration / dt));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    dp_backward(chain, q, {c.lambda, c.threshold}, ws, c.task);
    const Twist xref =
        tracking_reference(ws.base_to_tip, path->at(t), {c.psi, c.nu, c.max_speed}).xref;
    dp_forward(chain, ws, xref, c.iterations, IterationMode::Folded, qdot);
    for (std::size_t i = 0; i < n; ++i) {
      const JointLimits& l = chain.joints[i].limits;
      // A limit of zero or infinity is no rate limit (URDF leaves velocity unset as 0).
      if (!std::isfinite(qdot[i])) {
        out.worst_ratio = std::numeric_limits<double>::infinity();
        return out;
      }
      if (std::isfinite(l.velocity) && l.velocity > 0.0) {
        const double ratio = std::abs(qdot[i]) / l.velocity;
        if (ratio > out.worst_ratio) {
          out.worst_ratio = ratio;
          out.worst_joint = static_cast<int>(i);
          out.worst_time = t;
          out.worst_rate = std::abs(qdot[i]);
        }
      }
      q[i] += dt * qdot[i];
      if (out.outside_joint < 0 && (q[i] < l.lower || q[i] > l.upper)) {
        out.outside_joint = static_cast<int>(i);
        out.outside_value = q[i];
        out.outside_time = t;
      }
    }
  }
  return out;
}

Result<double> shortest_duration_scale(const Chain& chain, std::span<const double> q0,
                                       const ControllerSystemOptions& c) {
  const double total = path_duration(c);
  if (!(total > 0.0)) return Error{"the path has no duration"};
  auto scaled = [&](double scale) {
    ControllerSystemOptions o = c;
    for (double& d : o.durations) d *= scale;
    return o;
  };
  double scale = 1.0;
  PathTiming r = rehearse_timing(chain, q0, c);
  // The rates scale as 1/duration along one geometric path (the correction terms nearly so):
  // a few fixed-point steps land on the margin.
  for (int step = 0; step < 8 && r.worst_ratio > 0.0 && std::isfinite(r.worst_ratio); ++step) {
    if (r.outside_joint >= 0) break;
    const double next = scale * r.worst_ratio / kRateMargin;
    if (std::abs(next - scale) < 1e-4 * scale && r.worst_ratio <= kRateMargin) break;
    scale = next;
    r = rehearse_timing(chain, q0, scaled(scale));
  }
  auto outside = [&](const PathTiming& t) {
    const auto i = static_cast<std::size_t>(t.outside_joint);
    const JointLimits& l = chain.joints[i].limits;
    char text[300];
    std::snprintf(text, sizeof text,
                  "the path takes joint '%s' to %.9g at t = %.3f s, outside its limits [%.9g, "
                  "%.9g]: no duration can follow it; choose another line, or another start "
                  "(--seed)",
                  chain.joint_names[i].c_str(), t.outside_value, t.outside_time, l.lower, l.upper);
    return Error{text};
  };
  if (r.outside_joint >= 0) return outside(r);
  if (!std::isfinite(r.worst_ratio))
    return Error{"the path cannot be rehearsed (a rate is not finite)"};
  if (r.worst_ratio == 0.0) return 1.0;  // no joint has a rate limit, or none moves
  // Rounded up to 10 ms; longer only lowers the rates, and the rehearsal confirms it.
  scale = std::ceil(total * scale * 100.0 - 1e-9) / 100.0 / total;
  for (int step = 0; step < 50; ++step) {
    r = rehearse_timing(chain, q0, scaled(scale));
    if (r.outside_joint >= 0) return outside(r);
    if (r.worst_ratio <= kRateMargin) return scale;
    scale = (std::round(total * scale * 100.0) + 1.0) / 100.0 / total;
  }
  return Error{"no duration found within 0.5 s of the estimate keeps every joint within " +
               std::to_string(static_cast<int>(kRateMargin * 100)) + " % of its rate limit"};
}

}  // namespace jb::scenario
