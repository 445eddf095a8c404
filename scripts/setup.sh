#!/usr/bin/env bash
# Installs the Debian packages geoflight builds against, when any is missing, and configures
# and builds the tree. Sourced by demo.sh and test.sh; safe to run again.
set -euo pipefail

GEOFLIGHT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
GEOFLIGHT_PACKAGES=(
  cmake g++ make ccache clang libclang-rt-14-dev
  libeigen3-dev libfcl-dev libccd-dev liboctomap-dev libyaml-cpp-dev libembree-dev
  libtinyobjloader-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  python3 python3-matplotlib python3-numpy python3-yaml python3-pil
  libjs-three
)
# The flight viewer's browser test and the animation (scripts/flight_animation.py): headless
# Chromium (software WebGL) and ffmpeg (H.264). demo.sh and test.sh install them.
GEOFLIGHT_VIEWER_PACKAGES=(chromium ffmpeg)
# The Python package (pip install .): headers, pybind11 and venv for the virtual environment.
GEOFLIGHT_PYTHON_PACKAGES=(python3-dev python3-venv pybind11-dev)
# The Cortex-M7 firmware test (tests/firmware/run_m7.cmake): the cross toolchain and QEMU.
# test.sh installs them; demo.sh does not need them.
GEOFLIGHT_FIRMWARE_PACKAGES=(
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
)

# geoflight_install_packages [more packages...]: the build's packages and any given, when missing.
geoflight_install_packages() {
  local missing=()
  for p in "${GEOFLIGHT_PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "geoflight: installing ${missing[*]}" >&2
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
  fi
}

# GEOFLIGHT_CCACHE=1 (test.sh sets it, with CCACHE_DIR in its build tree): the world library
# through ccache, so that the objects the pip build made are not compiled again by CMake.
# geoflight_build BUILD_DIR [extra cmake args...]
geoflight_build() {
  local dir="$1"; shift
  cmake -S "$GEOFLIGHT_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
    ${GEOFLIGHT_CCACHE:+-DGEOFLIGHT_CCACHE=ON} "$@" >&2
  cmake --build "$dir" -j "${JOBS:-2}" >&2
}

# geoflight_python_env VENV_DIR: a virtual environment (from Debian's python3) with geoflight
# installed by `pip install .` from this tree, and from PyPI numpy, pandas, pytest and what the
# campaigns use (PyYAML, matplotlib, pyarrow, Dask distributed). The
# package's own build tree is build/pip/ (pyproject.toml), so that a second call rebuilds only
# what changed.
geoflight_python_env() {
  local venv="$1"
  [ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv "$venv" >&2
  # pyarrow 17: the last release that runs on NumPy 1 (see pyproject.toml on NumPy 2); Dask's
  # distributed scheduler and workers for the campaign tests; matplotlib for campaign reports.
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "numpy<2" pandas pytest pybind11-stubgen==2.5.5 \
    pyyaml matplotlib "pyarrow<18" "dask[distributed]" >&2
  # The compiler of geoflight_build (Python's sysconfig would name x86_64-linux-gnu-g++), so
  # that with GEOFLIGHT_CCACHE the world library's objects are the main build's cache hits.
  CXX="${CXX:-c++}" CMAKE_ARGS="${CMAKE_ARGS:-} ${GEOFLIGHT_CCACHE:+-DGEOFLIGHT_CCACHE=ON}" \
    CMAKE_BUILD_PARALLEL_LEVEL="${JOBS:-2}" "$venv/bin/python" -m pip install -q --disable-pip-version-check \
    "$GEOFLIGHT_ROOT" >&2
}
