cmake_minimum_required(VERSION 3.20)
project(obsctl VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OBSCTL_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(OBSCTL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OBSCTL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(OBSCTL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(OBSCTL_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "OBSCTL_FUZZ needs clang's libFuzzer: configure with CC=clang-14 CXX=clang++-14")
endif()

# Our own code builds warning-free; third-party headers are included as SYSTEM so
# their warnings do not hide ours.
add_library(obsctl_warnings INTERFACE)
target_compile_options(obsctl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

# Every program (obsctl, the tests, the benchmarks) links obsctl_program; in the sanitizer
# build it carries LeakSanitizer's suppressions for the libraries' own leaks.
add_library(obsctl_program INTERFACE)

if(OBSCTL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC's manual: sanitizers raise the rate of false -Wmaybe-uninitialized warnings (here
  # inside libstdc++'s <regex>); the ordinary build keeps the warning. Clang has no such
  # warning (and would warn about the option).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(obsctl_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
  target_sources(obsctl_program INTERFACE ${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.cpp)
endif()

include(cmake/Dependencies.cmake)

add_subdirectory(common)
add_subdirectory(host)
add_subdirectory(firmware)

if(OBSCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OBSCTL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
