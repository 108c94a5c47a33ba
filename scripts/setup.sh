#!/usr/bin/env bash
# One-step set-up on a fresh Debian bookworm machine (as root, or with sudo):
# installs the Debian packages the project needs (only those missing), then
# configures and builds. Safe to run again: it skips what is already done.
#   usage: scripts/setup.sh [preset]     (preset: dev (default), ci, asan)
# Each preset has its own build folder (dev: build/, ci: build-ci/, asan:
# build-asan/), so configuring one never invalidates another's build.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-dev}"

packages=(
  build-essential cmake ninja-build pkg-config
  qt6-base-dev qt6-base-dev-tools qt6-qpa-plugins qt6-charts-dev qt6-svg-dev libgl-dev fonts-dejavu-core
  libqt6opengl6-dev  # Qt6Charts needs Qt6OpenGL's CMake files, only a Recommends of qt6-base-dev
  libopencv-dev libeigen3-dev libtbb-dev
  nlohmann-json3-dev libcli11-dev
  libpng-dev  # palette PNGs (Pascal VOC labels), which OpenCV cannot write
  libxgboost-dev  # gradient-boosted trees, the batch appearance learner
  python3 python3-jsonschema  # the test that exported COCO/labelme JSON matches tests/schemas/
  libgtest-dev libgmock-dev libbenchmark-dev
  parallel  # the sharded-annotate test runs GNU parallel
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
