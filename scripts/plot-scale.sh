#!/usr/bin/env bash
# The controller's compute per cycle against the number of joints (bench_controller's
# BM_GeneratedChainCycle, FOLDED and RING at M = 20), as a table on stdout and a plot in
# docs/figures/scale.png. Needs a build (cmake --build --preset release --target bench_controller).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/bench_controller}
json=$(mktemp)
trap 'rm -f "$json" "$json.dat"' EXIT
"$bin" --benchmark_filter='BM_GeneratedChainCycle' --benchmark_format=json >"$json" 2>/dev/null
python3 - "$json" >"$json.dat" <<'PY'
import json, sys
rows = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    n, ring = (int(x) for x in b["name"].split("/")[1:3])
    rows.setdefault(n, [None, None])[ring] = b["controller_median_us"]
for n in sorted(rows):
    print(n, *("%.2f" % v for v in rows[n]))
PY
echo "# joints  FOLDED us  RING us (median controller compute per cycle)"
cat "$json.dat"
gnuplot <<GP
set terminal pngcairo size 640,420
set output 'docs/figures/scale.png'
set xlabel 'joints n'
set ylabel 'controller per cycle, median (us)'
set key top left
set grid
plot '$json.dat' using 1:2 with linespoints title 'FOLDED, M = 20', \
     '$json.dat' using 1:3 with linespoints title 'RING, M = 20'
GP
echo "wrote docs/figures/scale.png"
