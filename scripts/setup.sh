#!/usr/bin/env bash
# Installs every Debian package jointblocks needs to build, test and run its demo, and the npm
# packages of the 3D view (view/web's lockfile: three.js, esbuild, puppeteer-core).
# Idempotent: does nothing (no apt-get update, no install) when all packages are present.
set -euo pipefail

required=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev            # fixed-size linear algebra for the robot core
  libbullet-dev            # Featherstone btMultiBody: the simulator and a dynamics oracle
  liburdfdom-dev           # URDF parsing
  libtinyxml2-dev          # IEC 61499 XML loading
  libfastrtps-dev libfastcdr-dev  # Fast DDS transport between devices
  cyclonedds-dev cyclonedds-tools  # another vendor's DDS: the interoperability tests' peer
  libcli11-dev libspdlog-dev libfmt-dev
  nlohmann-json3-dev       # JSON summaries (written and, in tests, read)
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox              # plots of the demo
  clang-format             # the style check of scripts/test.sh
  chromium                 # the 3D view's test: headless, WebGL through SwiftShader
)
# Optional: an independent dynamics engine used only by the benchmarks and an extra oracle test.
optional=(libdart-dev)

missing=()
for p in "${required[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
want_optional=${JB_WITH_DART:-1}
if [ "$want_optional" = 1 ]; then
  for p in "${optional[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
fi

# Node.js and npm bundle the view's script: Debian's, unless the machine has them already (a
# Node.js of its own, such as NodeSource's, brings its npm and must not meet Debian's npm).
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  if [ "$(id -u)" != 0 ]; then sudo_cmd="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup: done"
fi

# The view's npm packages, exactly as its lockfile pins them; again only when the lockfile is
# newer than what is installed.
web="$(dirname "$0")/../view/web"
if [ ! -f "$web/node_modules/.package-lock.json" ] ||
  [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci in view/web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
