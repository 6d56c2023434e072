// The Structured Text engine against the same work in C++, in one run (docs/performance.md,
// "Structured Text"): a basic FB counter's event (ECC: START -REQ-> Count, count's algorithm,
// CNF; Count -1-> START) against the C++ E_CTU's, and a 10-statement arithmetic algorithm
// against the same ten lines compiled by the C++ compiler.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/device.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/type_registry.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/program.hpp"
#include "jointblocks/st/st_block.hpp"

namespace {

using namespace jb;

/// The blocks below sit in a resource, as in a network (an event they emit goes to its queue);
/// the resource never runs.
rt::Resource& bench_resource() {
  static rt::Device device("bench", true);
  static rt::Resource& res = device.add_resource("RES");
  return res;
}

rt::Block* counter_block() {
  const auto file = std::filesystem::temp_directory_path() / "jb_bench_st_counter.fbt";
  std::ofstream(file)
      << "<FBType Name=\"Counter\"><InterfaceList>"
         "<EventInputs><Event Name=\"REQ\"/></EventInputs>"
         "<EventOutputs><Event Name=\"CNF\"><With Var=\"CV\"/></Event></EventOutputs>"
         "<OutputVars><VarDeclaration Name=\"CV\" Type=\"UINT\"/></OutputVars></InterfaceList>"
         "<BasicFB><ECC><ECState Name=\"START\"/><ECState Name=\"Count\">"
         "<ECAction Algorithm=\"count\" Output=\"CNF\"/></ECState>"
         "<ECTransition Source=\"START\" Destination=\"Count\" Condition=\"REQ\"/>"
         "<ECTransition Source=\"Count\" Destination=\"START\" Condition=\"1\"/></ECC>"
         "<Algorithm Name=\"count\"><ST Text=\"CV := CV + 1;\"/></Algorithm></BasicFB>"
         "</FBType>";
  rt::TypeLibrary types;
  types.registry = &jb::blocks::standard_registry();
  auto tf = rt::load_type_file(file, types);
  if (!tf) return nullptr;
  auto b = st::make_block(st::StType{tf->name, file.string(), tf->interface, tf->body, tf->arrays});
  if (!b) return nullptr;
  rt::Block* block = b->get();
  bench_resource().adopt(std::move(*b));
  block->finish_wiring();
  return block;
}

void BM_StBasicFbCounterEvent(benchmark::State& state) {
  auto b = counter_block();
  if (!b) {
    state.SkipWithError("cannot make the block");
    return;
  }
  for (auto _ : state) b->receive_event(0);
  benchmark::DoNotOptimize(b->data_output_storage(0));
}
BENCHMARK(BM_StBasicFbCounterEvent);

void BM_CppCounterEvent(benchmark::State& state) {
  auto made = jb::blocks::standard_registry().create("E_CTU");
  if (!made) {
    state.SkipWithError("no E_CTU");
    return;
  }
  rt::Block* b = made->get();
  bench_resource().adopt(std::move(*made));
  b->finish_wiring();
  for (auto _ : state) b->receive_event(0);  // CU
  benchmark::DoNotOptimize(b->data_output_storage(0));
}
BENCHMARK(BM_CppCounterEvent);

struct Ten {
  std::int32_t a = 3, b = 4, c = 0, d = 0, e = 0;
  double x = 1.5, y = 2.5, z = 0.0;
};

const char* kTen =
    "c := a + b;\nd := c * a - b;\ne := d / 3 + c MOD 5;\na := e - 1;\nb := b + 1;\n"
    "x := y * 2.0 + x;\nz := x - y / 4.0;\ny := z * 0.5;\nIF a > 1000 THEN a := 3; END_IF;\n"
    "IF b > 1000 THEN b := 4; END_IF;";

void BM_StTenStatements(benchmark::State& state) {
  Ten v;
  st::Scope s;
  s.add("A", rt::TypeKind::Dint, &v.a);
  s.add("B", rt::TypeKind::Dint, &v.b);
  s.add("C", rt::TypeKind::Dint, &v.c);
  s.add("D", rt::TypeKind::Dint, &v.d);
  s.add("E", rt::TypeKind::Dint, &v.e);
  s.add("X", rt::TypeKind::Lreal, &v.x);
  s.add("Y", rt::TypeKind::Lreal, &v.y);
  s.add("Z", rt::TypeKind::Lreal, &v.z);
  auto code = st::compile_algorithm(kTen, s);
  if (!code) {
    state.SkipWithError(code.error().message.c_str());
    return;
  }
  st::Fault f;
  for (auto _ : state) benchmark::DoNotOptimize(code->run(f));
  benchmark::DoNotOptimize(v);
}
BENCHMARK(BM_StTenStatements);

void BM_CppTenStatements(benchmark::State& state) {
  Ten v;
  for (auto _ : state) {
    benchmark::DoNotOptimize(&v);
    v.c = v.a + v.b;
    v.d = v.c * v.a - v.b;
    v.e = v.d / 3 + v.c % 5;
    v.a = v.e - 1;
    v.b = v.b + 1;
    v.x = v.y * 2.0 + v.x;
    v.z = v.x - v.y / 4.0;
    v.y = v.z * 0.5;
    if (v.a > 1000) v.a = 3;
    if (v.b > 1000) v.b = 4;
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CppTenStatements);

}  // namespace
