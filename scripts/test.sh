#!/usr/bin/env bash
# Sets up, builds and runs every test of jointblocks: the release build with warnings as errors,
# then the same tests under AddressSanitizer and UBSan but the processes_slow ones (repeated
# multi-process runs; tests/README.md), then the tests that start threads under
# ThreadSanitizer, then a small project built against the installed package, then the
# formatting check.
# Usage: scripts/test.sh            (JB_SKIP_ASAN=1, JB_SKIP_TSAN=1 to skip a sanitizer build)
# Tests that need files from outside the repository (the 4diac IDE's, public robot descriptions;
# tests/README.md) find them under JB_EXTERNAL_DATA (default ../shared) and are skipped, with a
# line saying what is missing, where they are absent; JB_REQUIRE_EXTERNAL_DATA=1 (CI) makes a
# missing file a failure instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# setup.sh installed Chromium and the view's npm packages: the browser tests must run, not skip.
export JB_REQUIRE_BROWSER=1
jobs=$(nproc)

# Runs one ctest preset and says how many tests were skipped for missing external files; then
# checks that the tests left nothing in their temporary folder (the build tree's test-tmp, their
# TMPDIR) or in /tmp.
external=${JB_EXTERNAL_DATA:-../shared}
run_tests() {
  local preset=$1 dir=$2 log status=0 skipped tmp_before left
  tmp_before=$(ls -A /tmp | grep '^jb' | sort || true)
  rm -rf "$dir/test-tmp" && mkdir -p "$dir/test-tmp"
  log=$(mktemp)
  ctest --preset "$preset" -j "$jobs" 2>&1 | tee "$log" || status=$?
  skipped=$(grep -c '(Skipped)' "$log" || true)
  if [ "$skipped" -gt 0 ]; then
    echo "== $preset: $skipped tests skipped: they need files from outside the repository that"
    echo "   are not in $external (JB_EXTERNAL_DATA); tests/README.md says where they come from"
  else
    echo "== $preset: no test skipped"
  fi
  rm -f "$log"
  left=$({
    ls -A "$dir/test-tmp"
    comm -13 <(echo "$tmp_before") <(ls -A /tmp | grep '^jb' | sort || true)
  })
  if [ -n "$left" ]; then
    echo "== $preset: the tests left files in their temporary folder or /tmp:"
    echo "$left" | head -20
    status=1
  else
    echo "== $preset: the tests left nothing in their temporary folder"
  fi
  return $status
}

echo "== release build (-Wall -Wextra -Werror)"
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
run_tests ci build

if [ "${JB_SKIP_ASAN:-0}" != 1 ]; then
  echo "== address + undefined-behaviour sanitizers"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 run_tests asan build-asan
fi

if [ "${JB_SKIP_TSAN:-0}" != 1 ]; then
  echo "== thread sanitizer (the tests that start threads; tests/CMakeLists.txt names them)"
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan -j "$jobs"
  TSAN_OPTIONS=second_deadlock_stack=1 run_tests tsan build-tsan
fi

echo "== the installed package, used by another project"
bash scripts/test-install.sh

echo "== clang-format"
bash scripts/check-format.sh
