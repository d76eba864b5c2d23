#!/usr/bin/env bash
# The refactoring check: energy.txt and output.txt of every scene in cases/, on 1 to 4 ranks, in
# fixed and adaptive mode, with both schemes, plus one run with frames (.vtp, .pvd and PNG files),
# written by one build and compared byte for byte with those of another.
#
#   scripts/compare-outputs.sh record DIR SPH_VIS   # run every case with SPH_VIS, keep the files in DIR
#   scripts/compare-outputs.sh check DIR SPH_VIS    # run them again with SPH_VIS, compare with DIR
#
# Typically: record with the build of the commit before a change, check with the build after it.
# One rank runs each scene to its T; 2 to 4 ranks run it to min(T, 0.2 s), which crosses the
# strips' cuts many times. Exit code 1 when any file differs.
set -euo pipefail
mode=${1:?record or check}
dir=${2:?folder of the recorded files}
binary=$(realpath "${3:?the sph-vis to run}")
cd "$(dirname "$0")/.."
# HWLOC_COMPONENTS=-gl: mpirun's hwloc would open X displays :0 to :9, where a server that goes
# away ends the job (see tests/command.hpp).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 HWLOC_COMPONENTS=-gl
work=$dir
[ "$mode" = record ] || work=$(mktemp -d)
[ "$mode" = record ] || trap 'rm -rf "$work"' EXIT
mkdir -p "$work"

# run NAME RANKS ARGS...: one run into $work/NAME; an unstable run (exit 4) still writes its files.
# In check mode a run that was not recorded (a scene added since) is skipped, and said so.
run() {
  local name=$1 ranks=$2
  shift 2
  if [ "$mode" = check ] && [ ! -d "$dir/$name" ]; then
    echo "compare-outputs: $name was not recorded: not compared" >&2
    return 0
  fi
  local launcher=()
  [ "$ranks" -eq 1 ] || launcher=(mpirun --oversubscribe -np "$ranks")
  local status=0
  "${launcher[@]}" "$binary" "$@" --quiet --output "$work/$name" 2>"$work/$name.stderr" </dev/null || status=$?
  if [ "$status" -ne 0 ] && [ "$status" -ne 4 ]; then
    echo "compare-outputs: $name exited with $status: $(head -c 300 "$work/$name.stderr")" >&2
    return 1
  fi
  rm -f "$work/$name.stderr" "$work/$name/run.json"  # run.json holds wall times
}

while read -r file; do
  scene=${file#cases/}
  scene=${scene%.ini}
  T=$(sed -n 's/^T *= *//p' "$file")
  T=${T:-2}
  short=$(awk -v t="$T" 'BEGIN { print (t < 0.2 ? t : 0.2) }')
  for dt_mode in fixed adaptive; do
    for scheme in coursework second-order; do
      tag=$(echo "$scene" | tr / _)-$dt_mode-$scheme
      run "$tag-1" 1 --case "$file" --dt-mode "$dt_mode" --scheme "$scheme" --outputs energy positions
      for ranks in 2 3 4; do
        run "$tag-$ranks" "$ranks" --case "$file" --T "$short" --dt-mode "$dt_mode" --scheme "$scheme" \
          --outputs energy positions
      done
    done
  done
done < <(find cases -name '*.ini' | sort)
# The in-situ files too: .vtp series, .pvd, frames and energy.png, on 2 ranks.
run frames 2 --case cases/block-drop.ini --T 0.25 --frame-every 500 --frame-size 256x256

[ "$mode" = record ] && { echo "compare-outputs: recorded $(find "$work" -type f | wc -l) files in $dir" >&2; exit 0; }
if diff -rq -x .sph-vis.lock "$dir" "$work" >"$work.diff" 2>&1; then
  echo "compare-outputs: all $(find "$dir" -type f | wc -l) files identical" >&2
  rm -f "$work.diff"
else
  cat "$work.diff" >&2
  rm -f "$work.diff"
  exit 1
fi
