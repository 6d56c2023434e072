#include "generation_run.hpp"

#include <algorithm>

#include "device_run.hpp"

namespace jb::cli {

GenerationRun::GenerationRun(const AssembleArgs& a, const std::filesystem::path& system,
                             const std::string& partition, ArmTrace::Generation* trace) {
  if (trace) {
    // Preallocated rows: the observer runs on SIM_CONTROL's thread and allocates nothing.
    control.observe = [trace](std::span<const double> q, std::span<const double> qd,
                              std::span<const double> tau) {
      const auto n = static_cast<std::size_t>(trace->dof);
      const std::size_t k = trace->written.load(std::memory_order_relaxed);
      if ((k + 1) * 3 * n > trace->rows.size() || q.size() != n) return;
      double* row = trace->rows.data() + k * 3 * n;
      std::copy(q.begin(), q.end(), row);
      std::copy(qd.begin(), qd.end(), row + n);
      for (std::size_t j = 0; j < n; ++j) row[2 * n + j] = j < tau.size() ? tau[j] : 0.0;
      trace->written.store(k + 1, std::memory_order_release);
    };
  }
  for (std::size_t k = 0; k < 2; ++k) {
    threads_[k] = std::thread([this, &a, system, partition, k] {
      RunArgs run;
      run.file = system.string();
      run.device = k == 0 ? "Task" : "Sim";
      run.domain = a.domain;  // -1: $JB_DDS_DOMAIN or 0, as the announcements
      run.partition = partition;
      run.interfaces = a.interfaces;
      run.peers = a.peers;
      run.watchdog = a.watchdog;
      run.hold = a.hold;
      run.control = &control;
      codes_[k] = run_device_with_signals(run, outcomes_[k]);
      ended_.fetch_add(1);
    });
  }
}

}  // namespace jb::cli
