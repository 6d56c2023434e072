#!/usr/bin/env bash
# Builds a libFuzzer target with clang (build-fuzz/) and runs it on a corpus seeded from the
# project's files, the seeds of tests/fuzz/seeds and, where present, the external test files.
# Usage: scripts/fuzz.sh [xml|robot|st|module] [SECONDS]   (default: xml, 60 s; crashes in build-fuzz/crashes/)
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-xml}
seconds=${2:-60}
case "$target" in
  xml) binary=fuzz_xml_loader ;;
  robot) binary=fuzz_robot_import ;;
  st) binary=fuzz_structured_text ;;
  module) binary=fuzz_module_description ;;
  *) echo "usage: scripts/fuzz.sh [xml|robot|st|module] [SECONDS]" >&2; exit 2 ;;
esac
external=${JB_EXTERNAL_DATA:-../shared}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DJB_FUZZ=ON -DJB_BUILD_TESTS=OFF -DJB_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --target "$binary"
corpus=build-fuzz/corpus-$target
mkdir -p "$corpus" build-fuzz/crashes
if [ "$target" = xml ]; then
  cp -n examples/*.sys tests/data/*.sys tests/data/types/*.fbt blocks/joint/types/* \
    tests/fuzz/seeds/xml/* "$corpus"/ 2>/dev/null || true
  cp -n "$external"/iec61499/*.fbt "$external"/iec61499/*.adp "$external"/iec61499/*.sys \
    "$corpus"/ 2>/dev/null || true
elif [ "$target" = module ]; then
  cp -n examples/modules/*/*.module tests/fuzz/seeds/module/* "$corpus"/ 2>/dev/null || true
elif [ "$target" = st ]; then
  cp -n tests/fuzz/seeds/st/* "$corpus"/ 2>/dev/null || true
  # The algorithms of the IDE's and FORTE's files, each as a seed of its own.
  for f in examples/st_blocks/*.fbt "$external"/iec61499/SystemTests/testfbforcodegenerator/*/*.fbt; do
    [ -f "$f" ] || continue
    python3 - "$f" "$corpus" <<'PY' || true
import html, re, sys, pathlib
text = pathlib.Path(sys.argv[1]).read_text(errors="replace")
for k, m in enumerate(re.findall(r'<ST Text="([^"]*)"', text) + re.findall(r'<!\[CDATA\[(.*?)\]\]>', text, re.S)):
    pathlib.Path(sys.argv[2], pathlib.Path(sys.argv[1]).stem + f"-{k}.st").write_text(html.unescape(m))
PY
  done
else
  cp -n examples/robots/* tests/fuzz/seeds/robot/* "$corpus"/ 2>/dev/null || true
  cp -n "$external"/robots/*/*.urdf "$corpus"/ 2>/dev/null || true
fi
build-fuzz/bin/"$binary" "$corpus" -max_total_time="$seconds" -max_len=16384 -timeout=10 \
  -rss_limit_mb=2048 -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1
