#!/usr/bin/env bash
# The Python 3.13 build and test (Blender 5.1 and newer embed Python 3.13; Debian 12 has 3.11).
#
#   scripts/py313.sh build BUILD   builds the native module and add-on for Python 3.13
#   scripts/py313.sh test BUILD    ... and runs blender_tests/run.py there
#
# Both run inside a Debian 13 root made with debootstrap from Debian's packages (Python 3.13,
# CGAL, OpenImageIO, and Debian 13's own Blender 4.3). Making it takes a while, so it is made
# once per machine, in LIVECANVAS_PY313_ROOT (default /var/cache/livecanvas/debian13-root), and
# reused by every clone. Inside it the project's own scripts do the rest: the CMake build with
# LIVECANVAS_PYTHON_VERSION=3.13 into /lc/build, the bpy 3.13 environments of
# blender_tests/bpy-requirements.txt (scripts/setup_bpy.py), and the test matrix. /lc is
# BUILD/py313/lc, so the results (BUILD/py313/lc/build/test-matrix.json, read for
# docs/compatibility.md) stay with the build; the source tree is bind-mounted read-only at /src.
# Needs root (debootstrap, chroot, mount).
set -euo pipefail

action=${1:?usage: py313.sh build|test BUILD}
build=$(mkdir -p "${2:?usage: py313.sh build|test BUILD}" && cd "$2" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
root=${LIVECANVAS_PY313_ROOT:-/var/cache/livecanvas/debian13-root}
suite=trixie
mirror=${LIVECANVAS_DEBIAN_MIRROR:-http://deb.debian.org/debian}
# libsm6 … libgl1: the X session and GL loader libraries the bpy wheel links or opens at start
# (Debian's blender package does not pull them in).
packages=(python3-dev python3-venv build-essential cmake ninja-build ccache pybind11-dev
          libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev libboost-dev libopenimageio-dev
          blender python3-numpy ca-certificates libsm6 libice6 libxt6 libegl1 libgl1)
stamp="$root/.livecanvas-root"
status="$build/py313/status.txt"
mkdir -p "$build/py313"

if [ "$(id -u)" -ne 0 ]; then
  echo "py313: needs root (debootstrap, chroot, mount); not built" | tee "$status"
  exit 0
fi

if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "${packages[*]}" ]; then
  echo "py313: making a Debian 13 ($suite) root in $root (once per machine; several minutes)"
  log="$build/py313/debootstrap.log"
  if [ ! -x "$root/usr/bin/apt-get" ]; then
    rm -rf "$root"
    mkdir -p "$(dirname "$root")"
    # The base system only: debootstrap's own resolver cannot pick among alternatives
    # (libopenimageio-dev's), so apt inside the root installs the rest.
    if ! debootstrap --variant=minbase "$suite" "$root" "$mirror" > "$log" 2>&1; then
      echo "py313: debootstrap of Debian $suite from $mirror failed: $(tail -n 1 "$log")" | tee "$status"
      exit 0
    fi
  fi
  cp -L /etc/resolv.conf "$root/etc/resolv.conf"
  if ! { chroot "$root" apt-get update -q && DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get -f install -y -q &&
         DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get install -y -q --no-install-recommends "${packages[@]}"; } \
       >> "$log" 2>&1; then
    echo "py313: installing Debian $suite packages in the root failed: $(tail -n 1 "$log")" | tee "$status"
    exit 0
  fi
  echo "${packages[*]}" > "$stamp"
fi

mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[$i]}" 2>/dev/null || true; done
}
trap cleanup EXIT
bind() {  # bind SOURCE TARGET [ro]
  mkdir -p "$2"
  mount --bind "$1" "$2"
  mounted+=("$2")
  if [ "${3:-}" = ro ]; then mount -o remount,bind,ro "$2"; fi
}
bind /proc "$root/proc"
bind /dev "$root/dev"
bind /sys "$root/sys"
bind "$src" "$root/src" ro
mkdir -p "$build/py313/lc"
bind "$build/py313/lc" "$root/lc"
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
# The root trusts what this machine trusts (a site's own CA, where its traffic goes through one).
cp -L /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/host-ca-certificates.crt"

in_root() {
  chroot "$root" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root LANG=C.UTF-8 CCACHE_DIR=/var/cache/ccache \
    SSL_CERT_FILE=/etc/ssl/host-ca-certificates.crt PIP_CERT=/etc/ssl/host-ca-certificates.crt "$@"
}

echo "py313: building the module for $(in_root python3 --version) in the Debian 13 root"
in_root cmake -S /src -B /lc/build -G Ninja -DCMAKE_BUILD_TYPE=Release -DLIVECANVAS_PYTHON_VERSION=3.13 \
  -DPython3_EXECUTABLE=/usr/bin/python3.13 -DLIVECANVAS_BUILD_TESTS=OFF -DLIVECANVAS_BUILD_BENCH=OFF -Wno-dev > /dev/null
if ! in_root cmake --build /lc/build -j "$(nproc)" > "$build/py313/build.log" 2>&1; then
  tail -n 30 "$build/py313/build.log"
  echo "py313: the Python 3.13 build failed (log: $build/py313/build.log)" | tee "$status"
  exit 1
fi
cp "$build"/py313/lc/build/livecanvas.zip "$build/livecanvas-py313.zip"
cp "$build"/py313/lc/build/livecanvas-extension.zip "$build/livecanvas-extension-py313.zip"
echo "py313: built $build/livecanvas-py313.zip and $build/livecanvas-extension-py313.zip"
echo "built" > "$status"

if [ "$action" = test ]; then
  in_root python3 /src/scripts/setup_bpy.py --build /lc/build
  # A failure here fails make test, as in the 3.11 matrix. (A root that cannot be made on this
  # machine, above, is a reason recorded in docs/compatibility.md, not a failure.)
  if ! in_root python3 /src/blender_tests/run.py --build /lc/build; then
    echo "py313: the Python 3.13 matrix has failures (recorded in docs/compatibility.md)" | tee "$status"
    exit 1
  fi
  echo "tested" > "$status"
fi
