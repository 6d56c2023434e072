// The main of the benchmarks that write files (systems, DH tables): as the tests' main, a
// temporary folder of the program's own as TMPDIR, removed when it ends.
#include <benchmark/benchmark.h>

#include "own_temp_dir.hpp"

int main(int argc, char** argv) {
  const jb::test::OwnTempDir scratch("jb_bench");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
