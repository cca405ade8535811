cmake_minimum_required(VERSION 3.25)
project(shbake VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Bake HDR environment maps into spherical-harmonics assets")

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings are errors in the presets that say so, and in every build first configured with
# CI=true (CI's release stage, the README's test command, uses the release preset).
if("$ENV{CI}" STREQUAL "true")
  set(shbake_werror_default ON)
else()
  set(shbake_werror_default OFF)
endif()
option(SHBAKE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ${shbake_werror_default})
option(SHBAKE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SHBAKE_BUILD_BENCH "Build the benchmarks (run by hand)" ON)
option(SHBAKE_BUILD_FUZZ "Build the libFuzzer targets (Clang; the fuzz preset)" OFF)
option(SHBAKE_CLI_UNITY "Compile the subcommands and the test files in unity batches (src/CMakeLists.txt, tests/CMakeLists.txt)" OFF)
set(SHBAKE_FUZZ_SECONDS 30 CACHE STRING "How long each fuzz target runs as a ctest test")
set(SHBAKE_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined or thread")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(shbake_warnings)
include(shbake_sanitizers)

find_package(Threads REQUIRED)
# Debian 12's OpenImageIO CMake package points at an OpenCV include directory that is only
# present with libopencv-dev, and Imath's names the uninstalled Python bindings; the
# pkg-config files of the same packages are correct, so the image libraries come from there.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# libshbake-oiio.so goes here; every executable of the build finds it through its run path.
set(SHBAKE_MODULE_DIR "${CMAKE_BINARY_DIR}/lib")
list(APPEND CMAKE_BUILD_RPATH "${SHBAKE_MODULE_DIR}")

add_subdirectory(src)
include(shbake_install)

if(SHBAKE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHBAKE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SHBAKE_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
