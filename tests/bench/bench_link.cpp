// One adapter message between two processes, the way a link between devices carries it: a
// KIN_LINK backward message (TIP and V: 4 + 7*8 + 6*8 bytes of the wire format behind the link
// number) through jb_dds's transport (DDS topic per device pair, best-effort, UDP on loopback),
// echoed back by a second process forked at start. Each iteration is one round trip; the
// counters give the one-way latency (half the round trip) as median and p99 over all of them.
// The runtime's own part at each end (post, dispatch) is tens of nanoseconds beside it.
//   build/bin/bench_link --benchmark_min_time=5
#include <benchmark/benchmark.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "jointblocks/dds/dds_transport.hpp"

namespace {

constexpr std::size_t kMessage = 4 + 7 * 8 + 6 * 8;  // link number, TIP (pose), V (twist)
std::string g_partition;

int echo() {
  auto p = jb::dds::Participant::create({0, g_partition, {}, {}, 64});
  if (!p) return 2;
  jb::dds::DdsTransport t(**p, "bench_link");
  auto out = t.outbound("B", "A", kMessage);
  if (!out) return 2;
  jb::rt::Transport::Outbound* back = *out;
  auto in = t.inbound("A", "B", kMessage,
                      [back](std::uint64_t, std::uint64_t cycle, std::span<const std::byte> bytes) {
                        back->send(bytes, cycle);
                      });
  if (!in) return 2;
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // until the parent goes
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void BM_AdapterMessageBetweenProcesses(benchmark::State& state) {
  auto p = jb::dds::Participant::create({0, g_partition, {}, {}, 64});
  if (!p) {
    state.SkipWithError(p.error().message.c_str());
    return;
  }
  jb::dds::DdsTransport t(**p, "bench_link");
  std::atomic<std::uint64_t> echoed{0};
  auto out = t.outbound("A", "B", kMessage);
  auto in = t.inbound("B", "A", kMessage,
                      [&echoed](std::uint64_t, std::uint64_t cycle, std::span<const std::byte>) {
                        echoed.store(cycle, std::memory_order_release);
                      });
  if (!out || !in) {
    state.SkipWithError("cannot open the topics");
    return;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((!(*out)->connected() || !(*in)->connected()) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the echo's side matched too
  std::vector<std::byte> message(kMessage, std::byte{0x5a});
  std::vector<double> rtt;
  rtt.reserve(1 << 20);
  std::uint64_t k = 0;
  for (auto _ : state) {
    ++k;
    const auto t0 = std::chrono::steady_clock::now();
    (*out)->send(message, k);
    const auto deadline = t0 + std::chrono::milliseconds(100);
    while (echoed.load(std::memory_order_acquire) != k) {
      if (std::chrono::steady_clock::now() > deadline) break;  // lost (best-effort): resend next
    }
    rtt.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  state.counters["one_way_median_us"] = percentile(rtt, 0.5) * 1e6 / 2;
  state.counters["one_way_p99_us"] = percentile(rtt, 0.99) * 1e6 / 2;
}
BENCHMARK(BM_AdapterMessageBetweenProcesses)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  g_partition = "jb-bench-link-" + std::to_string(getpid());
  const pid_t child = fork();
  if (child == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    return echo();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
  return 0;
}
