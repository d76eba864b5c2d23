# Configures the project with SPH_REQUIRE_OSMESA=ON (what the release-osmesa preset sets) against a
# VTK without OSMesa: it must fail at configure, naming the setting and the way out.
#   cmake -DSOURCE_DIR=<top folder> -DVTK_DIR=<its cmake folder> -DWORK_DIR=<scratch> -P tests/check_osmesa_refusal.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -DSPH_REQUIRE_OSMESA=ON -DVTK_DIR=${VTK_DIR}
          -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCHMARKS=OFF
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE ${WORK_DIR})
if(status EQUAL 0)
  message(FATAL_ERROR "configure with SPH_REQUIRE_OSMESA=ON succeeded against ${VTK_DIR}, which has no OSMesa")
endif()
if(NOT err MATCHES "SPH_REQUIRE_OSMESA: the VTK found .* does not render with OSMesa" OR
   NOT err MATCHES "scripts/build-osmesa-vtk.sh")
  message(FATAL_ERROR "configure failed without saying why:\n${err}")
endif()
