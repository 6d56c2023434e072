#!/usr/bin/env bash
# Sets up, builds and runs every test of jointblocks: the release build with warnings as errors,
# then the same tests under AddressSanitizer and UBSan, then the formatting check.
# Usage: scripts/test.sh            (JB_SKIP_ASAN=1 to skip the sanitizer build)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)

echo "== release build (-Wall -Wextra -Werror)"
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
ctest --preset ci -j "$jobs"

if [ "${JB_SKIP_ASAN:-0}" != 1 ]; then
  echo "== address + undefined-behaviour sanitizers"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset asan -j "$jobs"
fi

echo "== clang-format"
bash scripts/check-format.sh
