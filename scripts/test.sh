#!/usr/bin/env bash
# Builds geoflight and runs the whole test suite with ctest: unit tests in parallel, then the
# benchmarks one at a time (they are timing programs and want a quiet machine), then the unit
# tests again under AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/. The Python
# package is installed with `pip install .` into a fresh virtual environment (build/venv), and
# its pytest suite (label python) runs against that installation.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
geoflight_install_packages "${GEOFLIGHT_FIRMWARE_PACKAGES[@]}" "${GEOFLIGHT_PYTHON_PACKAGES[@]}" \
  "${GEOFLIGHT_VIEWER_PACKAGES[@]}"

build="${BUILD_DIR:-$GEOFLIGHT_ROOT/build}"
venv="${VENV_DIR:-$build/venv}"
rm -rf "$venv"
export GEOFLIGHT_CCACHE=1 CCACHE_DIR="${CCACHE_DIR:-$build/ccache}"
geoflight_python_env "$venv"
geoflight_build "$build" -DGEOFLIGHT_PYTHON_TEST_INTERPRETER="$venv/bin/python"
cd "$build"
ctest --output-on-failure -j "${JOBS:-2}" -LE 'benchmark|fuzz|sanitize'
ctest --output-on-failure -L benchmark

# Sanitizer pass (the `asan` preset of CMakePresets.json): the same unit and app tests built
# with ASan+UBSan, RelWithDebInfo, no benchmarks, in their own tree. Any report fails the run:
# leaks, out-of-bounds, use-after-free, and undefined behaviour (halt_on_error). The fuzz
# targets are not run here (ctest --preset fuzz; clang only), nor the install and firmware
# tests (their builds are not sanitized), nor the viewer's browser test (a browser, not memory).
# GEOFLIGHT_SKIP_ASAN=1 skips the pass; ASAN_BUILD_DIR moves its tree.
if [ "${GEOFLIGHT_SKIP_ASAN:-0}" != 1 ]; then
  asan_build="${ASAN_BUILD_DIR:-$GEOFLIGHT_ROOT/build-asan}"
  BUILD_TYPE=RelWithDebInfo geoflight_build "$asan_build" -DGEOFLIGHT_SANITIZE=ON -DGEOFLIGHT_BUILD_BENCHMARKS=OFF
  cd "$asan_build"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --output-on-failure -j "${JOBS:-2}" -LE 'benchmark|fuzz|install|firmware|python|viewer'
fi
