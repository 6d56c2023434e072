// `jb demo scara --modules` (demo_modules.hpp). The swap is what a person at the arm does: the
// longer quill is plugged in beside the running one (refused: q3's output is taken), then the
// old one is pulled; the arm is held and re-formed once, with the new quill.
#include "demo_modules.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "arm_reformation.hpp"
#include "cli_support.hpp"
#include "jointblocks/common/child_process.hpp"
#include "jointblocks/common/data_dir.hpp"
#include "jointblocks/common/exit_codes.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Json = nlohmann::ordered_json;

/// The modules' processes, stopped (SIGTERM, then SIGKILL) however the demo ends.
struct ModuleProcesses {
  std::vector<ChildProcess> running;
  ~ModuleProcesses() {
    for (auto& p : running) p.stop(5000);
  }
};

/// Waits (until `done` or `within`) for `id` to be announced; false if it never is.
bool announced(const distributed::ModuleDirectory& d, const std::string& id,
               const std::atomic<bool>& done, std::chrono::milliseconds within) {
  const auto until = std::chrono::steady_clock::now() + within;
  std::uint64_t seen = 0;
  while (!done.load() && std::chrono::steady_clock::now() < until) {
    for (const auto& m : d.present())
      if (m.id == id) return true;
    seen = d.wait_change(seen, 50ms);
  }
  return false;
}

/// trace.csv: the arm's time, the generation, then q, qd and the torques of each joint.
Result<bool> write_modules_trace(const ArmTrace& trace, const fs::path& file) {
  std::ofstream out(file);
  int n = 0;
  for (const auto& g : trace.generations) n = std::max(n, g.dof);
  out << "t,generation";
  for (const char* what : {"q", "qd", "tau"})
    for (int j = 1; j <= n; ++j) out << ',' << what << j;
  out << '\n';
  char buf[40];
  for (const auto& g : trace.generations) {
    const auto dof = static_cast<std::size_t>(g.dof);
    for (std::size_t k = 0; k < g.written.load(); ++k) {
      std::snprintf(buf, sizeof buf, "%.6f", g.t0 + static_cast<double>(k) * g.dt);
      out << buf << ',' << g.generation;
      for (std::size_t part = 0; part < 3; ++part)
        for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
          out << ',';
          if (j < dof) {
            std::snprintf(buf, sizeof buf, "%.17g", g.rows[k * 3 * dof + part * dof + j]);
            out << buf;
          }
        }
      out << '\n';
    }
  }
  if (!out) return Error{"cannot write " + file.string()};
  return true;
}

/// The held moment of each change: the arm's time at the last cycle of the generation before.
Json reconfigurations(const ArmTrace& trace, const fs::path& record) {
  Json all = Json::array();
  std::ifstream in(record);
  const auto j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_array()) return all;
  for (const auto& c : j) {
    Json r = c;
    r["held_at_s"] = nullptr;
    const auto g = c.value("generation", std::uint64_t{0});
    for (std::size_t k = 1; k < trace.generations.size(); ++k)
      if (trace.generations[k].generation == g) {
        const auto& before = trace.generations[k - 1];
        if (before.written.load() > 0)
          r["held_at_s"] = before.t0 + static_cast<double>(before.written.load() - 1) * before.dt;
      }
    r.erase("generation");
    r["generation_after"] = g;
    all.push_back(r);
  }
  return all;
}

/// modules.png: the joints over the arm's time, the hold and re-formation marked.
Result<bool> plot(const fs::path& dir, const Json& changes, int dof) {
  std::ofstream g(dir / "modules.gp");
  g << "# The joints of jb demo scara --modules over the arm's time: gnuplot modules.gp\n"
    << "set terminal pngcairo size 1100,600\nset output 'modules.png'\n"
    << "set datafile separator ','\nset key outside right\nset grid\n"
    << "set xlabel 'arm time (s)'\nset ylabel 'q (rad; m for the quill)'\n"
    << "set title 'The SCARA from its modules: the quill swapped while it tracks'\n";
  for (const auto& c : changes) {
    if (c["held_at_s"].is_null()) continue;
    const double t = c["held_at_s"].get<double>();
    std::string after =
        c["resumed_after_ms"].is_null()
            ? std::string("not re-formed")
            : std::to_string(static_cast<int>(c["resumed_after_ms"].get<double>())) + " ms later";
    g << "set arrow from " << t << ", graph 0 to " << t << ", graph 1 nohead lw 2 lc 'red'\n"
      << "set label 'held, re-formed " << after << "' at " << t << ", graph 0.95 offset 1,0\n";
  }
  g << "plot ";
  for (int j = 1; j <= dof; ++j)
    g << (j > 1 ? ", " : "") << "'trace.csv' using 1:" << (2 + j) << " with lines title 'q" << j
      << "'";
  g << "\n";
  g.close();
  if (!g) return Error{"cannot write " + (dir / "modules.gp").string()};
  if (!on_path("gnuplot")) {
    std::cerr << "jb demo: gnuplot is not installed: modules.gp is written, modules.png is not\n";
    return false;
  }
  if (auto run = run_program({"gnuplot", "modules.gp"}, dir, dir / "gnuplot.log"); !run)
    return run.error();
  return fs::exists(dir / "modules.png");
}

}  // namespace

int run_modules_demo(const TaskArgs& task, const std::string& out, bool plots, int domain,
                     const std::string& watchdog) {
  const fs::path dir = out;
  std::error_code ec;
  fs::create_directories(dir / "modules", ec);
  const std::string jb = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::cerr << "jb demo: cannot find the jb executable: " << ec.message() << "\n";
    return 1;
  }
  const fs::path modules = data_dir("examples") / "modules";
  const std::string robot = "demo-" + std::to_string(::getpid());
  if (domain < 0) {
    const char* env = std::getenv("JB_DDS_DOMAIN");
    domain = env ? std::atoi(env) : 0;
  }
  ModuleProcesses processes;
  auto start = [&](const fs::path& file) -> bool {
    auto p = ChildProcess::spawn(
        {jb, "module", "run", file.string(), "--robot", robot, "--domain", std::to_string(domain)},
        dir / "modules" / (file.stem().string() + ".log"));
    if (!p) std::cerr << "jb demo: " << p.error().message << "\n";
    if (p) processes.running.push_back(std::move(*p));
    return static_cast<bool>(p);
  };
  for (const char* f : {"01_q1", "02_q2", "03_q3", "04_q4"})
    if (!start(modules / "scara" / (std::string(f) + ".module"))) return 1;
  auto participant = distributed::robot_participant(robot, domain, {}, {});
  if (!participant) {
    std::cerr << "jb demo: " << participant.error().message << "\n";
    return 1;
  }
  auto directory = distributed::ModuleDirectory::create(**participant, robot);
  auto placements = distributed::PlacementWriter::create(**participant, robot);
  if (!directory || !placements) {
    std::cerr << "jb demo: "
              << (!directory ? directory.error().message : placements.error().message) << "\n";
    return 1;
  }
  std::atomic<bool> done{false};
  for (const char* id : {"q1", "q2", "q3", "q4"})
    if (!announced(**directory, id, done, 30s)) {
      std::cerr << "jb demo: module " << id << " did not announce itself within 30 s (see "
                << (dir / "modules").string() << ")\n";
      return kExitPeersMissing;
    }
  AssembleArgs a;
  static_cast<TaskArgs&>(a) = task;
  if (a.from.empty()) {
    // A line the arm can follow again from wherever it is held (the paper's crosses the base).
    a.from = "0.55,0.25,0.16";
    a.to = "0.35,0.5,0.16";
    if (a.duration == "1") a.duration = "2";
  }
  a.robot_name = robot;
  a.expect = 4;
  a.out = dir.string();
  a.domain = domain;
  if (!watchdog.empty()) a.watchdog = watchdog;
  ArmTrace trace;
  a.trace = &trace;
  std::printf(
      "jb demo: the SCARA from four module processes (%s); the quill is swapped for %s "
      "at 40 %% of the line\n",
      (modules / "scara").string().c_str(),
      (modules / "parts" / "q4_long.module").string().c_str());
  std::fflush(stdout);
  // The swap, at 40 % of the first generation's cycles: the new quill plugged in, then the old
  // one pulled.
  std::thread swapper([&] {
    while (!done.load() && trace.begun.load() < 1) std::this_thread::sleep_for(5ms);
    if (done.load()) return;
    const ArmTrace::Generation& first = trace.generations.front();
    const std::size_t cycles = first.rows.size() / (3 * static_cast<std::size_t>(first.dof)) - 2;
    while (!done.load() && first.written.load() < cycles * 2 / 5) std::this_thread::sleep_for(1ms);
    if (done.load() || !start(modules / "parts" / "q4_long.module")) return;
    if (!announced(**directory, "q4_long", done, 30s)) return;
    processes.running[3].stop(5000);
  });
  const int code = run_arm(a, **directory, **placements, (*directory)->present());
  done.store(true);
  swapper.join();
  const Json changes = reconfigurations(trace, dir / "reconfigurations.json");
  if (auto w = write_modules_trace(trace, dir / "trace.csv"); !w) {
    std::cerr << "jb demo: " << w.error().message << "\n";
    return 1;
  }
  Json summary;
  summary["robot"] = "scara";
  summary["from_modules"] = true;
  summary["line"] = {{"from", a.from}, {"to", a.to}, {"duration", a.duration}};
  summary["generations"] = Json::array();
  for (const auto& g : trace.generations)
    summary["generations"].push_back({{"generation", g.generation},
                                      {"modules", g.modules},
                                      {"t0_s", g.t0},
                                      {"cycles", g.written.load()}});
  summary["reconfiguration"] = changes.empty() ? Json() : changes.front();
  summary["reconfigurations"] = changes;
  summary["exit_code"] = code;
  if (auto w = write_file(dir / "summary.json", summary.dump(2) + "\n"); !w) {
    std::cerr << "jb demo: " << w.error().message << "\n";
    return 1;
  }
  bool plotted = false;
  if (plots) {
    auto p = plot(dir, changes, 4);
    if (!p) {
      std::cerr << "jb demo: plots: " << p.error().message << "\n";
      return 1;
    }
    plotted = *p;
  }
  if (changes.empty())
    std::printf("jb demo: the line ended before the quill was swapped: no reconfiguration\n");
  else
    std::printf("jb demo: %s; held at %s s of the arm's time, re-formed %s ms later\n",
                changes.front()["change"].get<std::string>().c_str(),
                changes.front()["held_at_s"].dump().c_str(),
                changes.front()["resumed_after_ms"].dump().c_str());
  std::printf("  wrote %s/{summary.json, trace.csv, reconfigurations.json, controller.sys%s}\n",
              dir.string().c_str(), plotted ? ", modules.png" : "");
  return code;
}

}  // namespace jb::cli
