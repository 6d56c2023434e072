// A message between two resources over FORTE's IP layer, block to block, as two devices on one
// host exchange it: PUBLISH_2 (an LREAL and a DINT, ASN.1 encoded into its INIT-sized buffer, one
// UDP datagram on loopback) -> SUBSCRIBE_2 on another resource's thread (its socket's thread,
// the mailbox, decode) -> PUBLISH_2 back -> SUBSCRIBE_2 here. Each iteration is one round trip;
// the counter gives the one-way time (half of it). Both resources run on threads of their own,
// as `jb run` runs them; this machine has 2 cores, and 4 threads take part.
//   build/bin/bench_fbdk --benchmark_min_time=3
// BM_EncodeKinLinkMessage is the encoding alone of a link's message (a pose and a twist, 13
// LREAL), into a buffer sized once.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/fbdk_asn1.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/resource.hpp"

namespace {

using namespace jb::rt;

/// Counts the events that reach one block's input: how the benchmark sees an arrival.
struct Arrivals final : DispatchObserver {
  const Block* block = nullptr;
  std::atomic<long> n{0};
  void dispatched(const Resource&, const EventTarget& t) override {
    if (t.block == block) n.fetch_add(1, std::memory_order_release);
  }
};

NetworkSpec side(const std::string& out_id, const std::string& in_id, bool echo) {
  NetworkSpec s;
  s.blocks.push_back(
      {"PUB",
       "PUBLISH_2",
       {{"QI", "TRUE", {}}, {"ID", out_id, {}}, {"SD_1", "LREAL#1.5", {}}, {"SD_2", "DINT#7", {}}},
       {},
       {}});
  s.blocks.push_back({"SUB", "SUBSCRIBE_2", {{"QI", "TRUE", {}}, {"ID", in_id, {}}}, {}, {}});
  s.blocks.push_back({"LAND", "E_CTU", {}, {}, {}});  // where an arrival is seen
  s.blocks.push_back({"X", "F_ADD", {{"IN2", "LREAL#0.0", {}}}, {}, {}});
  s.blocks.push_back({"N", "F_ADD", {{"IN2", "DINT#0", {}}}, {}, {}});
  s.connections.push_back({ConnectionKind::Data, "SUB.RD_1", "X.IN1", {}});
  s.connections.push_back({ConnectionKind::Data, "SUB.RD_2", "N.IN1", {}});
  s.connections.push_back({ConnectionKind::Event, "SUB.IND", echo ? "PUB.REQ" : "LAND.CU", {}});
  return s;
}

void BM_FbdkRoundTripBetweenResources(benchmark::State& state) {
  TypeLibrary types;
  types.registry = &jb::blocks::standard_registry();
  Device device("bench", false);
  Resource& a = device.add_resource("A");
  Resource& b = device.add_resource("B");
  Placement pa, pb;
  pa.default_resource = &a;
  pb.default_resource = &b;
  auto na = build_network(side("fbdk[].ip[127.0.0.1:61711]", "fbdk[].ip[127.0.0.1:61712]", false),
                          types, pa);
  auto nb = build_network(side("fbdk[].ip[127.0.0.1:61712]", "fbdk[].ip[127.0.0.1:61711]", true),
                          types, pb);
  if (!na || !nb) {
    state.SkipWithError((!na ? na.error() : nb.error()).message.c_str());
    return;
  }
  Arrivals arrivals;
  arrivals.block = na->find("LAND");
  a.set_observer(&arrivals);
  a.start();
  b.start();
  for (auto* n : {&*na, &*nb}) {
    for (const char* fb : {"PUB", "SUB"}) {
      Block* blk = n->find(fb);
      (blk->resource() == &a ? a : b).post(EventTarget{blk, 0});  // INIT
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  Block* pub = na->find("PUB");
  const auto req = static_cast<std::uint32_t>(pub->interface().find_event_input("REQ"));
  long expected = 0;
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    a.post(EventTarget{pub, req});
    ++expected;
    const auto until = t0 + std::chrono::seconds(1);
    while (arrivals.n.load(std::memory_order_acquire) < expected) {
      if (std::chrono::steady_clock::now() > until) {
        state.SkipWithError("a message was lost");
        break;
      }
    }
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  a.stop();
  b.stop();
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["one_way_median_us"] = us[us.size() / 2] / 2;
    state.counters["one_way_p99_us"] = us[us.size() * 99 / 100] / 2;
  }
}
BENCHMARK(BM_FbdkRoundTripBetweenResources)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0)
    ->UseRealTime();

void BM_EncodeKinLinkMessage(benchmark::State& state) {
  const DataType& lreal = *find_builtin_type("LREAL");
  double values[13];
  for (int i = 0; i < 13; ++i) values[i] = 0.1 * i;
  std::vector<std::byte> out(13 * jb::rt::fbdk::capacity(lreal));
  for (auto _ : state) {
    std::size_t used = 0;
    for (double& v : values)
      used += jb::rt::fbdk::encode_point(lreal, &v, std::span(out).subspan(used));
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(used);
  }
}
BENCHMARK(BM_EncodeKinLinkMessage);

}  // namespace
