# irbnav: navigation core for a handheld IMU + image-recognition-positioning rig.
# This file holds options and the layer order only; every target lives in its layer's folder.
cmake_minimum_required(VERSION 3.25)
project(irbnav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# gnu++20 would predefine the macros `linux` and `unix` (docs/conventions.md): use strict ISO C++.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(IRBNAV_BARE_METAL ON)
else()
  set(IRBNAV_BARE_METAL OFF)
endif()

option(IRBNAV_BUILD_TESTS "Build the CppUTest suites (host and aarch64 presets)" ON)
option(IRBNAV_BUILD_TOOLS "Build the irbnav command line" ON)
option(IRBNAV_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(IRBNAV_HEAP_GUARD "Tests: EIGEN_RUNTIME_NO_MALLOC and a malloc interposer that counts heap use" OFF)
option(IRBNAV_EIGEN_ASSERT_HOOK "Route eigen_assert to irbnav::core::eigenAssertFailed (tests)" OFF)
option(IRBNAV_CHECK_SOURCES "Register the layering and naming checks with ctest (host-debug)" OFF)
option(IRBNAV_FUZZ "Build and register the libFuzzer targets only (host-fuzz preset, clang)" OFF)

if(IRBNAV_FUZZ)
  set(IRBNAV_BUILD_TESTS OFF)
  set(IRBNAV_BUILD_TOOLS OFF)
  set(IRBNAV_BUILD_BENCH OFF)
endif()

if(IRBNAV_BARE_METAL)
  # The firmware build has no host libraries, no CppUTest and no command line.
  set(IRBNAV_BUILD_TESTS OFF)
  set(IRBNAV_BUILD_TOOLS OFF)
  set(IRBNAV_BUILD_BENCH OFF)
  enable_language(ASM)
  set(IRBNAV_M4_CORE_OPTIMIZE "-O2" CACHE STRING
      "The navigation core's optimisation on the firmware (the rest of the image is built for size)")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IrbnavFlags)
include(IrbnavDeps)

if(IRBNAV_BUILD_TESTS OR IRBNAV_BARE_METAL OR IRBNAV_FUZZ)
  enable_testing()
endif()

add_subdirectory(hal)
add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(platform)
if(IRBNAV_BUILD_TOOLS)
  add_subdirectory(tools)
elseif(IRBNAV_FUZZ)
  # The text readers' fuzz target needs the tools' readers (tools/nav), not the command line.
  add_subdirectory(tools/gx3_emulator)
  add_subdirectory(tools/nav)
endif()
if(IRBNAV_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(IRBNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(IRBNAV_FUZZ)
  add_subdirectory(test/fuzz)
endif()
