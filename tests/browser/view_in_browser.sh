#!/usr/bin/env bash
# ctest's View.*InABrowser: jb's 3D view opened in Debian's Chromium (view_check.cjs), for the
# SCARA demo's run and for a run of tests/data/view/planar2 made from its formulas.
# With live_demo and live_deploy_fault, the live view of jb demo --distributed and of jb deploy
# (a joint killed mid-run), followed to the run's end (live_check.cjs). With live_demo_beside,
# the live view of a demo while another deployment's feed of the same arm is on the same ROS 2
# topic: only its own is shown.
#   view_in_browser.sh JB SOURCE_DIR scara|planar2|live_demo|live_deploy_fault|live_demo_beside
# Skips (exit 77) with a line saying why where Chromium or view/web's npm packages are missing;
# JB_REQUIRE_BROWSER=1 (scripts/test.sh, after scripts/setup.sh installed them) makes that a
# failure.
set -euo pipefail
jb=$1
src=$2
which=$3
chromium=${JB_CHROMIUM:-/usr/bin/chromium}
skip() {
  if [ "${JB_REQUIRE_BROWSER:-0}" = 1 ]; then
    echo "view_in_browser: $1 (JB_REQUIRE_BROWSER=1: a failure)"
    exit 1
  fi
  echo "view_in_browser: skipped: $1"
  exit 77
}
[ -x "$chromium" ] || skip "no Chromium at $chromium (scripts/setup.sh installs Debian's chromium)"
command -v node >/dev/null || skip "no Node.js (scripts/setup.sh installs it)"
[ -d "$src/view/web/node_modules/puppeteer-core" ] ||
  skip "view/web's npm packages are not installed (scripts/setup.sh runs npm ci there)"

bundle="$(dirname "$jb")/../share/jointblocks/view/viewer.js"
[ -f "$bundle" ] || skip "this build has no viewer bundle ($bundle): configure again after setup.sh's npm ci"

dir=$(mktemp -d "${TMPDIR:-/tmp}/jb_view_test.XXXXXX")
trap 'rm -rf "$dir"' EXIT
# Puppeteer's Chromium profile goes to TMPDIR: here, so a killed run leaves nothing behind.
export TMPDIR="$dir"
# Chromium's own profile and caches go to the scratch folder too.
export HOME="$dir/home" XDG_CONFIG_HOME="$dir/home/.config" XDG_CACHE_HOME="$dir/home/.cache"
mkdir -p "$HOME"
devices=Sim,Task,Joint1,Joint2,Joint3,Joint4  # both systems' devices, and their 1500 cycles
ns="jb_live_$$"  # a ROS 2 namespace of its own: another run's /joint_states are not this one's
if [ "$which" = live_demo ]; then
  node "$src/tests/browser/live_check.cjs" "$dir/live.png" 1500 "$devices" --trace "$dir/run/trace.csv" -- \
    "$jb" demo scara --distributed --no-plots --no-compare --view 0 --view-first \
    --ros-namespace "$ns" --out "$dir/run"
  [ -f "$dir/run/view.html" ] || { echo "view_in_browser: jb demo --view 0 wrote no view.html"; exit 1; }
elif [ "$which" = live_demo_beside ]; then
  # The other deployment: the same arm, domain and ROS 2 namespace, paced over 20 s so that its
  # feed is on the topic from before this view starts to after the run it watches ends. Its
  # watchdog is 2 s: twelve processes share two cores.
  # In a session of its own, so that it and its devices can be stopped together.
  setsid "$jb" demo scara --distributed --no-plots --no-compare --paced --duration 20 \
    --watchdog 2s --ros-namespace "$ns" --from=0.738,0.307,0.160 --to=-0.300,-0.700,0.16 \
    --out "$dir/other" >"$dir/other.log" 2>&1 &
  other=$!
  # Should this test fail first: the other demo and its devices are stopped (SIGTERM to its
  # process group), and what it printed is shown.
  trap 'if [ -n "${other:-}" ]; then
          kill -TERM -- -"$other" 2>/dev/null || true
          wait "$other" 2>/dev/null || true
          sleep 1
          kill -KILL -- -"$other" 2>/dev/null || true
          echo "view_in_browser: the other deployment printed:"
          tail -20 "$dir/other.log" || true
        fi
        rm -rf "$dir"' EXIT
  sleep 3  # its feed is most likely up before this view hears its own simulator name its own
  node "$src/tests/browser/live_check.cjs" "$dir/live.png" 1500 "$devices" --trace "$dir/run/trace.csv" \
    --note "another deployment's feed" -- \
    "$jb" demo scara --distributed --no-plots --no-compare --view 0 --view-first --watchdog 2s \
    --ros-namespace "$ns" --out "$dir/run"
  # What the other run did is not checked here (paced beside this one, it may be late); that
  # its feed was on the topic while this one ran is, by the page's note.
  wait "$other" || true
  other=
elif [ "$which" = live_deploy_fault ]; then
  node "$src/tests/browser/live_check.cjs" "$dir/live.png" 1500 "$devices" --kill Joint2 -- \
    "$jb" deploy "$src/examples/scara_distributed.sys" --view 0 --view-first --ros-namespace "$ns"
elif [ "$which" = scara ]; then
  "$jb" demo scara --no-plots --no-compare --view --out "$dir/run"
  node "$src/tests/browser/view_check.cjs" "$dir/run/view.html" "$dir/run/trace.csv" "$dir/view.png"
else
  node "$src/tests/browser/planar_run.cjs" "$dir/run"
  "$jb" view "$dir/run"
  node "$src/tests/browser/view_check.cjs" "$dir/run/view.html" "$dir/run/trace.csv" \
    "$dir/view.png" --planar2
fi
