cmake_minimum_required(VERSION 3.22)
project(vtolkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VTOLKIT_WERROR "Treat warnings as errors" OFF)
option(VTOLKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VTOLKIT_BUILD_TESTS "Build the tests" ON)
option(VTOLKIT_BUILD_BENCH "Build the benchmarks" ON)
option(VTOLKIT_BUILD_PYTHON "Build the pybind11 module vtolkit" ON)

# Debian's interpreter, named explicitly: the python3 first on PATH may lack numpy/matplotlib.
set(VTOLKIT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter with numpy and matplotlib")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
# Campaigns across MPI ranks (src/campaign/campaign_mpi.cpp, docs/cluster.md): on when an MPI is
# found (Debian: openmpi-bin libopenmpi-dev); -DVTOLKIT_MPI=OFF builds without it.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API is used; not the deprecated C++ bindings
find_package(MPI COMPONENTS CXX QUIET)
option(VTOLKIT_MPI "Campaigns across MPI ranks (mpirun/srun vtolkit mc)" ${MPI_CXX_FOUND})
if(VTOLKIT_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "VTOLKIT_MPI=ON but no MPI was found (Debian: openmpi-bin libopenmpi-dev)")
endif()

add_library(vtolkit_warnings INTERFACE)
target_compile_options(vtolkit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict false positives inside std::string concatenation at -O2/-O3
  # (GCC bug 105329); they are not in our code.
  target_compile_options(vtolkit_warnings INTERFACE -Wno-restrict)
endif()
if(VTOLKIT_WERROR)
  target_compile_options(vtolkit_warnings INTERFACE -Werror)
endif()
# The sanitizer build (`cmake --preset sanitize`) uses clang++: its -fsanitize=undefined includes
# float-cast-overflow (GCC has the check but not as part of undefined),
# libFuzzer comes with it, and at -O1 -gline-tables-only it compiles this code
# about 3.5x faster than g++ -O2 -g (CPU time of src/registry/cascade_registration.cpp: 65 s
# against 224 s), which is most of CI's time.
set(VTOLKIT_SANITIZERS address,undefined)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(VTOLKIT_SANITIZERS address,undefined,float-cast-overflow)
endif()
if(VTOLKIT_SANITIZE)
  add_compile_options(-fsanitize=${VTOLKIT_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${VTOLKIT_SANITIZERS})
endif()
include(CMakeDependentOption)
cmake_dependent_option(VTOLKIT_FUZZ "Build the libFuzzer harnesses of the parsers (fuzz/)" ON
  "VTOLKIT_SANITIZE;CMAKE_CXX_COMPILER_ID STREQUAL \"Clang\"" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Header-only core: everything a flight computer needs (include/vtolkit/ except sim/): Eigen only.
add_library(vtolkit_core INTERFACE)
add_library(vtolkit::core ALIAS vtolkit_core)
set_target_properties(vtolkit_core PROPERTIES EXPORT_NAME core)
target_include_directories(vtolkit_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vtolkit_core INTERFACE Eigen3::Eigen)
target_compile_features(vtolkit_core INTERFACE cxx_std_20)

# Header-only simulation driver (include/vtolkit/sim/): the core + Boost.Odeint (headers only).
add_library(vtolkit_sim INTERFACE)
add_library(vtolkit::sim ALIAS vtolkit_sim)
set_target_properties(vtolkit_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(vtolkit_sim INTERFACE vtolkit_core Boost::boost)

# Compiled, non-real-time parts: scenario parsing, registry, runs, output.
file(GLOB VTOLKIT_SOURCES CONFIGURE_DEPENDS src/*/*.cpp)
# only the CLI uses MPI, through the module vtolkit_mpi.so (below)
list(FILTER VTOLKIT_SOURCES EXCLUDE REGEX "src/campaign/(campaign_mpi|mpi_session)\\.cpp$")
add_library(vtolkit_app STATIC ${VTOLKIT_SOURCES})
target_include_directories(vtolkit_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vtolkit_app PUBLIC vtolkit_sim yaml-cpp TBB::tbb PRIVATE vtolkit_warnings ${CMAKE_DL_LIBS})
set_target_properties(vtolkit_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(VTOLKIT_FUZZ)
  # Coverage feedback for the fuzzers (fuzz/): the parsers, the parameter table and the plant keys.
  # Not the per-controller registrations (src/registry/*_registration.cpp): they hold the closed
  # loops the sanitizer tests run, which the counters would slow; their checks still run under
  # ASan + UBSan when fuzzed, only without coverage guidance.
  file(GLOB VTOLKIT_FUZZED_SOURCES src/scenario/*.cpp src/registry/parameters.cpp
       src/registry/registry.cpp src/registry/plant_registry.cpp src/aero/aero_config.cpp
       src/aero/aero_model_file.cpp src/aero/aero_samples.cpp src/campaign/campaign_file.cpp)
  set_source_files_properties(${VTOLKIT_FUZZED_SOURCES} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

# No path of this tree is compiled in: `vtolkit reproduce` finds scenarios/ and scripts/ at run
# time (src/reproduce/data_dir.cpp): VTOLKIT_DATA_DIR, else ../share/vtolkit of an installed
# binary, else this file, which marks a build tree and names its source tree (development only).
file(WRITE ${PROJECT_BINARY_DIR}/vtolkit-data-dir.txt "${PROJECT_SOURCE_DIR}\n")
# The interpreter for plots (a system program, not a path of this tree; VTOLKIT_PYTHON overrides).
target_compile_definitions(vtolkit_app PRIVATE VTOLKIT_PYTHON_DEFAULT="${VTOLKIT_PYTHON}")

add_executable(vtolkit apps/vtolkit/main.cpp apps/vtolkit/aero_command.cpp)
target_link_libraries(vtolkit PRIVATE vtolkit_app CLI11::CLI11 vtolkit_warnings)
# Start-up (docs/performance.md#start-up): link only the libraries a symbol is taken from, and let
# the linker optimise the hash tables of the dynamic symbols.
target_link_options(vtolkit PRIVATE -Wl,--as-needed -Wl,-O1)
if(VTOLKIT_MPI)
  # MPI is the module vtolkit_mpi.so, dlopen()ed only when a launcher started the process
  # (src/campaign/campaign_mpi.hpp): a plain start maps none of Open MPI's libraries. The module
  # takes vtolkit::app's code from the executable, which exports those symbols for it.
  add_library(vtolkit_mpi MODULE src/campaign/campaign_mpi.cpp)
  target_include_directories(vtolkit_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(vtolkit_mpi PRIVATE vtolkit_sim yaml-cpp TBB::tbb MPI::MPI_CXX vtolkit_warnings)
  set_target_properties(vtolkit_mpi PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_options(vtolkit_mpi PRIVATE -Wl,--as-needed -Wl,-O1)
  target_sources(vtolkit PRIVATE src/campaign/mpi_session.cpp)
  target_link_options(vtolkit PRIVATE
    -Wl,--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/src/campaign/mpi_module_exports.list)
  set_property(TARGET vtolkit APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/src/campaign/mpi_module_exports.list)
  file(RELATIVE_PATH VTOLKIT_MPI_MODULE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/vtolkit)
  target_compile_definitions(vtolkit PRIVATE VTOLKIT_HAVE_MPI=1
                             VTOLKIT_MPI_MODULE_DIR="${VTOLKIT_MPI_MODULE_DIR}")
  add_dependencies(vtolkit vtolkit_mpi)  # the tests run the CLI target: its module comes with it
endif()

# ---- installation: find_package(vtolkit CONFIG) gives vtolkit::core and vtolkit::sim ------------
# Components: `development` (headers, CMake package), `runtime` (the CLI, its scenarios and plot
# scripts), `python` (the module, python/CMakeLists.txt). `cmake --install BUILD --prefix P`
# installs all three.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(TARGETS vtolkit_core EXPORT vtolkitCoreTargets COMPONENT development)
install(TARGETS vtolkit_sim EXPORT vtolkitSimTargets COMPONENT development)
set(VTOLKIT_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/vtolkit)  # header-only: arch-independent
install(EXPORT vtolkitCoreTargets NAMESPACE vtolkit:: DESTINATION ${VTOLKIT_CMAKE_DIR} COMPONENT development)
install(EXPORT vtolkitSimTargets NAMESPACE vtolkit:: DESTINATION ${VTOLKIT_CMAKE_DIR} COMPONENT development)
configure_package_config_file(cmake/vtolkitConfig.cmake.in ${PROJECT_BINARY_DIR}/vtolkitConfig.cmake
  INSTALL_DESTINATION ${VTOLKIT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vtolkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/vtolkitConfig.cmake ${PROJECT_BINARY_DIR}/vtolkitConfigVersion.cmake
  DESTINATION ${VTOLKIT_CMAKE_DIR} COMPONENT development)

install(TARGETS vtolkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(VTOLKIT_MPI)
  install(TARGETS vtolkit_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vtolkit COMPONENT runtime)
endif()
# The data `vtolkit reproduce` reads, laid out as in this tree under share/vtolkit: scenarios, the
# plot scripts and the pure-Python vtolkit package they import (vtolkit.plot; no compiled part).
set(VTOLKIT_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/vtolkit)
install(DIRECTORY scenarios DESTINATION ${VTOLKIT_DATA_INSTALL_DIR} COMPONENT runtime)
install(DIRECTORY scripts/ DESTINATION ${VTOLKIT_DATA_INSTALL_DIR}/scripts COMPONENT runtime
  FILES_MATCHING PATTERN "plot_*.py" PATTERN "report.py" PATTERN "__pycache__" EXCLUDE)
# `vtolkit report` (docs/report.md): the page's own script and style, and three.js as `npm ci` put it
# in web/node_modules (scripts/install-deps.sh), in the same layout under share/vtolkit/web
install(DIRECTORY web/src DESTINATION ${VTOLKIT_DATA_INSTALL_DIR}/web COMPONENT runtime)
install(FILES web/node_modules/three/build/three.module.min.js
  DESTINATION ${VTOLKIT_DATA_INSTALL_DIR}/web/node_modules/three/build COMPONENT runtime OPTIONAL)
install(FILES web/node_modules/three/LICENSE web/node_modules/three/package.json
  DESTINATION ${VTOLKIT_DATA_INSTALL_DIR}/web/node_modules/three COMPONENT runtime OPTIONAL)
install(DIRECTORY python/vtolkit DESTINATION ${VTOLKIT_DATA_INSTALL_DIR}/python COMPONENT runtime
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

if(VTOLKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VTOLKIT_BUILD_PYTHON AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
if(VTOLKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VTOLKIT_FUZZ)
  add_subdirectory(fuzz)
endif()
