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
set_tests_properties(cli_tests PROPERTIES ENVIRONMENT "VTOLKIT_BIN=$<TARGET_FILE:vtolkit>")
