# GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/CMakeLists.txt.j2).
# Generator: derive 0.1.0 / codegen c-2
# Model data sha256: 0c79811e5a4b12e0b03d423544722acb5afb3301eabcb04d5040612181c30314
#
# ADE arm C99 library. In a firmware project:
#   add_subdirectory(path/to/generated/c ade_arm)
#   target_link_libraries(my_firmware PRIVATE ade_arm)
# Options: -DADE_SINGLE_PRECISION=ON builds (and exports) the float variant.
cmake_minimum_required(VERSION 3.10)
project(ade_arm LANGUAGES C)

option(ADE_SINGLE_PRECISION "ade_real is float instead of double" OFF)

add_library(ade_arm STATIC ade_arm.c ade_arm.h)
target_include_directories(ade_arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(ade_arm PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(ADE_SINGLE_PRECISION)
  target_compile_definitions(ade_arm PUBLIC ADE_SINGLE_PRECISION)
endif()
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ade_arm PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow)
endif()
# libm by name, not find_library: a found path can be a libm of another float ABI when cross-compiling
if(NOT MSVC)
  target_link_libraries(ade_arm PUBLIC m)
endif()
