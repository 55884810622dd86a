# Cross toolchain for an ARM Cortex-M4F (single-precision FPU fpv4-sp-d16, hard-float ABI), bare
# metal, with Debian's gcc-arm-none-eabi + newlib (scripts/install-deps.sh). Used by the firmware
# project (firmware/CMakeLists.txt, docs/firmware.md):
#   cmake -S firmware -B build/firmware -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m4f.cmake
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(VTOLKIT_ARM_GCC arm-none-eabi-gcc)
if(NOT VTOLKIT_ARM_GCC)
  message(FATAL_ERROR "arm-none-eabi-gcc not found: run scripts/install-deps.sh (gcc-arm-none-eabi)")
endif()
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")

# A bare-metal compiler cannot link a test program without a linker script: check a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(VTOLKIT_CORTEX_M4F_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${VTOLKIT_CORTEX_M4F_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${VTOLKIT_CORTEX_M4F_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${VTOLKIT_CORTEX_M4F_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${VTOLKIT_CORTEX_M4F_FLAGS} -Wl,--gc-sections")
# -Os is the default firmware build; -O2 is the other measured variant (VTOLKIT_FW_OPT).
set(CMAKE_C_FLAGS_RELEASE_INIT "")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
