#!/usr/bin/env bash
# Builds, once, a VTK 9.1 that renders with OSMesa (no X server at all) from Debian 12's own
# source packages, into PREFIX (default: .cache/osmesa-vtk, ignored by git). About 45 minutes on
# two cores. sph-vis then finds it with -DVTK_DIR=PREFIX/lib/cmake/vtk-9.1 (the release-osmesa
# preset does that), and scripts/test-all.sh (so CI) tests that build too when it is there, in
# this clone or linked from the user's cache folder.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
prefix=${1:-$root/.cache/osmesa-vtk}
jobs=${JOBS:-$(nproc)}
mkdir -p "$prefix/src"
cd "$prefix/src"

# Other clones on this machine (a CI run's among them) find the build through this link.
link_in_user_cache() {
  local cache=${XDG_CACHE_HOME:-$HOME/.cache}/sph-vis
  mkdir -p "$cache"
  ln -sfn "$(cd "$prefix" && pwd -P)" "$cache/osmesa-vtk"
}

if [ -f "$prefix/lib/cmake/vtk-9.1/vtk-config.cmake" ]; then
  link_in_user_cache
  echo "osmesa-vtk: already built in $prefix" >&2
  exit 0
fi

as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
"${as_root[@]}" apt-get install -y -qq libosmesa6-dev libvtk9-dev ninja-build dpkg-dev >/dev/null

# Source packages: a deb-src list of our own, beside the system's lists, not replacing them.
if ! ls vtk9_*.orig.tar.* >/dev/null 2>&1 || ! ls glew_*.orig.tar.* >/dev/null 2>&1; then
  sources=$prefix/src/deb-src.list
  echo "deb-src http://deb.debian.org/debian bookworm main" >"$sources"
  apt_src=(-o Dir::Etc::SourceList="$sources" -o Dir::Etc::SourceParts=/dev/null
           -o Dir::State::Lists="$prefix/src/lists")
  mkdir -p "$prefix/src/lists/partial"
  apt-get "${apt_src[@]}" update -qq
  apt-get "${apt_src[@]}" source --download-only glew vtk9
fi

# GLEW built for OSMesa: Debian's is built for GLX and cannot initialise on an OSMesa context.
if [ ! -f "$prefix/glew/lib64/libGLEW.so" ] && [ ! -f "$prefix/glew/lib/libGLEW.so" ]; then
  rm -rf glew-src && mkdir glew-src
  tar -xf glew_*.orig.tar.* -C glew-src --strip-components=1
  make -C glew-src -j"$jobs" SYSTEM=linux-osmesa GLEW_DEST="$prefix/glew" glew.lib.shared glew.lib.static install >/dev/null
fi
glew_lib=$(ls "$prefix"/glew/lib*/libGLEW.so | head -n 1)

# An interrupted build resumes where it stopped: ninja keeps track in vtk-build.
if [ ! -f vtk-src/CMakeLists.txt ]; then
  rm -rf vtk-src && mkdir vtk-src
  tar -xf vtk9_*.orig.tar.* -C vtk-src --strip-components=1
fi
externals=(doubleconversion eigen expat freetype jpeg jsoncpp lz4 lzma png tiff utf8 zlib gl2ps)
external_flags=()
for name in "${externals[@]}"; do external_flags+=("-DVTK_MODULE_USE_EXTERNAL_VTK_${name}=ON"); done
modules=(IOXML IOImage RenderingOpenGL2 RenderingContextOpenGL2 ChartsCore ViewsContext2D RenderingFreeType
         InteractionStyle RenderingAnnotation FiltersSources ImagingCore)
module_flags=()
for name in "${modules[@]}"; do module_flags+=("-DVTK_MODULE_ENABLE_VTK_${name}=YES"); done
group_flags=()
for group in StandAlone Rendering Imaging MPI Qt Web Views; do group_flags+=("-DVTK_GROUP_ENABLE_${group}=DONT_WANT"); done

cmake -S vtk-src -B vtk-build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_RPATH="$prefix/lib;$(dirname "$glew_lib")" \
  -DVTK_BUILD_TESTING=OFF -DVTK_BUILD_EXAMPLES=OFF -DVTK_WRAP_PYTHON=OFF -DVTK_WRAP_JAVA=OFF \
  "${group_flags[@]}" "${module_flags[@]}" \
  -DVTK_OPENGL_HAS_OSMESA=ON -DVTK_USE_X=OFF -DVTK_DEFAULT_RENDER_WINDOW_OFFSCREEN=ON \
  "${external_flags[@]}" \
  -DVTK_MODULE_USE_EXTERNAL_VTK_glew=ON -DGLEW_INCLUDE_DIR="$prefix/glew/include" -DGLEW_LIBRARY="$glew_lib" \
  >/dev/null
cmake --build vtk-build -j"$jobs"
cmake --install vtk-build >/dev/null
link_in_user_cache
echo "osmesa-vtk: installed in $prefix" >&2
