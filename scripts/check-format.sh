#!/usr/bin/env bash
# Fails if any C++ file differs from what clang-format makes of it (style: .clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.cpp' '*.hpp' '*.h')
bad=0
for f in $files; do
  if ! clang-format --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f (run: clang-format -i $f)"
    bad=1
  fi
done
[ $bad = 0 ] && echo "clang-format: all $(echo "$files" | wc -w) files formatted"
exit $bad
