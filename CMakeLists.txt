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
if(VTOLKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Header-only core: everything a flight computer needs.
add_library(vtolkit_core INTERFACE)
add_library(vtolkit::core ALIAS vtolkit_core)
target_include_directories(vtolkit_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vtolkit_core INTERFACE Eigen3::Eigen Boost::boost)
target_compile_features(vtolkit_core INTERFACE cxx_std_20)

# Compiled, non-real-time parts: scenario parsing, registry, runs, output.
file(GLOB VTOLKIT_SOURCES CONFIGURE_DEPENDS src/*/*.cpp)
add_library(vtolkit_app STATIC ${VTOLKIT_SOURCES})
target_include_directories(vtolkit_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vtolkit_app PUBLIC vtolkit_core yaml-cpp TBB::tbb PRIVATE vtolkit_warnings)
set_target_properties(vtolkit_app PROPERTIES POSITION_INDEPENDENT_CODE ON)

target_compile_definitions(vtolkit_app PUBLIC
  VTOLKIT_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}" VTOLKIT_PYTHON_DEFAULT="${VTOLKIT_PYTHON}")

add_executable(vtolkit apps/vtolkit/main.cpp apps/vtolkit/aero_command.cpp)
target_link_libraries(vtolkit PRIVATE vtolkit_app CLI11::CLI11 vtolkit_warnings)

install(DIRECTORY include/ DESTINATION include)
install(TARGETS vtolkit RUNTIME DESTINATION bin)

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
