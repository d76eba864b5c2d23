find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of the core: no MPI, no VTK, no files beyond temporary ones.
add_executable(sph_unit_tests
  test_boundary_particles.cpp
  test_cell_grid.cpp
  test_checkpoint.cpp
  test_config.cpp
  test_consistent_model.cpp
  test_decomposition.cpp
  test_domain.cpp
  test_exact_sum.cpp
  test_frame_layout.cpp
  test_number_format.cpp
  test_initial_conditions.cpp
  test_kernels.cpp
  test_accuracy.cpp
  test_accuracy_reading.cpp
  test_observers.cpp
  test_physics.cpp
  test_oracle_references.cpp
  test_particles.cpp
  test_regression.cpp
  test_snapshot.cpp
  test_stability_guard.cpp
  test_step_controller.cpp
  test_text.cpp
  test_thread_shares.cpp
)
target_link_libraries(sph_unit_tests PRIVATE sph_core sph_study GTest::gtest_main)
target_compile_definitions(sph_unit_tests PRIVATE SPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                  SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sph_unit_tests PROPERTIES LABELS unit)

# The layers of ARCHITECTURE.md hold in the sources (and MPI, VTK and Boost stay in their files).
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layers PROPERTIES LABELS unit)

# The OSMesa preset against a VTK that renders through X only: configure must stop and say so.
if(SPH_WITH_VTK AND NOT SPH_VTK_HAS_OSMESA)
  add_test(NAME osmesa_preset_refuses_a_vtk_without_osmesa
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVTK_DIR=${VTK_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/osmesa-refusal -P ${CMAKE_CURRENT_SOURCE_DIR}/check_osmesa_refusal.cmake)
  set_tests_properties(osmesa_preset_refuses_a_vtk_without_osmesa PROPERTIES LABELS cli)
endif()

# Writes tests/data/oracle_energies.txt from the all-pairs oracle run (about 15 s); built with
# the tests so that it stays compilable, run by hand only (its file's header has the command).
add_executable(sph-oracle-references make_oracle_references.cpp)
target_link_libraries(sph-oracle-references PRIVATE sph_core)

# The ParaView script on a real run; skipped without pvpython.
if(SPH_WITH_VTK)
  add_test(NAME paraview_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview_script.sh ${PROJECT_SOURCE_DIR}
           $<TARGET_FILE:sph-vis>)
  set_tests_properties(paraview_script PROPERTIES LABELS render SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The documents' commands, as written (they name ./build/release: only that build runs them).
if(SPH_WITH_VTK AND SPH_WITH_MPI AND PROJECT_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build/release")
  add_test(NAME docs_commands COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_commands.sh ${PROJECT_SOURCE_DIR}
           ${PROJECT_BINARY_DIR})
  set_tests_properties(docs_commands PROPERTIES LABELS cli TIMEOUT 900)
endif()

# End-to-end tests: they run the sph-vis executable as a user would. In a sanitizer build what
# they check is the program they start, so their own code may be built plain: with no
# instrumentation and at -O0, test_user_cli.cpp compiled in 12.5 s against 38.6 s with
# AddressSanitizer and UndefinedBehaviorSanitizer at -O1 (the asan preset sets this).
option(SPH_PLAIN_LAUNCHER_TESTS "Build the tests that only start sph-vis with no sanitizer and no optimisation" OFF)
set(launcher_test_options "")
if(SPH_PLAIN_LAUNCHER_TESTS)
  set(launcher_test_options -fno-sanitize=all -O0 -g0)
endif()
add_executable(sph_cli_tests test_cli.cpp test_restart_cli.cpp test_user_cli.cpp)
target_compile_options(sph_cli_tests PRIVATE ${launcher_test_options})
target_link_libraries(sph_cli_tests PRIVATE sph_core GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(sph_cli_tests PRIVATE SPH_VIS_EXECUTABLE="$<TARGET_FILE:sph-vis>"
  SPH_BUILT_WITH_VTK=$<BOOL:${SPH_WITH_VTK}> SPH_BUILT_WITH_MPI=$<BOOL:${SPH_WITH_MPI}>
  SPH_CMAKE_COMMAND="${CMAKE_COMMAND}" SPH_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(sph_cli_tests sph-vis)
if(SPH_WITH_VTK)
  add_dependencies(sph_cli_tests sph-study)  # installed and run by the install test
endif()
gtest_discover_tests(sph_cli_tests PROPERTIES LABELS cli)

# The stiff and extreme scenes of cases/, each in adaptive and in fixed mode.
add_executable(sph_scene_tests test_scenes_cli.cpp)
target_link_libraries(sph_scene_tests PRIVATE sph_core GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(sph_scene_tests PRIVATE SPH_VIS_EXECUTABLE="$<TARGET_FILE:sph-vis>"
  SPH_BUILT_WITH_VTK=$<BOOL:${SPH_WITH_VTK}>)
add_dependencies(sph_scene_tests sph-vis)
gtest_discover_tests(sph_scene_tests PROPERTIES LABELS scenes TIMEOUT 300)

# MPI: the in-process checks on 1 to 4 ranks, and sph-vis under mpirun.
if(SPH_WITH_MPI)
  add_executable(sph_mpi_tests test_mpi.cpp test_mpi_runs.cpp)
  target_link_libraries(sph_mpi_tests PRIVATE sph_core sph_world GTest::gtest)
  foreach(ranks 1 2 3 4)
    add_test(NAME mpi_ranks_${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe $<TARGET_FILE:sph_mpi_tests>)
    # 20 s alone; the ranks' barriers slow it most when other jobs share the cores (300 s was
    # exceeded on 4 ranks beside two busy processes), and a timeout is for a hang.
    set_tests_properties(mpi_ranks_${ranks} PROPERTIES
      LABELS mpi TIMEOUT 900
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;HWLOC_COMPONENTS=-gl")
  endforeach()

  add_executable(sph_mpi_cli_tests test_mpi_cli.cpp)
  target_compile_options(sph_mpi_cli_tests PRIVATE ${launcher_test_options})
  target_link_libraries(sph_mpi_cli_tests PRIVATE sph_core GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(sph_mpi_cli_tests PRIVATE
    SPH_VIS_EXECUTABLE="$<TARGET_FILE:sph-vis>" SPH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(sph_mpi_cli_tests sph-vis)
  gtest_discover_tests(sph_mpi_cli_tests PROPERTIES LABELS mpi TIMEOUT 300)
endif()

# Headless render checks (build with VTK only).
if(SPH_WITH_VTK)
  add_executable(sph_render_tests render/test_render.cpp render/test_frames.cpp)
  target_link_libraries(sph_render_tests PRIVATE sph_render GTest::gtest)
  find_package(X11)
  if(X11_FOUND)
    target_link_libraries(sph_render_tests PRIVATE X11::X11)  # the private server's cookie
  endif()
  target_compile_definitions(sph_render_tests PRIVATE SPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(sph_render_tests PROPERTIES LABELS render TIMEOUT 120 DISCOVERY_TIMEOUT 60)

  add_executable(sph_render_cli_tests render/test_render_cli.cpp render/test_render_stops_cli.cpp
                 render/test_boundary_cli.cpp)
  target_link_libraries(sph_render_cli_tests PRIVATE sph_render GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(sph_render_cli_tests PRIVATE
    SPH_VIS_EXECUTABLE="$<TARGET_FILE:sph-vis>" SPH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(sph_render_cli_tests sph-vis)
  gtest_discover_tests(sph_render_cli_tests PROPERTIES LABELS render TIMEOUT 300)
endif()
