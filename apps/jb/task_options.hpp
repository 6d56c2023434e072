// The line-tracking task as command-line options: the robot, the line, the gains and the mode of
// the generated controller. Shared by `jb demo` (which runs it) and `jb gen` (which writes its
// system file), so that both take the same options and mean the same by them.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "jointblocks/common/result.hpp"
#include "jointblocks/scenario/tracking_run.hpp"

namespace jb::cli {

struct TaskArgs {
  std::string robot = "scara";
  std::string sim_model;
  int iterations = 20;
  double nu = 450.0;
  double psi = 50.0;
  double kd = 1000.0;
  double lambda = 0.2;
  double threshold = 0.15;
  double max_speed = 0.5;
  std::string duration = "1";  ///< seconds along the line, or "auto"
  bool force = false;          ///< run a duration the rehearsal says cannot be followed
  double settle = 0.5;
  std::string mode = "folded";
  std::string law = "quintic";
  std::string from, to, seed, base, tip;
  std::string q0, qd0;        ///< the start itself and its rates (a re-formed arm's)
  std::string task = "auto";  ///< pose, xyz, or auto (from the chain)
  bool paced = false;         ///< SIM_CONTROL.PACED: the arm in real time
};

/// Registers the options on `cmd` (the robot as its first positional argument).
void add_task_options(CLI::App* cmd, TaskArgs& a);
/// The options of the line and the controller only, for a command that finds its robot
/// elsewhere (`jb assemble`: from the modules present).
void add_line_options(CLI::App* cmd, TaskArgs& a);

/// The task the options describe, checked (exit code 2 material). `generator` names the command
/// in the generated file's comment.
Result<scenario::TrackingTask> make_task(const TaskArgs& a, const std::string& generator);

std::string upper(std::string s);

/// --task's text: "pose", or "xyz" and any of "rx", "ry", "rz" (rotations about the axes of the
/// flange frame), comma-separated, as LAST_LINK.TASK's selection. "yaw" (about the base's z)
/// sets *world_yaw: which flange axis that is, the chain tells (taken only where world_yaw is
/// given). Six numbers are weights (>= 0, not all zero) of the same components.
Result<Vec6> parse_task(const std::string& text, bool* world_yaw = nullptr);

}  // namespace jb::cli
