// A histogram of cycle times that one thread at a time fills (the one that completes a cycle)
// and any other thread reads, with no lock and no allocation: fixed bins, one relaxed atomic
// each. The bins are log-spaced, ten a decade from 10 us to 100 ms (bin i holds
// [edge(i), edge(i+1)), edge(i) = 10 us * 10^(i/10)); a time under 10 us counts in the first
// bin, one of 100 ms or more in the last. A lockstep cycle of a few hundred us and a 15 ms
// watchdog both fall well inside.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace jb {

class CycleHistogram {
 public:
  static constexpr std::size_t kBins = 40;
  /// The lower edge of bin i (i = kBins: the upper edge of the last), in microseconds.
  static double edge_us(std::size_t i) {
    return 10.0 * std::pow(10.0, static_cast<double>(i) / 10.0);
  }

  /// One cycle of `ns` nanoseconds (wait-free).
  void record(std::int64_t ns) {
    counts_[bin_of(ns)].fetch_add(1, std::memory_order_relaxed);
    last_ns_.store(ns, std::memory_order_relaxed);
    cycles_.fetch_add(1, std::memory_order_release);
  }
  /// The bin a time falls in.
  static std::size_t bin_of(std::int64_t ns) {
    // ns >= 1e4 (10 us) here; floor(10 log10(us / 10)) is the bin.
    if (ns < 10'000) return 0;
    const double b = std::floor(10.0 * std::log10(static_cast<double>(ns) / 10'000.0));
    return static_cast<std::size_t>(std::min<double>(b, kBins - 1));
  }
  std::uint64_t cycles() const { return cycles_.load(std::memory_order_acquire); }
  /// The last cycle's time (ns), 0 before the first.
  std::int64_t last_ns() const { return last_ns_.load(std::memory_order_relaxed); }
  /// The counts now (each bin read once: a cycle recorded meanwhile may be in some and not yet
  /// in cycles(), which a display does not mind).
  std::array<std::uint64_t, kBins> counts() const {
    std::array<std::uint64_t, kBins> out{};
    for (std::size_t i = 0; i < kBins; ++i) out[i] = counts_[i].load(std::memory_order_relaxed);
    return out;
  }

 private:
  std::array<std::atomic<std::uint64_t>, kBins> counts_{};
  std::atomic<std::int64_t> last_ns_{0};
  std::atomic<std::uint64_t> cycles_{0};
};

}  // namespace jb
