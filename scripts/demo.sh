#!/usr/bin/env bash
# Builds geoflight and flies the demo mission; prints where the log, summary and plots went.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
geoflight_install_packages

build="${BUILD_DIR:-$GEOFLIGHT_ROOT/build}"
geoflight_build "$build"
scenario="${1:-city.yaml}"
out="${OUT_DIR:-$GEOFLIGHT_ROOT/out/${scenario%.yaml}}"
set +e
"$build/uav_sim" --scenario "$scenario" --out "$out" --plot
rc=$?
set -e
echo "log:     $out/log.csv"
echo "summary: $out/summary.json"
exit $rc
