#include "demo_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "cli_support.hpp"

namespace jb::cli {

namespace fs = std::filesystem;
using scenario::TrackingRecord;
using scenario::TrackingTask;

namespace {

struct Stats {
  double max_dev = 0.0, max_dev_undamped = std::nan(""), rms_dev = 0.0;
  std::vector<double> max_rate, max_tau, damped_fraction, max_rate_ratio;
  int saturated_cycles = 0;
};

bool damping_recorded(const TrackingRecord& r) {
  return std::all_of(r.p.begin(), r.p.end(), [](double v) { return std::isfinite(v); });
}

Stats statistics(const TrackingRecord& r) {
  // The joints report their damping with their torques, distributed or not; where one did not
  // (a SET_TORQUE outside a JOINT_MODULE), damping is not recorded.
  const bool damping_known = damping_recorded(r);
  Stats s;
  const auto n = static_cast<std::size_t>(r.n);
  s.max_rate.assign(n, 0.0);
  s.max_tau.assign(n, 0.0);
  s.damped_fraction.assign(n, 0.0);
  double sum2 = 0.0;
  const std::size_t N = r.t.size();
  for (std::size_t k = 0; k < N; ++k) {
    s.max_dev = std::max(s.max_dev, r.deviation[k]);
    // NaN until a cycle without damping is seen (a redundant arm may have none).
    if (damping_known && !r.damped[k] && !(s.max_dev_undamped >= r.deviation[k]))
      s.max_dev_undamped = r.deviation[k];
    sum2 += r.deviation[k] * r.deviation[k];
    s.saturated_cycles += r.saturated[k];
    for (std::size_t i = 0; i < n; ++i) {
      s.max_rate[i] = std::max(s.max_rate[i], std::abs(r.qd[k * n + i]));
      s.max_tau[i] = std::max(s.max_tau[i], std::abs(r.tau[k * n + i]));
      if (r.p[k * n + i] > 0.0) s.damped_fraction[i] += 1.0;
    }
  }
  s.rms_dev = N ? std::sqrt(sum2 / static_cast<double>(N)) : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    // Not recorded: NaN, null in summary.json.
    s.damped_fraction[i] =
        damping_known ? s.damped_fraction[i] / static_cast<double>(std::max<std::size_t>(N, 1))
                      : std::nan("");
    s.max_rate_ratio.push_back(s.max_rate[i] / r.limits[i].velocity);
  }
  return s;
}

/// One row per cycle: q, rates, desired rates, torques, flange and waypoint, damping.
}  // namespace

Result<bool> write_trace(const TrackingRecord& r, const fs::path& file) {
  std::string out;
  const int n = r.n;
  out += "t";
  for (const char* c : {"q", "qd", "qd_des", "tau"})
    for (int i = 1; i <= n; ++i) out += std::string(",") + c + std::to_string(i);
  out += ",x,y,z,x_des,y_des,z_des";
  for (int i = 1; i <= n; ++i) out += ",p" + std::to_string(i);
  out += ",deviation,damped\n";
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    out += buf;
  };
  const auto nn = static_cast<std::size_t>(n);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", r.t[k]);
    out += buf;
    for (const auto* col : {&r.q, &r.qd, &r.qd_des, &r.tau})
      for (std::size_t i = 0; i < nn; ++i) put((*col)[k * nn + i]);
    for (int a = 0; a < 3; ++a) put(r.x[k](a));
    for (int a = 0; a < 3; ++a) put(r.x_des[k](a));
    for (std::size_t i = 0; i < nn; ++i) put(r.p[k * nn + i]);
    put(r.deviation[k]);
    out += "," + std::to_string(static_cast<int>(r.damped[k])) + "\n";
  }
  return write_file(file, out);
}

/// JSON numbers: NaN and infinities are not JSON, so they are written as null.
namespace {

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}
nlohmann::ordered_json numbers_json(const std::vector<double>& v) {
  auto a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}
nlohmann::ordered_json mm(const Vec3& p) {
  return numbers_json({p.x() * 1e3, p.y() * 1e3, p.z() * 1e3});
}

/// One number per joint, picked from its limits.
nlohmann::ordered_json per_joint(const std::vector<JointLimits>& limits,
                                 double JointLimits::*field) {
  std::vector<double> v;
  for (const auto& l : limits) v.push_back(l.*field);
  return numbers_json(v);
}

}  // namespace

nlohmann::ordered_json demo_summary(const std::string& robot, const TrackingTask& task,
                                    const scenario::ControllerSystemOptions& c,
                                    const TrackingRecord& r, const TrackingRecord* plain) {
  const Stats s = statistics(r);
  nlohmann::ordered_json j;
  j["robot"] = robot;
  j["controller_model"] = task.controller_model;
  j["sim_model"] = task.sim_model;
  j["joints"] = r.n;
  j["from_mm"] = mm(c.points.front());
  j["to_mm"] = mm(c.points.back());
  j["duration_s"] = r.duration;
  if (r.timing.worst_joint >= 0)
    j["rehearsal"] = {{"peak_rate_ratio", number(r.timing.worst_ratio)},
                      {"joint", r.joint_names[static_cast<std::size_t>(r.timing.worst_joint)]},
                      {"t_s", number(r.timing.worst_time)},
                      {"auto_duration", task.timing == scenario::TimingCheck::Auto}};
  j["time_law"] = c.law;
  j["iterations"] = c.iterations;
  j["mode"] = c.mode;
  j["psi"] = c.psi;
  j["nu"] = c.nu;
  j["kd"] = c.kd;
  j["lambda_max"] = c.lambda;
  j["damping_threshold"] = c.threshold;
  j["max_path_deviation_mm"] = number(s.max_dev * 1e3);
  j["max_path_deviation_undamped_mm"] = number(s.max_dev_undamped * 1e3);
  j["rms_path_deviation_mm"] = number(s.rms_dev * 1e3);
  j["final_error_mm"] = number(r.final_error * 1e3);
  j["final_distance_from_line_mm"] = number(r.deviation.empty() ? 0.0 : r.deviation.back() * 1e3);
  j["max_joint_rate"] = numbers_json(s.max_rate);
  j["joint_rate_limit"] = per_joint(r.limits, &JointLimits::velocity);
  j["max_torque"] = numbers_json(s.max_tau);
  j["torque_limit"] = per_joint(r.limits, &JointLimits::effort);
  j["damped_fraction"] = numbers_json(s.damped_fraction);
  j["cycles"] = r.t.size();
  j["cycle_time_us"] = {{"median", number(percentile(r.cycle_times, 0.5) * 1e6)},
                        {"p99", number(percentile(r.cycle_times, 0.99) * 1e6)},
                        {"max", number(percentile(r.cycle_times, 1.0) * 1e6)}};
  // Cycles whose controller took longer than the control period: a real arm would have missed
  // them (with --paced the next one then begins late).
  const double period_s = static_cast<double>(c.dt_ns) / 1e9;
  j["paced"] = c.paced;
  j["overruns"] = std::count_if(r.cycle_times.begin(), r.cycle_times.end(),
                                [&](double t) { return t > period_s; });
  // Paced: how late the cycles began after their times (null when not paced: not recorded).
  if (c.paced && !r.start_lateness.empty()) {
    j["paced_start_late_us"] = {
        {"median", number(percentile(r.start_lateness, 0.5) * 1e6)},
        {"p99", number(percentile(r.start_lateness, 0.99) * 1e6)},
        {"max", number(percentile(r.start_lateness, 1.0) * 1e6)},
        {"over_1ms", std::count_if(r.start_lateness.begin(), r.start_lateness.end(),
                                   [](double t) { return t > 1e-3; })}};
  } else {
    j["paced_start_late_us"] = nullptr;
  }
  j["sim_time_s"] = r.t.empty() ? 0.0 : r.t.back() + static_cast<double>(c.dt_ns) / 1e9;
  j["control_period_s"] = static_cast<double>(c.dt_ns) / 1e9;
  j["q0"] = numbers_json(r.q0);
  j["final_q"] = numbers_json(r.final_q);  // as doubles: read back, they are the arm's bits
  if (r.distributed) {
    const auto& d = *r.distributed;
    j["distributed"] = {
        {"processes", d.processes},
        {"devices", d.devices},
        {"cycle_us",
         {{"median", number(percentile(r.cycle_times, 0.5) * 1e6)},
          {"p99", number(percentile(r.cycle_times, 0.99) * 1e6)},
          {"max", number(percentile(r.cycle_times, 1.0) * 1e6)}}},
        {"cycles_per_s", number(d.cycles_per_s)},
        {"messages_per_cycle", number(d.messages_per_cycle)},
        {"missed_cycles", d.missed_cycles},
        {"rejected_messages", d.rejected_messages ? nlohmann::ordered_json(*d.rejected_messages)
                                                  : nlohmann::ordered_json()},
        {"late_events", d.late_events},
        {"failure",
         d.failure.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(d.failure)},
        {"failed_at_s",
         d.failed_at_s ? nlohmann::ordered_json(*d.failed_at_s) : nlohmann::ordered_json()},
        {"ended", d.ended}};
  }
  j["safety"] = {{"torque_saturations", r.events.torque_saturations},
                 {"nonfinite_torques_held", r.events.nonfinite_torques},
                 {"nonfinite_readings_held", r.events.nonfinite_readings},
                 {"rate_limited_cycles", r.rate_limited},
                 {"correction_saturated_cycles", s.saturated_cycles}};
  if (plain) {
    const Stats s0 = statistics(*plain);
    j["max_path_deviation_nu0_mm"] = number(s0.max_dev * 1e3);
    j["max_path_deviation_undamped_nu0_mm"] = number(s0.max_dev_undamped * 1e3);
    j["rms_path_deviation_nu0_mm"] = number(s0.rms_dev * 1e3);
    j["final_error_nu0_mm"] = number(plain->final_error * 1e3);
    j["final_distance_from_line_nu0_mm"] =
        number(plain->deviation.empty() ? 0.0 : plain->deviation.back() * 1e3);
    j["deviation_reduction_by_nu"] = number(s0.max_dev / std::max(s.max_dev, 1e-15));
  }
  return j;
}

void print_demo_summary(const scenario::ControllerSystemOptions& c, const TrackingRecord& r,
                        const TrackingRecord* plain) {
  const Stats s = statistics(r);

  auto undamped = [&r](double v) {
    if (std::isnan(v))
      return std::string(!damping_recorded(r) ? "damping not recorded"
                                              : "no cycle without a damped joint");
    char buf[64];
    std::snprintf(buf, sizeof buf, "undamped part %.4f mm", v * 1e3);
    return std::string(buf);
  };
  std::printf("  max path deviation      %.4f mm (%s, rms %.4f mm)\n", s.max_dev * 1e3,
              undamped(s.max_dev_undamped).c_str(), s.rms_dev * 1e3);
  if (plain) {
    const Stats s0 = statistics(*plain);
    std::printf("  with nu = 0             %.4f mm (%s): %.1fx larger\n", s0.max_dev * 1e3,
                undamped(s0.max_dev_undamped).c_str(), s0.max_dev / std::max(s.max_dev, 1e-15));
  }
  std::printf("  final error             %.4f mm\n", r.final_error * 1e3);
  std::printf("  joint rates (max/limit) ");
  for (std::size_t i = 0; i < s.max_rate.size(); ++i)
    std::printf(" %.2f/%.4g", s.max_rate[i], r.limits[i].velocity);
  std::printf("\n  torques (max/limit)     ");
  for (std::size_t i = 0; i < s.max_tau.size(); ++i)
    std::printf(" %.2f/%.4g", s.max_tau[i], r.limits[i].effort);
  std::printf("\n  damped fraction         ");
  if (!s.damped_fraction.empty() && std::isnan(s.damped_fraction[0]))
    std::printf(" not recorded");
  else
    for (double f : s.damped_fraction) std::printf(" %.3f", f);
  std::printf("\n  controller per cycle    median %.2f us, p99 %.2f us over %zu cycles\n",
              percentile(r.cycle_times, 0.5) * 1e6, percentile(r.cycle_times, 0.99) * 1e6,
              r.cycle_times.size());
  if (r.distributed) {
    char per_cycle[64] = "messages per cycle not recorded";
    if (std::isfinite(r.distributed->messages_per_cycle))
      std::snprintf(per_cycle, sizeof per_cycle, "%.1f messages per cycle",
                    r.distributed->messages_per_cycle);
    std::printf("  lockstep (%s) %.0f cycles/s, %s\n", c.paced ? "paced" : "free-running",
                r.distributed->cycles_per_s, per_cycle);
  }
  if (c.paced && !r.start_lateness.empty()) {
    const auto late = std::count_if(r.start_lateness.begin(), r.start_lateness.end(),
                                    [](double t) { return t > 1e-3; });
    std::printf(
        "  paced start after its time median %.1f us, p99 %.1f us, max %.1f us; %ld over 1 ms\n",
        percentile(r.start_lateness, 0.5) * 1e6, percentile(r.start_lateness, 0.99) * 1e6,
        percentile(r.start_lateness, 1.0) * 1e6, static_cast<long>(late));
  }
}

}  // namespace jb::cli
