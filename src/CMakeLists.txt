# The solver library: each folder a layer that uses only the ones listed before it.
add_library(sph_core
  # data: the scene's plain description, the particle arrays, the cell grid, exact sums
  data/cell_grid.cpp
  data/exact_sum.cpp
  data/particles.cpp
  data/row_bands.cpp
  data/scene.cpp
  data/thread_shares.cpp
  # model: the SPH model's kernels, pair terms, integrator, walls, stability limits, initial state
  model/boundary_particles.cpp
  model/consistent_model.cpp
  model/density.cpp
  model/fluid_model.cpp
  model/initial_conditions.cpp
  model/integrator.cpp
  model/pair_loop.cpp
  model/time_step.cpp
  # parallel: the communication interface and the decomposition into strips
  parallel/comm.cpp
  parallel/decomposition.cpp
  parallel/halo_exchange.cpp
  parallel/load_balancer.cpp
  # run: the step as a list of stages, and the observers' loop
  run/diagnosis.cpp
  run/observer.cpp
  run/run_tally.cpp
  run/simulation.cpp
  run/simulation_state.cpp
  run/snapshot.cpp
  run/stability_guard.cpp
  run/stage_timers.cpp
  run/step_controller.cpp
  # io: options and case files, text outputs, the run report, progress
  io/case_lookup.cpp
  io/checkpoint_file.cpp
  io/line_log.cpp
  io/exclusion_log.cpp
  io/files.cpp
  io/frame_layout.cpp
  io/line_file.cpp
  io/number_format.cpp
  io/options.cpp
  io/output_lock.cpp
  io/positions_file.cpp
  io/progress.cpp
  io/run_config.cpp
  io/run_estimate.cpp
  io/run_report.cpp
  io/scene_reader.cpp
  io/scene_validation.cpp
  io/stop_signals.cpp
  io/text.cpp
)
target_include_directories(sph_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
file(RELATIVE_PATH datadir_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR})
target_link_libraries(sph_core PRIVATE Boost::program_options nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(sph_core PRIVATE
  SPH_SOURCE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases"
  SPH_INSTALLED_CASES_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sph-vis/cases"
  SPH_DATADIR_FROM_BINDIR="${datadir_from_bindir}")

# The world communicator: MPI in its own library, so that the core and its tests never need MPI;
# a build without MPI runs on one rank.
if(SPH_WITH_MPI)
  add_library(sph_world parallel/mpi_comm.cpp)
  target_link_libraries(sph_world PUBLIC sph_core PRIVATE MPI::MPI_CXX)
else()
  add_library(sph_world parallel/serial_world.cpp)
  target_link_libraries(sph_world PUBLIC sph_core)
endif()

# The commit --version names, looked up at every build (the header changes only with the commit).
set(commit_header ${PROJECT_BINARY_DIR}/generated/sph_commit.hpp)
add_custom_target(sph_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${commit_header}
          -P ${PROJECT_SOURCE_DIR}/scripts/commit-header.cmake
  BYPRODUCTS ${commit_header})

add_executable(sph-vis main.cpp)
target_link_libraries(sph-vis PRIVATE sph_core sph_world)
add_dependencies(sph-vis sph_commit)
target_include_directories(sph-vis PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(sph-vis PRIVATE SPH_VERSION="${PROJECT_VERSION}" SPH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(SPH_WITH_VTK)
  target_link_libraries(sph-vis PRIVATE sph_render)
else()
  target_sources(sph-vis PRIVATE io/no_visual_outputs.cpp)
endif()
set_target_properties(sph-vis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS sph-vis)

# The studies: running scenes in this process and their tables (no VTK), used by sph-study and the
# accuracy tests; sph-study itself draws its figures with the render library's charts.
add_library(sph_study study/study.cpp study/accuracy_reading.cpp study/inviscid_energy.cpp study/front_comparison.cpp)
target_link_libraries(sph_study PUBLIC sph_core)
target_compile_definitions(sph_study PRIVATE SPH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# sph-study: the stability map and the error-against-run-time study (docs/stability.md, docs/accuracy.md).
if(SPH_WITH_VTK)
  add_executable(sph-study study/main.cpp study/stability_map.cpp study/stability_pages.cpp study/accuracy.cpp study/consistent_accuracy.cpp study/surge_front.cpp
                           study/tank_layers.cpp)
  target_link_libraries(sph-study PRIVATE sph_study sph_render)
  target_compile_definitions(sph-study PRIVATE SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(sph-study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS sph-study)
  install(FILES ${PROJECT_SOURCE_DIR}/tests/data/martin_moyce_1952_surge_front.csv
                ${PROJECT_SOURCE_DIR}/tests/data/martin_moyce_1952_column_height.csv
    DESTINATION ${CMAKE_INSTALL_DATADIR}/sph-vis/data)
endif()
