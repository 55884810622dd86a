find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and property tests of the header-only core and the compiled parts.
file(GLOB VTOLKIT_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp regression/*.cpp)
add_executable(vtolkit_tests ${VTOLKIT_UNIT_TESTS})
target_link_libraries(vtolkit_tests PRIVATE vtolkit_app GTest::gtest_main vtolkit_warnings)
target_compile_definitions(vtolkit_tests PRIVATE
  VTOLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(vtolkit_tests DISCOVERY_TIMEOUT 60)

# The public headers alone: a translation unit that sees only include/ (vtolkit::core), e.g. the
# AutoDiffScalar support vtolkit/math/autodiff.hpp.
add_executable(vtolkit_public_header_tests public_headers/autodiff_header_test.cpp)
target_link_libraries(vtolkit_public_header_tests PRIVATE vtolkit::core GTest::gtest_main vtolkit_warnings)
gtest_discover_tests(vtolkit_public_header_tests DISCOVERY_TIMEOUT 60)

# Command-line tests: the real binary, its exit codes, messages and files.
add_test(NAME cli_tests
  COMMAND ${VTOLKIT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# VTOLKIT_MPI: test_campaign_mpi.py runs mpirun (skipped without MPI). VTOLKIT_SANITIZE: it is
# skipped in the sanitizer build: LeakSanitizer reports leaks inside Open MPI 4.1.4 itself (a
# program that only calls MPI_Init_thread and MPI_Finalize reports ~20 KB of them under mpirun).
# The non-MPI tests of that build run the same binary without mpirun, which never calls MPI_Init.
set_tests_properties(cli_tests PROPERTIES ENVIRONMENT
  "VTOLKIT_BIN=$<TARGET_FILE:vtolkit>;VTOLKIT_MPI=${VTOLKIT_MPI};VTOLKIT_SANITIZE=${VTOLKIT_SANITIZE}")

# The page of `vtolkit report` in headless Chromium (chromedriver, python3-selenium), network
# disabled (tests/report, docs/report.md). Not in the sanitizer build: it tests the page, not C++.
if(NOT VTOLKIT_SANITIZE)
  add_test(NAME report_page_tests
    COMMAND ${VTOLKIT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/report
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_page_tests PROPERTIES TIMEOUT 240 ENVIRONMENT "VTOLKIT_BIN=$<TARGET_FILE:vtolkit>")
endif()

# The installed package: install into a temporary prefix, build tests/package/consumer against it
# with find_package(vtolkit), and run the installed CLI with the source tree out of reach.
add_test(NAME package_tests
  COMMAND ${VTOLKIT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/package
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(package_tests PROPERTIES TIMEOUT 300 ENVIRONMENT
  "VTOLKIT_BIN=$<TARGET_FILE:vtolkit>;VTOLKIT_BUILD_DIR=${PROJECT_BINARY_DIR};VTOLKIT_CMAKE=${CMAKE_COMMAND};VTOLKIT_GENERATOR=${CMAKE_GENERATOR};VTOLKIT_CXX=${CMAKE_CXX_COMPILER};PYTHONDONTWRITEBYTECODE=1")
# Firmware: the float controllers built for a Cortex-M4F, run under QEMU (mps2-an386), checked
# against the host build and flown processor-in-the-loop (firmware/fwcheck.py, docs/firmware.md).
# Its own CMake projects and build dirs (build/firmware, build/firmware-host); skipped (exit 77)
# only when the cross toolchain or QEMU is absent.
add_test(NAME firmware_tests
  COMMAND ${VTOLKIT_PYTHON} ${PROJECT_SOURCE_DIR}/firmware/fwcheck.py test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(firmware_tests PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK vtolkit_firmware)
# The firmware API's input checks (SampledController / SampledCascade6::update): a small
# executable of its own, so it builds in seconds (header-only core, no app library).
add_executable(vtolkit_firmware_tests firmware/firmware_input_test.cpp)
target_link_libraries(vtolkit_firmware_tests PRIVATE vtolkit_core GTest::gtest_main vtolkit_warnings)
gtest_discover_tests(vtolkit_firmware_tests DISCOVERY_TIMEOUT 60)

# Fuzzing (fuzz/run.sh), in the sanitizer build only (VTOLKIT_FUZZ: clang++, whose harnesses are
# built there with the rest): replays every kept regression input and fuzzes each of the four
# parsers for 6 s.
if(VTOLKIT_FUZZ)
  add_test(NAME fuzz_short
    COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run.sh 6 ${CMAKE_BINARY_DIR}/fuzz
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_short PROPERTIES TIMEOUT 600)
endif()

# The docs site (scripts/build_docs.py, `make docs`): Doxygen XML of include/vtolkit/ (no graphs),
# Sphinx + breathe + MyST + autodoc, warnings are errors (about 50 s of CPU). The notebooks
# (notebooks/*.ipynb, committed without outputs) are executed by nbconvert into the build tree, so
# they run against this build. Not in the sanitizer configuration (no C++ of its own to check;
# the module is not built there).
if(NOT VTOLKIT_SANITIZE)
  add_test(NAME docs_site
    COMMAND ${VTOLKIT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/build_docs.py --out ${CMAKE_BINARY_DIR}/docs
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_site PROPERTIES TIMEOUT 600)
  if(VTOLKIT_BUILD_PYTHON)
    add_test(NAME notebooks
      COMMAND ${VTOLKIT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/run_notebooks.py --out ${CMAKE_BINARY_DIR}/notebooks
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(notebooks PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VTOLKIT_BIN=$<TARGET_FILE:vtolkit>;MPLBACKEND=Agg")
  endif()
endif()
