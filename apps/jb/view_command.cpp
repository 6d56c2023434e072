#include "view_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "jointblocks/common/exit_codes.hpp"

namespace jb::cli {

int write_run_view(const jb::view::ViewOptions& options, const std::string& who) {
  auto r = jb::view::write_view(options);
  if (!r) {
    std::cerr << who << ": the 3D view: " << r.error().message << '\n';
    return kExitBadInput;
  }
  for (const auto& note : r->notes) std::cerr << who << ": view: " << note << '\n';
  std::printf(
      "%s: wrote %s (%.1f MB): %zu bodies, %zu frames of %zu cycles (one every %zu), "
      "from %s; open it in a browser\n",
      who.c_str(), r->page.string().c_str(), static_cast<double>(r->page_bytes) / 1e6, r->bodies,
      r->frames, r->trace_rows, r->stride, r->model.string().c_str());
  return kExitOk;
}

void add_view_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<jb::view::ViewOptions>();
  auto* cmd = app.add_subcommand(
      "view",
      "Write RUN_DIR/view.html: the run replayed on its robot in 3D, one file that opens "
      "offline in a browser");
  cmd->add_option("RUN_DIR", options->run_dir, "a run's folder (jb demo's --out)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--model", options->model,
                  "the robot (URDF or DH table; default: summary.json's sim_model, the run "
                  "folder's copy first)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--base", options->base_link, "the chain's base link in a URDF");
  cmd->add_option("--tip", options->tip_link, "the chain's tip link in a URDF");
  cmd->add_option("-o,--output", options->page, "the page (default RUN_DIR/view.html)");
  cmd->add_option("--frame-rate", options->frame_rate,
                  "the most frames kept per second of the run (default 60)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->callback([&exit_code, options] { exit_code = write_run_view(*options, "jb view"); });
}

}  // namespace jb::cli
