find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of the core: no MPI, no VTK, no files beyond temporary ones.
add_executable(sph_unit_tests
  test_cell_grid.cpp
  test_config.cpp
  test_exact_sum.cpp
  test_initial_conditions.cpp
  test_kernels.cpp
  test_physics.cpp
  test_regression.cpp
)
target_link_libraries(sph_unit_tests PRIVATE sph_core GTest::gtest_main)
target_compile_definitions(sph_unit_tests PRIVATE SPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(sph_unit_tests PROPERTIES LABELS unit)

# End-to-end tests: they run the sph-vis executable as a user would.
add_executable(sph_cli_tests test_cli.cpp)
target_link_libraries(sph_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(sph_cli_tests PRIVATE SPH_VIS_EXECUTABLE="$<TARGET_FILE:sph-vis>")
add_dependencies(sph_cli_tests sph-vis)
gtest_discover_tests(sph_cli_tests PROPERTIES LABELS cli)
