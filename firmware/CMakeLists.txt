# The firmware build (docs/firmware.md): the float controllers for a Cortex-M4F and a bare-metal test
# image for QEMU's mps2-an386. A project of its own, not part of the host build graph:
#   cmake -S firmware -B build/firmware -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m4f.cmake
#   cmake --build build/firmware
# (or `make firmware`; `make firmware-report` measures both optimisation variants).
cmake_minimum_required(VERSION 3.25)
project(vtolkit_firmware C CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "firmware/: configure with -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m4f.cmake")
endif()

set(VTOLKIT_FW_OPT "-Os" CACHE STRING "optimisation of the firmware build: -Os (default) or -O2")
set_property(CACHE VTOLKIT_FW_OPT PROPERTY STRINGS -Os -O2)

# Eigen is header-only: the host's headers serve the cross build.
find_path(VTOLKIT_EIGEN_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
set(VTOLKIT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# The firmware configuration, shared by library and image:
#   EIGEN_NO_MALLOC       any heap use by Eigen is an error (fixed-size types never allocate)
#   EIGEN_DONT_VECTORIZE  no SIMD paths (Cortex-M4 has none Eigen knows)
#   EIGEN_NO_IO           no <iostream>/<sstream> (operator<< of matrices)
#   NDEBUG                no eigen_assert / assert (they would pull in fprintf)
add_library(vtolkit_fw_options INTERFACE)
target_compile_definitions(vtolkit_fw_options INTERFACE NDEBUG EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_NO_IO)
target_compile_options(vtolkit_fw_options INTERFACE ${VTOLKIT_FW_OPT} -g -fstack-usage -Wall -Wextra -Wdouble-promotion)
target_include_directories(vtolkit_fw_options SYSTEM INTERFACE ${VTOLKIT_EIGEN_DIR})
target_include_directories(vtolkit_fw_options INTERFACE ${VTOLKIT_ROOT}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_library(vtolkit_fw_controllers STATIC
  src/pvtol_plain.cpp src/pvtol_saturated.cpp src/pvtol_dynamic.cpp src/cascade6.cpp src/fw_stream.cpp src/float_to_int64.c)
target_link_libraries(vtolkit_fw_controllers PUBLIC vtolkit_fw_options)

set(VTOLKIT_FW_LD ${CMAKE_CURRENT_SOURCE_DIR}/target/mps2_an386.ld)
add_executable(fw_image target/startup.c target/main.cpp)
set_target_properties(fw_image PROPERTIES SUFFIX .elf LINK_DEPENDS ${VTOLKIT_FW_LD})
target_link_libraries(fw_image PRIVATE vtolkit_fw_controllers)
# semihosting I/O from newlib's librdimon; our own reset handler instead of its crt0
target_link_options(fw_image PRIVATE -T${VTOLKIT_FW_LD} --specs=rdimon.specs -nostartfiles
                    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/fw_image.map)
