#include "module_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_support.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/modules/arm_assembly.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "module_run_command.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using modules::SourcedModule;

struct ModuleArgs {
  std::string robot;  ///< split: the robot file
  std::string base, tip;
  std::vector<std::string> inputs;  ///< join, check: module files or folders of them
  std::string output;
  std::string name;  ///< join: the robot's name in the URDF
};

/// Module files named on the command line, a folder standing for its *.module files (in name
/// order, so that the messages do not depend on the file system).
Result<std::vector<SourcedModule>> read_modules(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        if (e.path().extension() == ".module") here.push_back(e.path().string());
      }
      if (ec) return Error{in + ": cannot list the folder (" + ec.message() + ")"};
      if (here.empty()) return Error{in + ": the folder holds no .module file"};
      std::sort(here.begin(), here.end());
      files.insert(files.end(), here.begin(), here.end());
    } else {
      files.push_back(in);
    }
  }
  std::vector<SourcedModule> out;
  for (const auto& f : files) {
    auto m = modules::load_module(f);
    if (!m) return m.error();
    out.push_back({std::move(m).value(), f});
  }
  return out;
}

int run_split(const ModuleArgs& a) {
  auto chain = load_robot(a.robot, a.base, a.tip);
  if (!chain) {
    std::cerr << "jb module split: " << chain.error().message << "\n";
    return kExitBadInput;
  }
  auto ms = modules::split_chain(*chain, a.robot);
  if (!ms) {
    std::cerr << "jb module split: " << ms.error().message << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  fs::create_directories(a.output, ec);
  for (std::size_t k = 0; k < ms->size(); ++k) {
    const auto& m = (*ms)[k];
    // The position in the name keeps a folder listing in chain order; the file says the rest.
    char prefix[32];
    std::snprintf(prefix, sizeof prefix, "%02zu_", k + 1);
    const fs::path file = fs::path(a.output) / (prefix + m.id + ".module");
    if (auto w = write_file(file, modules::module_xml(m)); !w) {
      std::cerr << "jb module split: " << w.error().message << "\n";
      return 1;
    }
  }
  std::printf("jb module split: wrote %zu module files to %s (%s, %s to %s)\n", ms->size(),
              a.output.c_str(), a.robot.c_str(), chain->base_link.c_str(), chain->tip_link.c_str());
  return 0;
}

Result<modules::AssembledArm> assemble_inputs(const ModuleArgs& a) {
  auto present = read_modules(a.inputs);
  if (!present) return present.error();
  return modules::assemble(*present);
}

int run_join(const ModuleArgs& a) {
  auto arm = assemble_inputs(a);
  if (!arm) {
    std::cerr << "jb module join: " << arm.error().message << "\n";
    return kExitBadInput;
  }
  const std::string name = a.name.empty() ? fs::path(a.output).stem().string() : a.name;
  // Read back before it is written: a joined file that would not load is not written.
  if (auto chain = modules::assembled_chain(*arm, name); !chain) {
    std::cerr << "jb module join: " << chain.error().message << "\n";
    return kExitBadInput;
  }
  if (auto w = write_file(a.output, modules::joined_urdf(*arm, name)); !w) {
    std::cerr << "jb module join: " << w.error().message << "\n";
    return 1;
  }
  std::printf("jb module join: wrote %s: %zu modules, base to %s\n", a.output.c_str(),
              arm->modules.size(), arm->tip_link().c_str());
  return 0;
}

int run_check(const ModuleArgs& a) {
  auto arm = assemble_inputs(a);
  auto chain = arm ? modules::assembled_chain(*arm, "arm") : Result<Chain>(arm.error());
  if (!chain) {
    std::cerr << "jb module check: " << chain.error().message << "\n";
    return kExitBadInput;
  }
  std::fputs(modules::describe_arm(*arm).c_str(), stdout);
  return 0;
}

}  // namespace

void add_module_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ModuleArgs>();
  CLI::App* module = app.add_subcommand(
      "module", "joint modules that describe themselves: split a robot, join modules, check");
  module->require_subcommand(1);

  CLI::App* split = module->add_subcommand("split", "write one module file per joint of a robot");
  split->add_option("robot", args->robot, "robot model: .urdf, or .csv DH table")->required();
  split->add_option("--base", args->base, "base link of the chain (URDF; default: the root)");
  split->add_option("--tip", args->tip, "tip link of the chain (URDF; default: the one leaf)");
  split->add_option("-o,--output", args->output, "the folder to write the .module files to")
      ->required();
  split->callback([args, &exit_code] { exit_code = run_split(*args); });

  CLI::App* join = module->add_subcommand("join", "write the URDF of the arm module files form");
  join->add_option("modules", args->inputs, "module files, or folders of .module files")
      ->required();
  join->add_option("-o,--output", args->output, "the .urdf file to write")->required();
  join->add_option("--name", args->name, "the robot's name (default: the output's stem)");
  join->callback([args, &exit_code] { exit_code = run_join(*args); });

  CLI::App* check = module->add_subcommand(
      "check", "report the arm module files form (modules in order, joints, reach), or why none");
  check->add_option("modules", args->inputs, "module files, or folders of .module files")
      ->required();
  check->callback([args, &exit_code] { exit_code = run_check(*args); });
  add_module_run_command(module, exit_code);
}

}  // namespace jb::cli
