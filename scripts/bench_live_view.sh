#!/usr/bin/env bash
# What the live view costs a distributed run (docs/performance.md, "The live view"): the
# distributed SCARA demo (six processes, lockstep, free-running) REPEAT times each, interleaved:
# without the view, with the view served but no page open, and with a page open in Debian's
# Chromium headless (tests/browser/live_watch.cjs). Prints each run's controller cycle median
# and p99 and its lockstep cycles a second (summary.json), then the medians of each. Run it on
# an idle machine after a release build; the page's renderer shares the machine's two cores.
#   scripts/bench_live_view.sh [BUILD_DIR] [REPEAT]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
repeat=${2:-5}
dir=$(mktemp -d "${TMPDIR:-/tmp}/jb_bench_live.XXXXXX")
trap 'rm -rf "$dir"' EXIT
export HOME="$dir"  # Chromium's profile
demo=("$build/bin/jb" demo scara --distributed --no-plots --no-compare)
figures() {  # summary.json -> "median p99 cycles/s"
  node -e 'const d = require(process.argv[1]).distributed;
    console.log(`${d.cycle_us.median.toFixed(1)} ${d.cycle_us.p99.toFixed(1)} ${d.cycles_per_s.toFixed(0)}`)' "$1"
}
for k in $(seq "$repeat"); do
  "${demo[@]}" --out "$dir/none" >/dev/null 2>&1
  echo "none $(figures "$dir/none/summary.json")" >>"$dir/all"
  "${demo[@]}" --view 0 --out "$dir/served" >/dev/null 2>&1
  echo "served $(figures "$dir/served/summary.json")" >>"$dir/all"
  node tests/browser/live_watch.cjs -- "${demo[@]}" --view 0 --view-first --out "$dir/page" 2>/dev/null |
    grep '^live_watch' >>"$dir/watch" || true
  echo "page $(figures "$dir/page/summary.json")" >>"$dir/all"
done
echo "run: configuration, cycle median us, p99 us, cycles/s"
cat "$dir/all"
cat "$dir/watch"
echo "medians over $repeat runs each:"
for c in none served page; do
  grep "^$c " "$dir/all" | node -e '
    const rows = require("fs").readFileSync(0, "utf8").trim().split("\n").map((l) => l.split(" ").slice(1).map(Number));
    const med = (i) => { const v = rows.map((r) => r[i]).sort((a, b) => a - b); const n = v.length;
      return n % 2 ? v[(n - 1) / 2] : (v[n / 2 - 1] + v[n / 2]) / 2; };
    console.log(`  ${process.argv[1].padEnd(7)} cycle median ${med(0).toFixed(1)} us, p99 ${med(1).toFixed(1)} us, ${med(2).toFixed(0)} cycles/s`);' "$c"
done
