#!/usr/bin/env bash
# The check that the MPI and rendering tests do not flake beside a busy machine: runs their ctest
# labels under -j2 three times while another process starts and stops X servers (Xvfb on displays
# :0 to :29, each up for 0.1 to 1 s), as other users' jobs do on a shared machine. Exit code 1 when
# any round has a failure. Needs a configured and built preset (default: release).
#
#   scripts/stress-x.sh [PRESET] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
rounds=${2:-3}
command -v Xvfb >/dev/null || { echo "stress-x: no Xvfb (package xvfb)" >&2; exit 1; }

# Random X servers coming and going, until this script ends; the one up at the moment is named
# in $current, so that the end can stop it too.
current=$(mktemp)
churn() {
  while true; do
    display=$((RANDOM % 30))
    Xvfb ":$display" -nolisten tcp -screen 0 64x64x24 >/dev/null 2>&1 &
    server=$!
    echo "$server" >"$current"
    sleep "0.$((RANDOM % 9 + 1))"
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
  done
}
churn &
churner=$!
stop_churn() {
  kill "$churner" 2>/dev/null || true
  wait "$churner" 2>/dev/null || true
  kill "$(cat "$current")" 2>/dev/null || true
  rm -f "$current"
}
trap stop_churn EXIT

failed=0
for round in $(seq "$rounds"); do
  echo "== stress-x: round $round of $rounds" >&2
  if ! ctest --preset "$preset" -L "mpi|render" -j2 --output-on-failure; then
    echo "stress-x: round $round failed" >&2
    failed=1
  fi
done
[ "$failed" = 0 ] && echo "stress-x: $rounds rounds, no failure" >&2
exit "$failed"
