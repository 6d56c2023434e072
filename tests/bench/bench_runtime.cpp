// Event dispatch speed of the runtime (one resource, no thread: the dispatch loop itself).
//
//   build/bin/bench_runtime --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/system.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

namespace jb::rt {
namespace {

/// A ring of n E_MERGE blocks (EO -> next EI1): one event circulates forever. The event visits
/// the blocks in the order they were created (and lie in memory), or, `shuffled`, in a random
/// order: every block then is a cache miss the prefetcher cannot foresee.
NetworkSpec merge_ring(int n, bool shuffled = false) {
  NetworkSpec s;
  for (int i = 0; i < n; ++i) s.blocks.push_back({"B" + std::to_string(i), "E_MERGE", {}, {}, {}});
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  if (shuffled) std::shuffle(order.begin() + 1, order.end(), std::mt19937(42));
  for (std::size_t i = 0; i < order.size(); ++i) {
    s.connections.push_back({ConnectionKind::Event,
                             "B" + std::to_string(order[i]) + ".EO",
                             "B" + std::to_string(order[(i + 1) % order.size()]) + ".EI1",
                             {}});
  }
  return s;
}

/// Dispatches batches of 100 000 events of a network that loops forever; reports ns per event.
void dispatch_batches(benchmark::State& st, Resource& res) {
  constexpr std::size_t kBatch = 100000;
  for (auto _ : st) res.run_until_idle(kBatch);
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * kBatch));
  st.counters["ns_per_event"] =
      benchmark::Counter(static_cast<double>(st.iterations() * kBatch),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void dispatch_ring(benchmark::State& st, bool shuffled) {
  const int n = static_cast<int>(st.range(0));
  Device device("bench", true);
  Resource& res = device.add_resource("RES");
  TypeLibrary types;
  types.registry = &jb::blocks::standard_registry();
  Placement placement;
  placement.default_resource = &res;
  auto built = build_network(merge_ring(n, shuffled), types, placement);
  if (!built) {
    st.SkipWithError(built.error().message.c_str());
    return;
  }
  res.enqueue(EventTarget{built->find("B0"), 0});
  dispatch_batches(st, res);
}

void BM_DispatchPassThroughChain(benchmark::State& st) {
  dispatch_ring(st, false);
}
BENCHMARK(BM_DispatchPassThroughChain)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_DispatchPassThroughChainShuffled(benchmark::State& st) {
  dispatch_ring(st, true);
}
BENCHMARK(BM_DispatchPassThroughChainShuffled)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond);

/// A ring of n blocks of `type` (REQ -> CNF, OUT -> the next IN1 or IN), each carrying a DINT:
/// F_ADD (generic, typed DINT by its IN2 := DINT#1 at load time, run by the ST engine) against
/// DINT2DINT (a C++ block with the same event and one data port each way).
void dispatch_data_ring(benchmark::State& st, const char* type, const char* in) {
  const int n = static_cast<int>(st.range(0));
  NetworkSpec s;
  for (int i = 0; i < n; ++i) {
    BlockSpec b{"B" + std::to_string(i), type, {}, {}, {}};
    if (std::string(type) == "F_ADD") b.parameters.push_back({"IN2", "DINT#1", {}});
    s.blocks.push_back(std::move(b));
  }
  for (int i = 0; i < n; ++i) {
    const std::string from = "B" + std::to_string(i), to = "B" + std::to_string((i + 1) % n);
    s.connections.push_back({ConnectionKind::Event, from + ".CNF", to + ".REQ", {}});
    s.connections.push_back({ConnectionKind::Data, from + ".OUT", to + "." + in, {}});
  }
  Device device("bench", true);
  Resource& res = device.add_resource("RES");
  TypeLibrary types;
  types.registry = &jb::blocks::standard_registry();
  Placement placement;
  placement.default_resource = &res;
  auto built = build_network(s, types, placement);
  if (!built) {
    st.SkipWithError(built.error().message.c_str());
    return;
  }
  res.enqueue(EventTarget{built->find("B0"), 0});
  dispatch_batches(st, res);
}

void BM_DispatchGenericAddChain(benchmark::State& st) {
  dispatch_data_ring(st, "F_ADD", "IN1");
}
BENCHMARK(BM_DispatchGenericAddChain)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_DispatchTypedDataChain(benchmark::State& st) {
  dispatch_data_ring(st, "DINT2DINT", "IN");
}
BENCHMARK(BM_DispatchTypedDataChain)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

/// Two blocks passing a MAT6 back and forth: each event publishes and samples 288 bytes.
class MatrixRelay final : public BasicBlock {
  using Mat6 = Eigen::Matrix<double, 6, 6>;

 public:
  In<Mat6> IN{*this, "IN"};
  EventIn REQ{*this, "REQ", {&IN}};
  Out<Mat6> OUT{*this, "OUT"};
  EventOut CNF{*this, "CNF", {&OUT}};
  void on(const EventIn&) override {
    *OUT = *IN;
    (*OUT)(0, 0) += 1.0;
    CNF();
  }
};

void BM_DispatchWithMat6Sample(benchmark::State& st) {
  TypeRegistry reg = jb::blocks::standard_registry();
  reg.add<MatrixRelay>("MATRIX_RELAY");
  TypeLibrary types;
  types.registry = &reg;
  Device device("bench", true);
  Resource& res = device.add_resource("RES");
  Placement placement;
  placement.default_resource = &res;
  NetworkSpec s;
  s.blocks = {{"A", "MATRIX_RELAY", {}, {}, {}}, {"B", "MATRIX_RELAY", {}, {}, {}}};
  s.connections = {{ConnectionKind::Event, "A.CNF", "B.REQ", {}},
                   {ConnectionKind::Event, "B.CNF", "A.REQ", {}},
                   {ConnectionKind::Data, "A.OUT", "B.IN", {}},
                   {ConnectionKind::Data, "B.OUT", "A.IN", {}}};
  auto built = build_network(s, types, placement);
  if (!built) {
    st.SkipWithError(built.error().message.c_str());
    return;
  }
  res.enqueue(EventTarget{built->find("A"), 0});
  dispatch_batches(st, res);
}
BENCHMARK(BM_DispatchWithMat6Sample)->Unit(benchmark::kMicrosecond);

void BM_BuildNetwork(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const NetworkSpec spec = merge_ring(n);
  for (auto _ : st) {
    Device device("bench", true);
    Resource& res = device.add_resource("RES");
    TypeLibrary types;
    types.registry = &jb::blocks::standard_registry();
    Placement placement;
    placement.default_resource = &res;
    auto built = build_network(spec, types, placement);
    benchmark::DoNotOptimize(built);
  }
}
BENCHMARK(BM_BuildNetwork)->Arg(1000)->Unit(benchmark::kMillisecond);

/// Load (parse the XML, resolve types, build) and start a 1000-block system file.
void BM_LoadAndStartSystemFile(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto file = std::filesystem::temp_directory_path() / "jb_bench_1000.sys";
  {
    std::ofstream os(file);
    os << "<?xml version=\"1.0\"?>\n<System Name=\"Bench\"><Application "
          "Name=\"A\"><SubAppNetwork>\n";
    for (int i = 0; i < n; ++i)
      os << "<FB Name=\"B" << i << "\" Type=\"E_MERGE\" x=\"0\" y=\"0\"/>\n";
    os << "<EventConnections>\n";
    for (int i = 0; i + 1 < n; ++i) {
      os << "<Connection Source=\"B" << i << ".EO\" Destination=\"B" << i + 1 << ".EI1\"/>\n";
    }
    os << "</EventConnections></SubAppNetwork></Application>\n<Device Name=\"D\" "
          "Type=\"FORTE_PC\"><Resource Name=\"R\" "
          "Type=\"EMB_RES\"><FBNetwork><FB Name=\"START\" "
          "Type=\"E_RESTART\"/><EventConnections><Connection "
          "Source=\"START.COLD\" "
          "Destination=\"B0.EI1\"/></EventConnections></FBNetwork></Resource></Device>\n";
    for (int i = 0; i < n; ++i)
      os << "<Mapping From=\"A.B" << i << "\" To=\"D.R.B" << i << "\"/>\n";
    os << "</System>\n";
  }
  SystemOptions opt;
  opt.registry = &jb::blocks::standard_registry();
  opt.manual_clock = true;
  for (auto _ : st) {
    auto sys = System::load(file, opt);
    if (!sys) {
      st.SkipWithError(sys.error().message.c_str());
      return;
    }
    (*sys)->start_manual();  // COLD runs through all n blocks
    benchmark::DoNotOptimize(sys);
  }
}
BENCHMARK(BM_LoadAndStartSystemFile)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace jb::rt
