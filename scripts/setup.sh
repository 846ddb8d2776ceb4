#!/usr/bin/env bash
# Installs every build and run dependency of mop from Debian bookworm packages (apt only).
# Idempotent: packages already present are left as they are; nothing is downloaded from
# anywhere but Debian's package registry.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libopencv-dev libopencv-contrib-dev
  libpcl-dev
  libsvm-dev libmaxflow-dev
  libassimp-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgbm-dev
  nlohmann-json3-dev libcli11-dev libnanoflann-dev
  libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  # ROS 1 nodes (ros/) and their tests; Python module (python/) and its tests
  ros-core-dev libpcl-conversions-dev librosbag-dev python3-rosbag
  python3-sensor-msgs python3-visualization-msgs python3-geometry-msgs python3-std-srvs
  python3-pybind11 pybind11-dev python3-pytest
  chromium python3-websocket  # tests/report/browser_check.py: the report in headless Chromium
  # clang, its sanitizer runtimes and libFuzzer: the fuzz targets and sanitizer builds (fuzz/)
  clang libclang-rt-dev libomp-dev llvm
  clang-format  # tests: format.check (cmake/CheckFormat.cmake)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
