#include "demo_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>

#include "cli_support.hpp"
#include "jointblocks/common/log.hpp"

#include "jointblocks/robot/algorithms.hpp"

namespace jb::cli {
namespace {

namespace fs = std::filesystem;

/// Sum of the joints' damping p_i over the plane of the path's start (its height and the start
/// orientation), found by a raster of pose solves each seeded with its neighbour's solution.
Result<bool> write_damping_map(const fs::path& file, const Chain& chain,
                               const scenario::TrackingRecord& r,
                               const scenario::TrackingTask& task) {
  const auto& pts = task.controller.points;
  Pose target = forward_kinematics(chain, r.q0);
  // The extent: the path's bounding box grown to the arm's reach in that plane.
  double reach = 0.0;
  for (const auto& j : chain.joints) reach += j.before.p.norm() + j.after.p.norm();
  Vec3 lo = pts.front(), hi = pts.front();
  for (const Vec3& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = 0.15 * std::max((hi - lo).head<2>().norm(), 0.2);
  const double x0 = std::max(lo.x() - margin, -reach), x1 = std::min(hi.x() + margin, reach);
  const double y0 = std::max(lo.y() - margin, -reach), y1 = std::min(hi.y() + margin, reach);
  const int cells = 70;
  DpWorkspace ws;
  const DampingParams damping{task.controller.lambda, task.controller.threshold};
  std::ostringstream out;
  std::vector<double> row_seed = r.q0;
  std::mt19937 random(11);
  for (int iy = 0; iy <= cells; ++iy) {
    std::vector<double> seed = row_seed;
    bool first = true;
    for (int ix = 0; ix <= cells; ++ix) {
      target.p = Vec3(x0 + (x1 - x0) * ix / cells, y0 + (y1 - y0) * iy / cells, pts.front().z());
      PoseSolution s = solve_pose(chain, target, seed, 80);
      // Another branch (the other elbow, a joint limit in the way): retry from spread seeds.
      for (int retry = 0; retry < 6 && !(s.position_error < 1e-5); ++retry) {
        std::vector<double> other;
        for (const auto& j : chain.joints) {
          const double l = std::isfinite(j.limits.lower) ? j.limits.lower : -3.14;
          const double u = std::isfinite(j.limits.upper) ? j.limits.upper : 3.14;
          other.push_back(std::uniform_real_distribution<double>(l, u)(random));
        }
        s = solve_pose(chain, target, other, 150);
      }
      if (s.position_error < 1e-5) {
        seed = s.q;
        if (first) row_seed = s.q;
        first = false;
        dp_backward(chain, s.q, damping, ws);
        double p = 0.0;
        for (int i = 0; i < chain.size(); ++i) p += ws.joints[static_cast<std::size_t>(i)].damping;
        out << target.p.x() * 1e3 << "," << target.p.y() * 1e3 << "," << p << "\n";
      } else {
        out << target.p.x() * 1e3 << "," << target.p.y() * 1e3 << ",NaN\n";
      }
    }
    out << "\n";
  }
  return write_file(file, out.str());
}

std::string shade(double ymax) {
  return "\"trace.csv\" using \"t\":(column(\"damped\") > 0.5 ? " + std::to_string(ymax) + " : -" +
         std::to_string(ymax) + ") with filledcurves y1=-" + std::to_string(ymax) +
         " fs transparent solid 0.18 noborder lc rgb \"red\" title \"damped\"";
}

}  // namespace

Result<bool> render_plots(const fs::path& dir, const scenario::TrackingRecord& r,
                          const scenario::TrackingRecord* plain, const Chain& chain,
                          const scenario::TrackingTask& task) {
  if (auto w = write_damping_map(dir / "damping_map.dat", chain, r, task); !w) return w;
  const int n = r.n;
  const auto nn = static_cast<std::size_t>(n);
  double rate_max = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    for (std::size_t i = 0; i < nn; ++i) rate_max = std::max(rate_max, std::abs(r.qd[k * nn + i]));
  rate_max = std::max(1.1 * rate_max, 0.1);
  double dev_max = 0.0;
  for (double d : r.deviation) dev_max = std::max(dev_max, d * 1e3);
  if (plain)
    for (double d : plain->deviation) dev_max = std::max(dev_max, d * 1e3);
  dev_max = std::max(1.1 * dev_max, 1e-3);
  const Vec3 a = task.controller.points.front() * 1e3;
  const Vec3 b = task.controller.points.back() * 1e3;
  const Vec3 d = (b - a).normalized();

  std::ostringstream g;
  g << "# Renders the demo's figures: gnuplot plots.gp (in this directory)\n"
    << "set datafile separator ','\nset terminal pngcairo size 1100,700 font 'Sans,11'\n"
    << "set grid\n";
  // The desired line as inline data (no shell command inside the script).
  g << "$line << EOD\n"
    << a.x() << "," << a.y() << "," << a.z() << "\n"
    << b.x() << "," << b.y() << "," << b.z() << "\nEOD\n";
  // Fig. 3: the path, and its deviation from the line along it, with and without nu.
  g << "set output 'path.png'\nset multiplot layout 1,2 title 'Path in the plane (Fig. 3): nu = "
    << task.controller.nu << " against nu = 0'\n"
    << "set size ratio -1\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\n"
    << "plot $line using 1:2 with lines lw 6 lc rgb '#dddddd' title 'desired line', "
    << "'trace.csv' using (1000*column('x')):(1000*column('y')) with lines lw 2 lc rgb 'blue' "
       "title 'flange, nu > 0'";
  if (plain)
    g << ", 'trace_nu0.csv' using (1000*column('x')):(1000*column('y')) with lines lw 1 lc rgb "
         "'orange' title 'flange, nu = 0'";
  g << "\nset size noratio\nset xlabel 'distance along the line (mm)'\n"
    << "set ylabel 'deviation from the line (mm)'\nset yrange [0:" << dev_max << "]\n"
    << "along(x,y) = (1000*x - " << a.x() << ")*" << d.x() << " + (1000*y - " << a.y() << ")*"
    << d.y() << "\n"
    << "plot 'trace.csv' using (along(column('x'),column('y'))):(1000*column('deviation')) "
       "with lines lw 2 lc rgb 'blue' title 'nu > 0'";
  if (plain)
    g << ", 'trace_nu0.csv' using (along(column('x'),column('y'))):(1000*column('deviation')) with "
         "lines lw 1 lc rgb 'orange' title 'nu = 0'";
  g << "\nunset multiplot\nset yrange [*:*]\n";
  // Fig. 5 b: the damping over the workspace.
  g << "set output 'damping_map.png'\n"
    << "set title 'Damping over the workspace (Fig. 5b): sum of p_i at z = " << a.z()
    << " mm; blue: none, white: out of reach'\nset size ratio -1\nset "
       "xlabel 'x (mm)'\nset ylabel 'y (mm)'\n"
    << "set view map\nset palette defined (0 '#dce9f7', 0.02 '#fff3a0', 0.4 'orange', 1 'red')\n"
    << "set datafile missing 'NaN'\nset cbrange [0:*]\nset cblabel 'sum of p_i'\n"
    << "splot 'damping_map.dat' using 1:2:3 with pm3d notitle, $line using 1:2:(0) with lines "
       "lw 2 lc rgb 'blue' title 'path'\n"
    << "unset view\nset size noratio\n";
  // Fig. 6: joint rates with the damped spans.
  g << "set output 'joint_rates.png'\nset title 'Joint rates with the damped spans shaded (Fig. "
       "6)'\n"
    << "set xlabel 't (s)'\nset ylabel 'joint rate (rad/s; m/s for a prismatic joint)'\n"
    << "set yrange [-" << rate_max << ":" << rate_max << "]\nplot " << shade(rate_max);
  for (int i = 1; i <= n; ++i)
    g << ", 'trace.csv' using 't':'qd" << i << "' with lines lw 2 title '"
      << (static_cast<std::size_t>(i - 1) < r.joint_names.size() ? r.joint_names[i - 1]
                                                                 : "q" + std::to_string(i))
      << "'";
  g << "\nset yrange [*:*]\n";
  // The tracking error over time.
  g << "set output 'tracking_error.png'\nset title 'Tracking error'\nset xlabel 't (s)'\n"
    << "set ylabel 'mm'\nset logscale y\nset yrange [1e-5:*]\n"
    << "plot 'trace.csv' using 't':(1000*column('deviation')) with lines lw 2 lc rgb 'blue' "
       "title 'distance from the line', 'trace.csv' using "
       "'t':(1000*sqrt((column('x')-column('x_des'))**2"
       " + (column('y')-column('y_des'))**2 + (column('z')-column('z_des'))**2)) with lines lw 1 "
       "lc rgb 'black' title 'distance from the waypoint'";
  if (plain)
    g << ", 'trace_nu0.csv' using 't':(1000*column('deviation')) with lines lw 1 lc rgb 'orange' "
         "title 'distance from the line, nu = 0'";
  g << "\n";
  if (auto w = write_file(dir / "plots.gp", g.str()); !w) return w;
  if (!on_path("gnuplot")) {
    log::warn(
        "gnuplot is not installed: the data and plots.gp are written, the figures are not "
        "(scripts/setup.sh installs it)");
    return false;
  }
  if (auto run = run_program({"gnuplot", "plots.gp"}, dir, dir / "gnuplot.log"); !run)
    return Error{run.error().message};
  for (const char* png : {"path.png", "damping_map.png", "joint_rates.png", "tracking_error.png"}) {
    std::error_code ec;
    if (fs::file_size(dir / png, ec) == 0 || ec)
      return Error{"gnuplot wrote no " + (dir / png).string() + "; see " +
                   (dir / "gnuplot.log").string()};
  }
  return true;
}

}  // namespace jb::cli
