// The whole torque controller of a serial robot as an IEC 61499 system file, generated from the
// robot's model: n JOINT_MODULE instances between FIRST_LINK and LAST_LINK, with PATH_PLANNER,
// ERROR_VAL and SIM_CONTROL (Fig. 4 of the paper), in one device. Each joint module receives
// only its own joint's parameters. The text is what a user would draw in the 4diac IDE (with a
// layout); `jb demo` runs it through the same loader as any .sys file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "jointblocks/robot/chain.hpp"

namespace jb::scenario {

/// Where the blocks run: all in one device, or one device per joint module (the paper's
/// distribution: Joint1..Jointn, Task for PATH_PLANNER and ERROR_VAL, Sim for SIM_CONTROL).
enum class DeviceLayout { Single, PerJoint };

struct ControllerSystemOptions {
  std::string system = "Controller";    ///< System name
  std::string application = "Control";  ///< Application name
  std::string comment;                  ///< a comment placed at the top of the file
  std::string drive = "arm";            ///< the simulated arm's name
  std::string model;                    ///< SIM_CONTROL.MODEL: the robot file the simulator loads
  std::string base_link;                ///< SIM_CONTROL.BASE: the model's base link (empty: root)
  std::string tip_link;                 ///< SIM_CONTROL.TIP: the model's tip link (empty: its leaf)
  std::vector<double> q0;               ///< SIM_CONTROL.Q0: the start configuration
  std::vector<double> qd0;              ///< SIM_CONTROL.QD0: its rates (empty: at rest)
  std::vector<Vec3> points;             ///< PATH_PLANNER.POINTS (metres)
  std::vector<double> durations = {1.0};  ///< PATH_PLANNER.DURATIONS (seconds)
  std::string law = "QUINTIC";
  int iterations = 20;             ///< FIRST_LINK.ITERATIONS (M)
  std::string mode = "FOLDED";     ///< FIRST_LINK.MODE
  double psi = 50.0;               ///< ERROR_VAL.PSI
  double nu = 450.0;               ///< ERROR_VAL.NU
  double max_speed = 0.5;          ///< ERROR_VAL.MAX_SPEED
  double lambda = 0.2;             ///< KINEMATICS.LAMBDA
  double threshold = 0.15;         ///< KINEMATICS.THRESHOLD
  double kd = 1000.0;              ///< DYNAMICS.KD
  std::int64_t dt_ns = 1'000'000;  ///< the control period (and the simulator's step)
  std::uint32_t cycles = 0;        ///< SIM_CONTROL.CYCLES (0: run until stopped)
  bool paced = false;              ///< SIM_CONTROL.PACED: the arm in real time
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  Vec6 task = Vec6::Ones();  ///< LAST_LINK.TASK and FIRST_LINK.TASK: what is tracked, or weights
  DeviceLayout devices = DeviceLayout::Single;
};

/// The .sys text. Joints given by DH rows (chain.dh_rows) use KIND 'DH'; others 'FRAMES' with
/// the exact constant frames of the model.
std::string controller_system_xml(const Chain& chain, const ControllerSystemOptions& options);

/// An IEC literal for a double that reads back to the same bits (e.g. "0.10000000000000001").
std::string exact_literal(double v);

}  // namespace jb::scenario
