cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's and MPI's CMake packages probe the C compiler.
project(sph-vis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPH_WITH_VTK "Build the VTK outputs (frames, .vtp series, energy plot) in render/" ON)
option(SPH_WITH_MPI "Build the MPI communicator (runs on several ranks under mpirun)" ON)
option(SPH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SPH_BUILD_BENCHMARKS "Build the Google Benchmark target" ON)

# The release builds with and without VTK and MPI compile the same core and unit tests: through
# ccache (scripts/setup.sh installs it) each of those objects is compiled once for all of them.
# -DCMAKE_CXX_COMPILER_LAUNCHER= (empty) builds without it.
find_program(SPH_CCACHE ccache)
if(SPH_CCACHE AND NOT DEFINED CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SPH_CCACHE})
endif()

include(GNUInstallDirs)
# An installed binary keeps the paths of libraries outside the system's folders (a VTK built
# with OSMesa in .cache/): without them it could not start.
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# MPI for the communicator, and before VTK: Debian's VTK package looks for MPI itself and fails
# unless it was found first. A core-only build (both off) needs no MPI at all.
if(SPH_WITH_MPI OR SPH_WITH_VTK)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# sqrt need not set errno: lets the compiler drop a branch from the pair loop. Results are unchanged.
add_compile_options(-fno-math-errno)
# No fused multiply-adds made from a * b + c: they round once instead of twice, so a build for a
# machine with FMA would give other bits than the portable one. Every build gives the same results.
add_compile_options(-ffp-contract=off)
# The portable build runs on any x86-64 (SSE2); SPH_NATIVE builds for this machine's instruction
# set (docs/benchmarks.md has what it gains), with the same results.
option(SPH_NATIVE "Build for the instruction set of the building machine (-march=native)" OFF)
if(SPH_NATIVE)
  add_compile_options(-march=native)
endif()

add_subdirectory(src)
if(SPH_WITH_VTK)
  add_subdirectory(render)
endif()

if(SPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPH_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmarks)
  # `cmake --build --preset release --target benchmarks` regenerates docs/benchmarks.md.
  add_custom_target(benchmarks
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/benchmarks.sh
    DEPENDS sph-bench $<TARGET_NAME_IF_EXISTS:sph-bench-output> sph-vis
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL)
endif()

install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sph-vis/cases FILES_MATCHING PATTERN "*.ini")
install(FILES scripts/paraview/open-run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/sph-vis/paraview)
# The license is the README's last section (the top folder holds no other document): its text,
# indented there as a block, is installed as the copyright file.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS README.md)
file(READ ${PROJECT_SOURCE_DIR}/README.md readme)
string(FIND "${readme}" "\n## License\n" license_at)
if(license_at EQUAL -1)
  message(FATAL_ERROR "README.md has no '## License' section, which the package installs as its copyright")
endif()
string(SUBSTRING "${readme}" ${license_at} -1 license)
string(REGEX REPLACE "^\n## License\n\n[^\n]*\n[^\n]*\n\n" "" license "${license}")
string(REGEX REPLACE "(^|\n)    " "\\1" license "${license}")
file(WRITE ${PROJECT_BINARY_DIR}/copyright "${license}")
install(FILES ${PROJECT_BINARY_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

# `cpack -G DEB` in a build folder packs the installed tree as a Debian package. The libraries it
# links are found by dpkg-shlibdeps; the programs and files it runs or reads are named here.
set(CPACK_PACKAGE_NAME sph-vis)
set(CPACK_PACKAGE_CONTACT "sph-vis authors <sph-vis@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Parallel SPH fluid simulation that renders its own frames, plot and ParaView series")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_BINARY_DIR}/copyright)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# mpirun for several ranks, Xvfb for frames on a machine with no display, the frames' typeface.
set(runtime_packages "")
if(SPH_WITH_MPI)
  list(APPEND runtime_packages openmpi-bin)
endif()
if(SPH_WITH_VTK)
  list(APPEND runtime_packages xvfb fonts-dejavu-core)
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "ffmpeg")  # --movie
endif()
list(JOIN runtime_packages ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
include(CPack)
