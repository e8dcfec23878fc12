#!/usr/bin/env bash
# Installs everything LiveCanvas needs to build, test, render the demo and run benchmarks
# on Debian 12. Idempotent: packages already present are skipped, so a second run is quick.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  blender python3-numpy python3-pytest python3-venv  # python3-venv: the bpy environments (scripts/setup_bpy.py)
  libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev libboost-dev
  pybind11-dev python3-dev
  libopenimageio-dev libcairo2-dev
  libgtest-dev libbenchmark-dev
  libjemalloc2  # Blender's allocator (a dependency of blender anyway), preloaded by a native test
  ffmpeg zip xvfb xauth xdotool  # xdotool: real clicks for the UI screenshots (scripts/make_ui_screenshots.sh)
  python3-opencv   # the intelligent-scissors benchmark's peer (IntelligentScissorsMB)
  python3-skimage  # its photographs (coins.png) test the intelligent scissors on a real image
  debootstrap  # the Debian 13 root of the Python 3.13 build (scripts/py313.sh)
  clang-14 libclang-rt-14-dev  # libFuzzer and the sanitizers' runtime for the fuzz harnesses (make fuzz)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -q
  $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
