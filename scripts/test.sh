#!/usr/bin/env bash
# Builds geoflight and runs the whole test suite with ctest: unit tests in parallel, then the
# benchmarks one at a time (they are timing programs and want a quiet machine).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
geoflight_install_packages

build="${BUILD_DIR:-$GEOFLIGHT_ROOT/build}"
geoflight_build "$build"
cd "$build"
ctest --output-on-failure -j "${JOBS:-2}" -LE 'benchmark|fuzz|sanitize'
ctest --output-on-failure -L benchmark
