# The host half of the firmware checks (docs/firmware.md): the same controller sources compiled by the
# host compiler (float), plus the plant integration; independent of the main vtolkit build.
cmake_minimum_required(VERSION 3.25)
project(vtolkit_firmware_host CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
set(FW ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_executable(fw_host fw_host.cpp ${FW}/src/pvtol_plain.cpp ${FW}/src/pvtol_saturated.cpp
               ${FW}/src/pvtol_dynamic.cpp ${FW}/src/cascade6.cpp ${FW}/src/fw_stream.cpp)
target_include_directories(fw_host PRIVATE ${FW}/../include ${FW}/src)
target_link_libraries(fw_host PRIVATE Eigen3::Eigen)
# -O2 without -march: SSE2 scalar float, no FMA contraction (x86-64 baseline); glibc's libm
target_compile_options(fw_host PRIVATE -O2 -Wall -Wextra)
target_compile_definitions(fw_host PRIVATE NDEBUG)
