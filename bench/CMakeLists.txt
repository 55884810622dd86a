find_package(benchmark REQUIRED)
file(GLOB VTOLKIT_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(vtolkit_bench ${VTOLKIT_BENCH_SOURCES})
target_link_libraries(vtolkit_bench PRIVATE vtolkit_app benchmark::benchmark_main)
target_compile_options(vtolkit_bench PRIVATE -O3)
# Benchmarks run from the build tree and read scenarios from this source tree.
target_compile_definitions(vtolkit_bench PRIVATE VTOLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
