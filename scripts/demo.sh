#!/usr/bin/env bash
# Builds geoflight and flies the demo mission; prints where the log, summary, plots, the
# interactive viewer and the animation went. ANIMATION=0 skips the animation; SPEEDUP (default
# 4) is its seconds of flight per second of video.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
geoflight_install_packages "${GEOFLIGHT_VIEWER_PACKAGES[@]}"

build="${BUILD_DIR:-$GEOFLIGHT_ROOT/build}"
geoflight_build "$build"
scenario="${1:-city.yaml}"
out="${OUT_DIR:-$GEOFLIGHT_ROOT/out/${scenario%.yaml}}"
set +e
"$build/uav_sim" --scenario "$scenario" --out "$out" --plot
rc=$?
set -e
animation=""
if [ "${ANIMATION:-1}" != 0 ] && [ -f "$out/plots/viewer.html" ]; then
  animation="$(/usr/bin/python3 "$GEOFLIGHT_ROOT/scripts/flight_animation.py" "$out" --speedup "${SPEEDUP:-4}" || true)"
fi
echo "log:       $out/log.csv"
echo "summary:   $out/summary.json"
echo "viewer:    ${out}/plots/viewer.html (open it in a browser; works offline)"
echo "animation: ${animation:-not written (see the messages above)}"
exit $rc
