# GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/CMakeLists.txt.j2).
# Generator: derive 0.1.0 / codegen c-4
# Model data sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
#
# ADE arm C99 library (static). In a firmware project, either
#   add_subdirectory(path/to/generated/c ade_arm)
#   target_link_libraries(my_firmware PRIVATE ade_arm::ade_arm)
# or install it and find it (docs/install.md):
#   cmake -S generated/c -B build && cmake --build build && cmake --install build --prefix PREFIX
#   find_package(ade_arm REQUIRED)                  # with CMAKE_PREFIX_PATH=PREFIX
#   target_link_libraries(my_app PRIVATE ade_arm::ade_arm)
# or through pkg-config: cc app.c $(pkg-config --cflags --libs ade_arm), PKG_CONFIG_PATH=PREFIX/lib/pkgconfig.
# Options: -DADE_SINGLE_PRECISION=ON builds (and exports) the float variant; -DADE_ARM_INSTALL=OFF
# leaves out the install rules (default: on when this is the top-level project).
cmake_minimum_required(VERSION 3.11)
project(ade_arm VERSION 0.1.0 LANGUAGES C)

option(ADE_SINGLE_PRECISION "ade_real is float instead of double" OFF)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(ADE_ARM_TOP_LEVEL ON)
else()
  set(ADE_ARM_TOP_LEVEL OFF)
endif()
option(ADE_ARM_INSTALL "install the library, its CMake package and ade_arm.pc" ${ADE_ARM_TOP_LEVEL})

include(GNUInstallDirs)

add_library(ade_arm STATIC ade_arm.c ade_sensors.c ade_dynamics.c ade_traj.c ade_ctrl.c ade_arm.h)
add_library(ade_arm::ade_arm ALIAS ade_arm)
target_include_directories(ade_arm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(ade_arm PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      PUBLIC_HEADER ade_arm.h)
if(ADE_SINGLE_PRECISION)
  target_compile_definitions(ade_arm PUBLIC ADE_SINGLE_PRECISION)
  set(ADE_ARM_PC_CFLAGS "-DADE_SINGLE_PRECISION")
else()
  set(ADE_ARM_PC_CFLAGS "")
endif()
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ade_arm PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow)
endif()
# libm by name, not find_library: a found path can be a libm of another float ABI when cross-compiling
if(NOT MSVC)
  target_link_libraries(ade_arm PUBLIC m)
  set(ADE_ARM_PC_LIBM "-lm")
else()
  set(ADE_ARM_PC_LIBM "")
endif()

if(ADE_ARM_INSTALL)
  include(CMakePackageConfigHelpers)
  set(ADE_ARM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ade_arm)
  install(TARGETS ade_arm EXPORT ade_armTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT ade_armTargets NAMESPACE ade_arm:: DESTINATION ${ADE_ARM_CMAKE_DIR})
  configure_package_config_file(ade_armConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ade_armConfig.cmake
                                INSTALL_DESTINATION ${ADE_ARM_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ade_armConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ade_armConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ade_armConfigVersion.cmake
          DESTINATION ${ADE_ARM_CMAKE_DIR})
  # ade_arm.pc finds its prefix from its own place (${pcfiledir}), so that `cmake --install --prefix`
  # and a moved install tree stay right: the way up from LIBDIR/pkgconfig to the prefix
  file(RELATIVE_PATH ADE_ARM_PC_UP "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" ADE_ARM_PC_UP "${ADE_ARM_PC_UP}")
  configure_file(ade_arm.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ade_arm.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ade_arm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
