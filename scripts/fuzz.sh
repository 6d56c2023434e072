#!/usr/bin/env bash
# Builds the XML loader's libFuzzer target with clang (build-fuzz/) and runs it.
# Usage: scripts/fuzz.sh [SECONDS]   (default 60; crashes land in build-fuzz/crashes/)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DJB_FUZZ=ON -DJB_BUILD_TESTS=OFF -DJB_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --target fuzz_xml_loader
corpus=build-fuzz/corpus
mkdir -p "$corpus" build-fuzz/crashes
cp -n examples/*.sys tests/data/*.sys tests/data/types/*.fbt "$corpus"/ 2>/dev/null || true
cp -n ../shared/iec61499/*.fbt ../shared/iec61499/*.adp "$corpus"/ 2>/dev/null || true
build-fuzz/bin/fuzz_xml_loader "$corpus" -max_total_time="$seconds" -max_len=16384 -timeout=10 \
  -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1
