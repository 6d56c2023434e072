#!/usr/bin/env bash
# Sets up, builds and runs jointblocks' main job: the paper's SCARA tracking a straight line in
# torque mode, its controller an IEC 61499 network of joint modules, its body Bullet's btMultiBody.
# Results in out/scara: summary.json, trace.csv, controller.sys and the figures (*.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target jb
build/bin/jb demo scara --out out/scara "$@"
