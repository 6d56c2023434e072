// The SCARA controller as a block network (examples/scara_line.sys through the loader, one
// resource, Bullet in torque mode): the controller's compute per cycle, from SimControl's CYCLE
// to the last SetTorque, as SimControl measures it inside the run (median and p99 of 1500
// cycles), for M = 20 and 100 in FOLDED and RING mode. The paper: 5 ms per torque computation
// at M = 100 (4DIAC, i5-4300M). The whole run (1500 cycles with Bullet, set-up included) is the
// iteration time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>

#include <fstream>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/scenario/tracking_run.hpp"
#include "snake_chain.hpp"

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

/// Runs the task once per iteration; the controller's compute time of every cycle of every run
/// (empty after an error, which the state reports).
std::vector<double> run_cycles(benchmark::State& state, const jb::scenario::TrackingTask& task,
                               const char* file_name) {
  const auto file = std::filesystem::temp_directory_path() / file_name;
  std::vector<double> times;
  for (auto _ : state) {
    auto r = jb::scenario::run_tracking(task, file);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return {};
    }
    times.insert(times.end(), r->cycle_times.begin(), r->cycle_times.end());
  }
  return times;
}

void BM_ScaraNetworkCycle(benchmark::State& state) {
  auto task = jb::scenario::paper_scara_task(JB_EXAMPLES_DIR);
  task.controller.iterations = static_cast<int>(state.range(0));
  task.controller.mode = state.range(1) ? "RING" : "FOLDED";
  const auto times = run_cycles(state, task, "jb_bench_scara.sys");
  if (times.empty()) return;
  state.counters["controller_median_us"] = percentile(times, 0.5) * 1e6;
  state.counters["controller_p99_us"] = percentile(times, 0.99) * 1e6;
  state.SetLabel(state.range(1) ? "ring" : "folded");
}
BENCHMARK(BM_ScaraNetworkCycle)
    ->ArgsProduct({{20, 100}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

// Generated chains (tests/support/snake_chain.hpp) of n joints tracking a 0.4 m line, the
// duration chosen by --duration auto's rule: the controller's compute per cycle against n, in
// FOLDED and RING mode (M = 20). It should grow linearly in n: every joint does a constant amount
// of work per pass.
jb::scenario::TrackingTask snake_task(int n) {
  jb::scenario::TrackingTask task;
  task.controller_model = task.sim_model = jb::test::write_snake_dh_table(n).string();
  task.controller.system = task.controller.application = "Snake" + std::to_string(n);
  task.controller.points = {jb::Vec3(0.5, -0.2, 0.4), jb::Vec3(0.5, 0.2, 0.4)};
  task.seed.assign(static_cast<std::size_t>(n), 0.1);
  task.timing = jb::scenario::TimingCheck::Auto;
  return task;
}

void BM_GeneratedChainCycle(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto task = snake_task(n);
  task.controller.mode = state.range(1) ? "RING" : "FOLDED";
  const auto times = run_cycles(state, task, "jb_bench_snake.sys");
  if (times.empty()) return;
  state.counters["controller_median_us"] = percentile(times, 0.5) * 1e6;
  state.counters["controller_p99_us"] = percentile(times, 0.99) * 1e6;
  state.counters["per_joint_us"] = percentile(times, 0.5) * 1e6 / n;
  state.SetLabel(state.range(1) ? "ring" : "folded");
}
BENCHMARK(BM_GeneratedChainCycle)
    ->ArgsProduct({{8, 16, 32, 64}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Loading the generated system of n joints (parse, types, blocks, connections; no run): the
// scale target is a 64-joint system in under 100 ms.
void BM_LoadGeneratedSystem(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto prepared = jb::scenario::prepare_controller(snake_task(n));
  if (!prepared) {
    state.SkipWithError(prepared.error().message.c_str());
    return;
  }
  const auto file = std::filesystem::temp_directory_path() / "jb_bench_snake_load.sys";
  std::ofstream(file) << prepared->system_text;
  jb::rt::SystemOptions options;
  options.registry = &jb::blocks::joint_block_registry();
  options.type_path = {jb::blocks::joint_types_dir()};
  for (auto _ : state) {
    auto sys = jb::rt::System::load(file, options);
    if (!sys) {
      state.SkipWithError(sys.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(sys);
  }
}
BENCHMARK(BM_LoadGeneratedSystem)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
