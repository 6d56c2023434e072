// jb: the jointblocks command line.
#include <CLI/CLI.hpp>
#include <iostream>

#include "assemble_command.hpp"
#include "demo_command.hpp"
#include "deploy_command.hpp"
#include "gen_command.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/common/log.hpp"
#include "module_command.hpp"
#include "robot_command.hpp"
#include "run_command.hpp"
#include "serve_command.hpp"
#include "test_command.hpp"
#include "view_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"jointblocks: an IEC 61499 function-block runtime and distributable joint modules"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("jb (jointblocks) ") + JB_VERSION);
  std::string level = "warn";
  app.add_option("--log-level", level,
                 "what the log (stderr) shows: trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.parse_complete_callback([&level] { jb::log::set_level(*jb::log::parse_level(level)); });
  int exit_code = 0;
  jb::cli::add_robot_command(app, exit_code);
  jb::cli::add_run_commands(app, exit_code);
  jb::cli::add_demo_command(app, exit_code);
  jb::cli::add_gen_command(app, exit_code);
  jb::cli::add_module_command(app, exit_code);
  jb::cli::add_assemble_command(app, exit_code);
  jb::cli::add_deploy_command(app, exit_code);
  jb::cli::add_serve_commands(app, exit_code);
  jb::cli::add_test_command(app, exit_code);
  jb::cli::add_view_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, exit code 2, for any malformed command line.
    std::string what = e.what();
    if (what == "A subcommand is required" && argc > 1) {
      // CLI11 says only that; name what was not understood.
      what = std::string("unknown command '") + argv[argc - 1] + "'";
    }
    std::cerr << "jb: " << what << " (see --help)\n";
    return jb::kExitBadInput;
  }
  return exit_code;
}
