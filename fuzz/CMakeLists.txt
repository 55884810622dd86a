# libFuzzer harnesses of vtolkit's input parsers, a project of its own (configured with clang++:
# see fuzz/run.sh, which `make test` (ctest fuzz_short) and `make fuzz` call). Only the sources the
# parsers need are compiled, instrumented with libFuzzer, AddressSanitizer and UndefinedBehavior-
# Sanitizer including float-cast-overflow (which GCC's UBSan in the main build does not check).
cmake_minimum_required(VERSION 3.22)
project(vtolkit_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# -O1 with line tables: the usual fuzzing build (fast to compile, symbolised reports); no build
# type, so CMake adds nothing else.
set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} -O1 -gline-tables-only")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(SANITIZERS address,undefined,float-cast-overflow)

# The parsers: scenario (with the parameter table and model.aero), YAML input, campaign files,
# the aero CSV reader. The controller parameters, their checks and the plants' metric names live in
# the registry (src/registry/*), so its sources are compiled too (the runners come with them).
file(GLOB REGISTRY_SOURCES ${ROOT}/src/registry/*.cpp)
# The harnesses only parse: the registry's runners are compiled but never run here, so they are
# built without optimisation (their closed-loop templates are most of the build's time at -O1).
set_source_files_properties(${REGISTRY_SOURCES} PROPERTIES COMPILE_OPTIONS "-O0")
add_library(vtolkit_fuzz_parsers STATIC
  ${ROOT}/src/scenario/scenario.cpp
  ${ROOT}/src/scenario/yaml_input.cpp
  ${REGISTRY_SOURCES}
  ${ROOT}/src/aero/aero_config.cpp
  ${ROOT}/src/aero/aero_model_file.cpp
  ${ROOT}/src/aero/aero_samples.cpp
  ${ROOT}/src/io/atomic_file.cpp
  ${ROOT}/src/campaign/campaign_file.cpp)
target_include_directories(vtolkit_fuzz_parsers PUBLIC ${ROOT}/src ${ROOT}/include)
target_link_libraries(vtolkit_fuzz_parsers PUBLIC Eigen3::Eigen Boost::boost yaml-cpp)
target_compile_options(vtolkit_fuzz_parsers PUBLIC -fsanitize=fuzzer-no-link,${SANITIZERS}
                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(vtolkit_fuzz_parsers PUBLIC -fsanitize=${SANITIZERS})

foreach(h scenario override campaign aero_csv)
  add_executable(${h}_fuzzer ${h}_fuzzer.cpp)
  target_link_libraries(${h}_fuzzer PRIVATE vtolkit_fuzz_parsers)
  target_link_options(${h}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${h}_fuzzer PRIVATE VTOLKIT_SOURCE_DIR="${ROOT}")
endforeach()

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE vtolkit_fuzz_parsers)
