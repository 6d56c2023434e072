#!/usr/bin/env bash
# Sets up, builds and runs jointblocks' main job on the bundled SCARA.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target jb
jb=build/bin/jb
robot=examples/robots/scara.urdf
set -x
"$jb" robot info "$robot"
"$jb" robot fk "$robot" --q 0.3,0.2,0.1,0.24
"$jb" robot ik "$robot" --q 0.3,0.2,0.1,0.24 --xdot 0.1,0,0,0,0,0 --M 20 --lambda 0.1 --threshold 0.05
"$jb" robot id "$robot" --q 0.3,0.2,0.1,0.24 --qd 0.5,-0.5,0,0 --qdd 1,1,0,0 --json
