#!/usr/bin/env bash
# scripts/paraview/open-run.py on a real run: it opens the series (particles and walls) and writes
# a screenshot of the frames' size and an animation of one image per snapshot. Skipped (exit 77)
# without pvpython: on Debian 12 ParaView's packages cannot be installed beside libvtk9-dev (the
# README says how to get one beside it); SPH_PVPYTHON names one that is not on the PATH.
#   tests/check_paraview_script.sh SOURCE_DIR SPH_VIS
set -euo pipefail
source_dir=$1
sph_vis=$2
pvpython=${SPH_PVPYTHON:-$(command -v pvpython || true)}
if [ -z "$pvpython" ]; then
  echo "paraview script: skipped: no pvpython on the PATH and no SPH_PVPYTHON" >&2
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$sph_vis" --case block-drop --T 0.3 --frame-every 500 --frame-size 400 --quiet --output "$work/run" </dev/null
launcher=()
[ -n "${DISPLAY:-}" ] || launcher=(xvfb-run -a -s "-screen 0 1280x1024x24")
# $pvpython unquoted: it may be a command with its environment ("env LD_LIBRARY_PATH=... pvpython").
# shellcheck disable=SC2086
"${launcher[@]}" $pvpython "$source_dir/scripts/paraview/open-run.py" "$work/run" --screenshot "$work/shot.png" \
  --time 0.3 --animation "$work/movie.png" </dev/null
size=$(grep -o '"width": [0-9]*\|"height": [0-9]*' "$work/run/run.json" | head -n 2 | grep -o '[0-9]*' | paste -sd x)
file "$work/shot.png" | grep -q "PNG image data, ${size/x/ x }," || {
  echo "paraview script: the screenshot is not a PNG of ${size}: $(file "$work/shot.png")" >&2
  exit 1
}
snapshots=$(grep -c 'part="0"' "$work/run/particles.pvd")
images=$(find "$work" -maxdepth 1 -name 'movie.*.png' | wc -l)
[ "$images" -eq "$snapshots" ] || {
  echo "paraview script: $images images of the animation for $snapshots snapshots" >&2
  exit 1
}
echo "paraview script: a ${size} screenshot and ${images} images of the animation" >&2
