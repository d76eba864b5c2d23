#!/usr/bin/env bash
# Installs the Debian 12 packages that building and testing sph-vis need, skipping those already
# there. Uses sudo when not run as root.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libboost-program-options-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  openmpi-bin libopenmpi-dev
  libvtk9-dev libisal-dev xvfb ffmpeg
  fonts-dejavu-core  # the typeface of frames and charts
  dpkg-dev file  # cpack -G DEB: dpkg-shlibdeps finds the libraries the binaries need
  procps  # pgrep and pkill, for the tests that signal runs and their children
  hyperfine
  ccache  # the builds of scripts/test-all.sh share the objects they have in common
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
echo "setup: ${#missing[@]} packages to install: ${missing[*]}" >&2
echo "setup: updating the package lists (apt-get update)" >&2
"${as_root[@]}" apt-get update -qq
# With their dependencies these are a few hundred packages and take minutes: apt's own line for
# each package it sets up is the progress, one short line each.
echo "setup: downloading and installing (apt-get install); each package is listed as it is set up" >&2
# env after sudo: sudo would drop a variable set before it, and debconf would ask questions.
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" |
  sed -n 's/^Setting up \([^ ]*\).*/setup:   \1/p' >&2
echo "setup: done" >&2
