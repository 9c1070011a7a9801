# Firmware example for QEMU mps2-an386 (Cortex-M4F), consuming the generated library the way a
# firmware project does: add_subdirectory(generated/c) + target_link_libraries(... ade_arm).
#   cmake -S tests/firmware -B build/fw -DCMAKE_TOOLCHAIN_FILE=tests/firmware/arm-none-eabi.cmake \
#         -DADE_SINGLE_PRECISION=ON -DCMAKE_BUILD_TYPE=MinSizeRel
#   cmake --build build/fw && qemu-system-arm -M mps2-an386 -nographic -semihosting \
#         -kernel build/fw/example_gravity.elf
cmake_minimum_required(VERSION 3.10)
project(ade_firmware_example C)

set(ADE_C_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../generated/c" CACHE PATH "the generated C library")
add_subdirectory(${ADE_C_DIR} ade_arm)

add_executable(example_gravity.elf example_gravity.c startup.c)
set_target_properties(example_gravity.elf PROPERTIES C_STANDARD 99)
target_link_libraries(example_gravity.elf PRIVATE ade_arm)
target_link_options(example_gravity.elf PRIVATE -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld -Wl,--gc-sections)
