find_package(benchmark REQUIRED)
file(GLOB VTOLKIT_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
# SUNDIALS ARKODE is measured, not used (arkode_bench.cpp): built only when libsundials-dev is
# installed (not in scripts/install-deps.sh: it pulls in PETSc, hypre and more for one benchmark).
find_package(SUNDIALS QUIET COMPONENTS arkode nvecserial)
if(NOT SUNDIALS_FOUND)
  list(FILTER VTOLKIT_BENCH_SOURCES EXCLUDE REGEX "arkode_bench\\.cpp$")
endif()
add_executable(vtolkit_bench ${VTOLKIT_BENCH_SOURCES})
target_link_libraries(vtolkit_bench PRIVATE vtolkit_app benchmark::benchmark_main)
if(SUNDIALS_FOUND)
  target_link_libraries(vtolkit_bench PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared)
endif()
target_compile_options(vtolkit_bench PRIVATE -O3)
# Benchmarks run from the build tree and read scenarios from this source tree.
target_compile_definitions(vtolkit_bench PRIVATE VTOLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
