// The SCARA controller as a block network (examples/scara_line.sys through the loader, one
// resource, Bullet in torque mode): the controller's compute per cycle, from SimControl's CYCLE
// to the last SetTorque, as SimControl measures it inside the run (median and p99 of 1500
// cycles), for M = 20 and 100 in FOLDED and RING mode. The paper: 5 ms per torque computation
// at M = 100 (4DIAC, i5-4300M). The whole run (1500 cycles with Bullet, set-up included) is the
// iteration time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>

#include "jointblocks/scenario/tracking_run.hpp"

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void BM_ScaraNetworkCycle(benchmark::State& state) {
  auto task = jb::scenario::paper_scara_task(JB_EXAMPLES_DIR);
  task.controller.iterations = static_cast<int>(state.range(0));
  task.controller.mode = state.range(1) ? "RING" : "FOLDED";
  const auto file = std::filesystem::temp_directory_path() / "jb_bench_scara.sys";
  std::vector<double> times;
  for (auto _ : state) {
    auto r = jb::scenario::run_tracking(task, file);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    times.insert(times.end(), r->cycle_times.begin(), r->cycle_times.end());
  }
  state.counters["controller_median_us"] = percentile(times, 0.5) * 1e6;
  state.counters["controller_p99_us"] = percentile(times, 0.99) * 1e6;
  state.SetLabel(state.range(1) ? "ring" : "folded");
}
BENCHMARK(BM_ScaraNetworkCycle)
    ->ArgsProduct({{20, 100}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
