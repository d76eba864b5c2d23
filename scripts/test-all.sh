#!/usr/bin/env bash
# Builds and tests every configuration this machine can: with VTK (Debian's, rendering through a
# private Xvfb), without VTK (the core and MPI), the core alone (no VTK, no MPI), against the
# OSMesa VTK of scripts/build-osmesa-vtk.sh when it has been built, the unit, CLI and MPI tests
# under AddressSanitizer and UndefinedBehaviorSanitizer (the MPI library's tests on 2 and 3 ranks,
# an even and an uneven split; the release build runs them on 1 to 4), the rendering tests under
# ThreadSanitizer; then scripts/stress-x.sh on the release build. Without VTK, the MPI library
# tests (mpi_ranks_N) are left out: they are the same program as the release build's, which
# runs them, and the build without VTK changes only sph-vis, whose tests run.
# The sanitizer presets compile at -O1 -g1, which keeps the line tables their reports need: at
# -O2 -g, UBSan's checks made the pair loop's one file take three minutes to compile.
set -euo pipefail
cd "$(dirname "$0")/.."
presets=(release release-novtk release-core)
# This clone's own build of it, or the one another clone on this machine made (the build script
# leaves a link in the user's cache folder).
osmesa_vtk=""
for prefix in .cache/osmesa-vtk "${XDG_CACHE_HOME:-$HOME/.cache}/sph-vis/osmesa-vtk"; do
  if [ -f "$prefix/lib/cmake/vtk-9.1/vtk-config.cmake" ]; then
    osmesa_vtk=$(cd "$prefix" && pwd -P)
    presets+=(release-osmesa)
    break
  fi
done
[ -n "$osmesa_vtk" ] || echo "test-all: no OSMesa VTK (scripts/build-osmesa-vtk.sh builds one): skipping that configuration" >&2
presets+=(asan tsan)
# Every configuration runs even when one before it failed; the summary at the end says which.
summary=()
failed=0
for preset in "${presets[@]}"; do
  echo "== $preset" >&2
  started=$SECONDS
  extra=()
  [ "$preset" != release-osmesa ] || extra=(-DVTK_DIR="$osmesa_vtk/lib/cmake/vtk-9.1")
  if ! cmake --preset "$preset" "${extra[@]}" >/dev/null; then
    summary+=("$preset: configure failed")
  elif ! cmake --build --preset "$preset"; then
    summary+=("$preset: build failed")
  # Two at a time, as on any busy machine: the tests must not depend on running alone.
  elif ! ctest --preset "$preset" -j2; then
    summary+=("$preset: tests failed")
  else
    summary+=("$preset: passed in $((SECONDS - started)) s")
    continue
  fi
  failed=1
done
# The MPI and rendering tests beside X servers that come and go, once (scripts/stress-x.sh alone
# repeats them three times).
echo "== stress-x" >&2
started=$SECONDS
if scripts/stress-x.sh release 1; then
  summary+=("stress-x: passed in $((SECONDS - started)) s")
else
  summary+=("stress-x: failed")
  failed=1
fi
echo "== test-all" >&2
printf '  %s\n' "${summary[@]}" >&2
exit "$failed"
