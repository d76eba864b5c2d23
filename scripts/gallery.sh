#!/usr/bin/env bash
# docs/gallery.md: for each scene of cases/ (and one stiff and one extreme case), three frames of a
# real run side by side (the start, the moment of largest kinetic energy, the end) and its energy
# plot, all from this build.
#
#   scripts/gallery.sh [SPH_VIS]   # default: build/release/sph-vis
set -euo pipefail
binary=$(realpath "${1:-$(dirname "$0")/../build/release/sph-vis}")  # before cd: a path from the caller's folder
cd "$(dirname "$0")/.."
for tool in python3 ffmpeg; do
  command -v "$tool" >/dev/null || { echo "gallery: $tool is needed" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Made in $work and moved into docs/ at the end: a failed run leaves the gallery as it was.
out=$work/gallery
mkdir -p "$out"
scenes=(one-particle two-particles three-particles four-particles dam-break block-drop droplet wave-tank
        stiff/stiff-fluid extreme/droplet-impact)

{
  echo "# Gallery"
  echo
  echo "Every scene of \`cases/\`, and one stiff and one extreme case, as \`sph-vis\` draws them: the"
  echo "start, the moment of the largest kinetic energy (for a fall, just before it strikes; the middle"
  echo "of a run still speeding up at its end), and the end, then \`energy.png\`."
  echo "Made by \`scripts/gallery.sh\` from real runs of this build (frames 400 pixels wide, a snapshot"
  echo "every 100 output times; the run's own settings otherwise)."
} > "$work/gallery.md"

for scene in "${scenes[@]}"; do
  name=${scene//\//-}
  run=$work/$name
  "$binary" --case "$scene" --frame-every 100 --frame-size 400 --outputs energy energy-plot vtp frames --quiet \
    --output "$run" </dev/null || [ $? -eq 4 ]
  # The snapshot nearest the largest E_k: snapshots are every 100 output times from t = 0.
  peak=$(python3 - "$run/energy.txt" <<'PY'
import sys
rows = [line.split() for line in open(sys.argv[1])]
peak = max(range(len(rows)), key=lambda n: float(rows[n][1]))
print(round(peak / 100))
PY
)
  frames=("$run"/frames/frame_*.png)
  last=$((${#frames[@]} - 1))
  # A run still speeding up at its end has its largest E_k there: its middle is shown instead.
  [ "$peak" -lt "$last" ] || peak=$((last / 2))
  pick() { printf '%s/frames/frame_%06d.png' "$run" "$1"; }
  ffmpeg -loglevel error -y -i "$(pick 0)" -i "$(pick "$peak")" -i "$(pick "$last")" \
    -filter_complex hstack=inputs=3 "$out/$name.png"
  ffmpeg -loglevel error -y -i "$run/energy.png" -vf scale=800:-2 "$out/$name-energy.png"
  {
    echo
    echo "## $scene"
    echo
    python3 - "$run" 0 "$peak" "$last" <<'PY'
import json, re, sys
run, picked = sys.argv[1], [int(k) for k in sys.argv[2:]]
times = [float(t) for t in re.findall(r'timestep="([^"]+)"', open(run + "/particles.pvd").read())]
report = json.load(open(run + "/run.json"))
shown = ", ".join(f"{times[k]:.4g}" for k in picked)
print(f"t = {shown} s; {report['particles']} particle{'s' if report['particles'] != 1 else ''}, {report['outcome']}.")
PY
    echo
    echo "![$scene: start, splash, end](gallery/$name.png)"
    echo
    echo "![$scene: energy](gallery/$name-energy.png)"
  } >> "$work/gallery.md"
done
rm -rf docs/gallery
mv "$out" docs/gallery
mv "$work/gallery.md" docs/gallery.md
echo "gallery: docs/gallery.md and docs/gallery/ (${#scenes[@]} scenes)" >&2
