find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and property tests of the header-only core and the compiled parts.
file(GLOB VTOLKIT_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp regression/*.cpp)
add_executable(vtolkit_tests ${VTOLKIT_UNIT_TESTS})
target_link_libraries(vtolkit_tests PRIVATE vtolkit_app GTest::gtest_main vtolkit_warnings)
target_compile_definitions(vtolkit_tests PRIVATE
  VTOLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(vtolkit_tests DISCOVERY_TIMEOUT 60)

# Command-line tests: the real binary, its exit codes, messages and files.
add_test(NAME cli_tests
  COMMAND ${VTOLKIT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_tests PROPERTIES ENVIRONMENT "VTOLKIT_BIN=$<TARGET_FILE:vtolkit>")

# Firmware: the float controllers built for a Cortex-M4F, run under QEMU (mps2-an386), checked
# against the host build and flown processor-in-the-loop (firmware/fwcheck.py, docs/firmware.md).
# Its own CMake projects and build dirs (build/firmware, build/firmware-host); skipped (exit 77)
# only when the cross toolchain or QEMU is absent.
add_test(NAME firmware_tests
  COMMAND ${VTOLKIT_PYTHON} ${PROJECT_SOURCE_DIR}/firmware/fwcheck.py test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(firmware_tests PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK vtolkit_firmware)
