#!/usr/bin/env bash
# The installable package, tried as another project would: install the release build (build/)
# into a prefix of its own, build tests/install against it with find_package(jointblocks), run
# it, and run the installed jb on the installed files.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$PWD/build-install/prefix
rm -rf build-install
cmake --install build --prefix "$prefix" >/dev/null
cmake -S tests/install -B build-install/consumer -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build build-install/consumer
# The installed data (JB_DATA_DIR: the prefix's share/jointblocks, not the source tree's).
export JB_DATA_DIR=$prefix/share/jointblocks
# Its scratch file goes beside the build, not to /tmp.
mkdir -p build-install/tmp
TMPDIR=$PWD/build-install/tmp build-install/consumer/consumer
"$prefix"/bin/jb --version
"$prefix"/bin/jb check "$JB_DATA_DIR"/examples/scara_line.sys
"$prefix"/bin/jb types | grep -q "JOINT_MODULE .*$JB_DATA_DIR/types/JOINT_MODULE.fbt"
echo "install: the package builds a consumer, and the installed jb reads the installed files"
