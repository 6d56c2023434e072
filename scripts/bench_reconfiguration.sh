#!/usr/bin/env bash
# The time from a change of the modules to the first cycle of the arm re-formed (docs/modules.md),
# over 2*SWAPS changes: the SCARA's four modules and `jb assemble` on loopback, then the quill
# stopped (a removal at the tool: re-formed at once with three) and the other quill started (an
# addition: four again), SWAPS times. Prints every change and the median, 90th percentile and
# largest. A new module's process start is not counted: the clock starts when the assembler
# receives its announcement. Usage: scripts/bench_reconfiguration.sh [BUILD_DIR] [SWAPS]
set -euo pipefail
build=${1:-build}
swaps=${2:-10}
jb=$(cd "$build" && pwd)/bin/jb
here=$(cd "$(dirname "$0")/.." && pwd)
modules=$here/examples/modules
work=$(mktemp -d "${TMPDIR:-/tmp}/jb_bench_reform_XXXXXX")
robot=bench$$
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
for f in "$modules"/scara/0{1,2,3}_q*.module; do
  "$jb" module run "$f" --robot "$robot" >"$work/$(basename "$f").log" 2>&1 &
  pids+=($!)
done
quill() {
  "$jb" module run "$1" --robot "$robot" >>"$work/quill.log" 2>&1 &
  quill_pid=$!
  pids+=($quill_pid)
}
quill "$modules/scara/04_q4.module"
"$jb" assemble --robot "$robot" --modules 4 --from 0.55,0.25,0.16 --to 0.35,0.5,0.16 \
  --duration 120 --watchdog 2s --out "$work/out" >"$work/assemble.log" 2>&1 &
assembler=$!
generation() {  # waits until generation $1 has run its first cycle (the first: is placed)
  local n=0 what="its first cycle"
  [ "$1" = 1 ] && what="placed"
  until grep -q "generation $1: $what" "$work/assemble.log"; do
    sleep 0.05
    n=$((n + 1))
    if [ $n -gt 600 ]; then echo "generation $1 did not come" >&2; cat "$work/assemble.log" >&2; exit 1; fi
  done
  sleep 0.6  # it runs a while before the next change
}
generation 1
g=1
for ((s = 0; s < swaps; s++)); do
  kill -TERM "$quill_pid"
  wait "$quill_pid" || true
  g=$((g + 1)); generation $g
  if ((s % 2 == 0)); then quill "$modules/parts/q4_long.module"; else quill "$modules/scara/04_q4.module"; fi
  g=$((g + 1)); generation $g
done
sleep 0.5
kill -TERM "$assembler"
wait "$assembler" || true
python3 - "$work/out/reconfigurations.json" <<'PY'
import json, statistics, sys
changes = json.load(open(sys.argv[1]))
ms = [c["resumed_after_ms"] for c in changes if c["resumed_after_ms"] is not None]
for c in changes:
    print(f'generation {c["generation"]:3d}: {" ".join(c["modules_after"]):24s} '
          + (f'{c["resumed_after_ms"]:.1f} ms' if c["resumed_after_ms"] is not None
             else 'not recorded (ended before its first cycle)'))
if len(ms) < len(changes):
    print(f"{len(changes) - len(ms)} changes not recorded: no figure stands for them")
if not ms:
    sys.exit("no change was recorded")
ms.sort()
print(f"{len(ms)} of {len(changes)} changes re-formed: median {statistics.median(ms):.1f} ms, "
      f"90th percentile {ms[int(0.9 * (len(ms) - 1))]:.1f} ms, largest {ms[-1]:.1f} ms")
PY
