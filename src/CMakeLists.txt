add_library(sph_core
  cell_grid.cpp
  comm.cpp
  decomposition.cpp
  config.cpp
  energy_log.cpp
  exact_sum.cpp
  forces.cpp
  initial_conditions.cpp
  integrator.cpp
  number_format.cpp
  observer.cpp
  particles.cpp
  positions_file.cpp
  progress.cpp
  run_report.cpp
  scene.cpp
  simulation.cpp
  stage_timers.cpp
  study.cpp
  time_step.cpp
)
target_include_directories(sph_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sph_core PRIVATE Boost::program_options nlohmann_json::nlohmann_json)
target_compile_definitions(sph_core PRIVATE
  SPH_SOURCE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases"
  SPH_INSTALLED_CASES_DIR="${CMAKE_INSTALL_FULLDATADIR}/sph-vis/cases"
  SPH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# The MPI communicator: its own library, so that the core and its tests never need MPI.
add_library(sph_mpi mpi_comm.cpp)
target_link_libraries(sph_mpi PUBLIC sph_core PRIVATE MPI::MPI_CXX)

add_executable(sph-vis main.cpp)
target_link_libraries(sph-vis PRIVATE sph_core sph_mpi)
if(SPH_WITH_VTK)
  target_link_libraries(sph-vis PRIVATE sph_render)
else()
  target_sources(sph-vis PRIVATE no_visual_outputs.cpp)
endif()
set_target_properties(sph-vis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS sph-vis)
