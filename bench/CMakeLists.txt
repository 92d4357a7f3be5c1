find_package(benchmark REQUIRED)
add_executable(bench_edmd bench_edmd.cpp)
target_link_libraries(bench_edmd PRIVATE roughgas_edmd benchmark::benchmark)
target_compile_definitions(bench_edmd PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
