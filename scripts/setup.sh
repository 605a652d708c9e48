#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the report plots need.
# Idempotent: packages already present are skipped by apt; safe to run again.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libmujoco-dev libqhull-dev libgl-dev          # MuJoCo 2.2.2 (its CMake config needs qhull + OpenGL)
  libosmesa6-dev                                # off-screen GL, default back-end
  libegl-dev libegl1-mesa-dev libgl1-mesa-dri   # off-screen GL, EGL back-end
  libopencv-dev                                 # image processing, stereo, calibration
  libeigen3-dev
  catch2
  libyaml-cpp-dev libsqlite3-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox                                   # PNG plots of the report tables
  opencv-doc                                    # real stereo photographs and chessboard pairs for tests
  slurm-wlm                                     # ctest -L slurm: a single-node cluster for scripts/slurm/
  libmodbus-dev                                 # Modbus RTU gripper driver (devices/drivers/robotiq_gripper.h)
  clang-14 libclang-rt-14-dev                   # scripts/fuzz.sh: libFuzzer targets (ASan + UBSan)
  clang-format-14                               # ctest architecture.clang_format: the code style
  clang-tidy-14                                 # scripts/tidy.sh (CI): clang-tidy-14, and python3 for scripts/tidy.py
  sqlite3                                       # scripts/fuzz.sh corpus, scripts/slurm/bench.sh: shard files
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
