#!/usr/bin/env bash
# Builds and tests every configuration this machine can: with VTK (Debian's, rendering through a
# private Xvfb), without VTK (the core alone), and against the OSMesa VTK of
# scripts/build-osmesa-vtk.sh when it has been built.
set -euo pipefail
cd "$(dirname "$0")/.."
presets=(release release-novtk)
if [ -f .cache/osmesa-vtk/lib/cmake/vtk-9.1/vtk-config.cmake ]; then
  presets+=(release-osmesa)
else
  echo "test-all: no OSMesa VTK in .cache/osmesa-vtk (scripts/build-osmesa-vtk.sh builds it): skipping that configuration" >&2
fi
for preset in "${presets[@]}"; do
  echo "== $preset" >&2
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset"
done
