find_package(benchmark REQUIRED)
add_executable(sph-bench bench_core.cpp)
target_link_libraries(sph-bench PRIVATE sph_core benchmark::benchmark)
set_target_properties(sph-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
