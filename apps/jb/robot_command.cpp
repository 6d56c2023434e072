#include "robot_command.hpp"
#include "jointblocks/common/exit_codes.hpp"

#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <vector>

#include "cli_support.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"

namespace jb::cli {

namespace {

struct RobotArgs {
  std::string file;
  std::string base;
  std::string tip;
  bool json = false;
  std::string q, qd, qdd, xdot;
  int iterations = 20;
  double lambda = 0.0;
  double threshold = 0.0;
  std::string mode = "folded";
};

using Json = nlohmann::ordered_json;

/// Thrown inside a subcommand for bad input; caught below and turned into exit code 2.
struct BadInput {
  std::string message;
};

std::vector<double> parse_vector(const std::string& text, const std::string& option) {
  auto v = parse_numbers(text, option);
  if (!v) throw BadInput{v.error().message};
  return std::move(v).value();
}

std::vector<double> parse_joint_vector(const std::string& text, const std::string& option,
                                       const Chain& chain, bool required = true) {
  if (text.empty()) {
    if (required) throw BadInput{option + " is required"};
    return std::vector<double>(static_cast<std::size_t>(chain.size()), 0.0);
  }
  auto v = parse_vector(text, option);
  if (static_cast<int>(v.size()) != chain.size()) {
    throw BadInput{option + " has " + std::to_string(v.size()) + " values; the chain has " +
                   std::to_string(chain.size()) + " joints"};
  }
  return v;
}

/// A limit as JSON: infinite limits (a continuous joint) are null, JSON has no infinity.
Json finite_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Chain load(const RobotArgs& a) {
  auto chain = load_robot(a.file, a.base, a.tip);
  if (!chain) throw BadInput{chain.error().message};
  return std::move(chain).value();
}

std::string type_name(const JointModel& j) {
  return j.is_revolute() ? "revolute" : "prismatic";
}

Json vec(std::span<const double> v) {
  return Json(std::vector<double>(v.begin(), v.end()));
}

Json pose_json(const Pose& T) {
  Json R = Json::array();
  for (int r = 0; r < 3; ++r) R.push_back({T.R(r, 0), T.R(r, 1), T.R(r, 2)});
  return {{"p", vec(std::span<const double>(T.p.data(), 3))}, {"R", R}};
}

void print_vector(const std::string& name, std::span<const double> v) {
  std::cout << name << ":";
  for (double x : v) std::cout << ' ' << x;
  std::cout << '\n';
}

void run_info(const RobotArgs& a) {
  const Chain c = load(a);
  double total = 0.0;
  for (const auto& j : c.joints) total += j.link.mass;
  if (a.json) {
    Json joints = Json::array();
    for (int i = 0; i < c.size(); ++i) {
      const JointModel& j = c.joints[static_cast<std::size_t>(i)];
      const Vec3 axis = j.axis();
      const Vec3 point = j.axis_point();
      joints.push_back(Json{{"name", c.joint_names[static_cast<std::size_t>(i)]},
                            {"type", type_name(j)},
                            {"axis", vec(std::span<const double>(axis.data(), 3))},
                            {"axis_point", vec(std::span<const double>(point.data(), 3))},
                            {"lower", finite_or_null(j.limits.lower)},
                            {"upper", finite_or_null(j.limits.upper)},
                            {"velocity", finite_or_null(j.limits.velocity)},
                            {"effort", finite_or_null(j.limits.effort)},
                            {"mass", j.link.mass},
                            {"com", vec(std::span<const double>(j.link.com.data(), 3))}});
    }
    const Json out = {{"name", c.name},  {"base", c.base_link}, {"tip", c.tip_link},
                      {"dof", c.size()}, {"mass", total},       {"joints", joints},
                      {"notes", c.notes}};
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << "robot " << c.name << ": " << c.size() << " joints from '" << c.base_link << "' to '"
            << c.tip_link << "', moving mass " << total << " kg\n";
  for (int i = 0; i < c.size(); ++i) {
    const JointModel& j = c.joints[static_cast<std::size_t>(i)];
    const Vec3 axis = j.axis();
    std::cout << "  " << i + 1 << ". " << c.joint_names[static_cast<std::size_t>(i)] << " ("
              << type_name(j) << ") axis [" << axis.transpose() << "] limits [" << j.limits.lower
              << ", " << j.limits.upper << "] velocity " << j.limits.velocity << " effort "
              << j.limits.effort << ", link mass " << j.link.mass << " kg\n";
  }
  for (const std::string& note : c.notes) std::cout << "  note: " << note << '\n';
}

void run_fk(const RobotArgs& a) {
  const Chain c = load(a);
  const auto q = parse_joint_vector(a.q, "--q", c);
  const Pose T = forward_kinematics(c, q);
  if (a.json) {
    std::cout << Json({{"pose", pose_json(T)}}).dump(2) << '\n';
  } else {
    std::cout << "flange position [m]: " << T.p.transpose() << "\nrotation:\n" << T.R << '\n';
  }
}

void run_ik(const RobotArgs& a) {
  const Chain c = load(a);
  const auto q = parse_joint_vector(a.q, "--q", c);
  const auto xdot = parse_vector(a.xdot, "--xdot");
  if (xdot.size() != 6) {
    throw BadInput{"--xdot has " + std::to_string(xdot.size()) +
                   " values; a twist has 6 (vx,vy,vz,wx,wy,wz)"};
  }
  if (a.iterations < 1) throw BadInput{"--M must be at least 1"};
  if (!(a.lambda >= 0.0) || !(a.threshold >= 0.0)) {
    throw BadInput{"--lambda and --threshold must be non-negative"};
  }
  if (a.mode != "folded" && a.mode != "ring") throw BadInput{"--mode is 'ring' or 'folded'"};
  DpOptions opt;
  opt.iterations = a.iterations;
  opt.damping = DampingParams{a.lambda, a.threshold};
  opt.mode = a.mode == "ring" ? IterationMode::Ring : IterationMode::Folded;
  auto ws = std::make_unique<DpWorkspace>();
  std::vector<double> qdot(static_cast<std::size_t>(c.size()));
  const Twist x = Eigen::Map<const Twist>(xdot.data());
  const Twist residual = dp_solve(c, q, x, opt, qdot, *ws);
  std::vector<double> damping;
  for (int i = 0; i < c.size(); ++i)
    damping.push_back(ws->joints[static_cast<std::size_t>(i)].damping);
  if (a.json) {
    const Json out = {{"qdot", qdot},
                      {"residual", vec(std::span<const double>(residual.data(), 6))},
                      {"damping", damping}};
    std::cout << out.dump(2) << '\n';
  } else {
    print_vector("qdot", qdot);
    print_vector("residual", std::span<const double>(residual.data(), 6));
    print_vector("damping", damping);
  }
}

void run_id(const RobotArgs& a) {
  const Chain c = load(a);
  const auto q = parse_joint_vector(a.q, "--q", c);
  const auto qd = parse_joint_vector(a.qd, "--qd", c, false);
  const auto qdd = parse_joint_vector(a.qdd, "--qdd", c, false);
  std::vector<double> tau(static_cast<std::size_t>(c.size()));
  inverse_dynamics(c, q, qd, qdd, Vec3(0, 0, -9.81), tau);
  if (a.json) {
    std::cout << Json({{"tau", tau}}).dump(2) << '\n';
  } else {
    print_vector("tau", tau);
  }
}

}  // namespace

void add_robot_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RobotArgs>();
  CLI::App* robot =
      app.add_subcommand("robot", "Inspect a robot model (URDF or DH table) and solve");
  robot->require_subcommand(1);

  auto common = [&](CLI::App* sub) {
    sub->add_option("file", args->file, "robot model: .urdf, or .csv DH table")->required();
    sub->add_option("--base", args->base, "base link of the chain (URDF; default: the root)");
    sub->add_option("--tip", args->tip, "tip link of the chain (URDF; default: the one leaf)");
    sub->add_flag("--json", args->json, "print JSON");
  };
  auto wrap = [&exit_code, args](void (*fn)(const RobotArgs&)) {
    return [&exit_code, args, fn]() {
      try {
        fn(*args);
        exit_code = 0;
      } catch (const BadInput& e) {
        std::cerr << "jb robot: " << e.message << '\n';
        exit_code = kExitBadInput;
      }
    };
  };

  CLI::App* info = robot->add_subcommand("info", "joints, limits and masses of the chain");
  common(info);
  info->callback(wrap(run_info));

  CLI::App* fk = robot->add_subcommand("fk", "flange pose 0T_n for joint positions");
  common(fk);
  fk->add_option("--q", args->q, "joint positions, base to tip, comma-separated [rad, m]")
      ->required();
  fk->callback(wrap(run_fk));

  CLI::App* ik = robot->add_subcommand("ik", "one distributed DP solve: joint rates for a twist");
  common(ik);
  ik->add_option("--q", args->q, "joint positions [rad, m]")->required();
  ik->add_option("--xdot", args->xdot,
                 "flange twist vx,vy,vz,wx,wy,wz in the base frame [m/s, rad/s]")
      ->required();
  ik->add_option("--M", args->iterations, "forward iterations M")->capture_default_str();
  ik->add_option("--lambda", args->lambda, "lambda_max of the bell damping (p = lambda^2 at s = 0)")
      ->capture_default_str();
  ik->add_option("--threshold", args->threshold, "s0 of the bell damping (0: no damping)")
      ->capture_default_str();
  ik->add_option("--mode", args->mode, "ring (M passes) or folded (one pass from S_M xdot)")
      ->capture_default_str();
  ik->callback(wrap(run_ik));

  CLI::App* id = robot->add_subcommand("id", "inverse dynamics: joint torques (gravity -9.81 z)");
  common(id);
  id->add_option("--q", args->q, "joint positions [rad, m]")->required();
  id->add_option("--qd", args->qd, "joint rates [rad/s, m/s] (default 0)");
  id->add_option("--qdd", args->qdd, "joint accelerations [rad/s^2, m/s^2] (default 0)");
  id->callback(wrap(run_id));
}

}  // namespace jb::cli
