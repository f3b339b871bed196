#!/usr/bin/env bash
# Installs every Debian package gripsim needs to build, test and run its demo.
# Idempotent: packages already present are skipped, so a second run is quick.
# The one list of the project's system dependencies; keep it sorted.
set -euo pipefail

packages=(
  build-essential
  clang
  cmake
  git
  libassimp-dev
  libbenchmark-dev
  libbullet-dev
  libclang-rt-14-dev
  libcli11-dev
  libeigen3-dev
  libglpk-dev  # the grip's wrench LPs (sim/physics/src/grip_wrench.cpp): GLPK, a small C API with exact infeasible/unbounded statuses; CLP's speed buys nothing on LPs of a few dozen columns
  libgtest-dev
  libmujoco-dev
  libopencv-core-dev
  libopencv-imgcodecs-dev
  libopencv-imgproc-dev
  libopenmpi-dev
  libosmesa6-dev
  libqhull-dev
  libsqlite3-dev
  liburdfdom-dev
  libyaml-cpp-dev
  make
  nlohmann-json3-dev
  openmpi-bin
  pkg-config
  pybind11-dev
  python3
  python3-dev
  python3-matplotlib
  python3-numpy
  python3-pandas
  python3-pybind11
  python3-pytest
  python3-setuptools
  python3-venv
  python3-wheel
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run as root or install them" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
