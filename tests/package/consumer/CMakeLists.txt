# A project that uses an installed vtolkit through find_package, as a downstream user would
# (tests/package/test_installed_package.py configures, builds and runs it against an install).
cmake_minimum_required(VERSION 3.22)
project(vtolkit_consumer LANGUAGES CXX)

find_package(vtolkit 0.1 CONFIG REQUIRED COMPONENTS core)

add_executable(vtolkit_consumer main.cpp)
target_link_libraries(vtolkit_consumer PRIVATE vtolkit::core)
