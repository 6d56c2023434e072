#!/usr/bin/env bash
# The 3D view's benchmark (docs/performance.md): a 64-joint arm (the scale tests' chain) tracks
# a 0.4 m line for 60 s (60 000 cycles, jb demo --view), and its page is opened REPEAT times in
# Debian's Chromium headless with SwiftShader: load time and the frame interval over 10 s of
# play at 1x (tests/browser/view_bench.cjs). Run it on an idle machine after a release build.
#   scripts/bench_view.sh [BUILD_DIR] [REPEAT]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
repeat=${2:-3}
dir=$(mktemp -d "${TMPDIR:-/tmp}/jb_bench_view.XXXXXX")
trap 'rm -rf "$dir"' EXIT
node tests/browser/snake_model.cjs "$dir/snake64.csv" 64
seed=$(node -e 'console.log(Array(64).fill(0.1).join(","))')
TIMEFORMAT='%R s'
echo "jb demo (60 s of a 64-joint arm, with its view):"
time "$build/bin/jb" demo "$dir/snake64.csv" --from 0.5,-0.2,0.4 --to 0.5,0.2,0.4 --seed "$seed" \
  --duration 59.5 --no-plots --no-compare --view --out "$dir/run" | tail -1
echo "jb view of the same run again:"
time "$build/bin/jb" view "$dir/run" >/dev/null
HOME="$dir" node tests/browser/view_bench.cjs "$dir/run/view.html" "$repeat"
