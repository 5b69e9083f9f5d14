# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(adom VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3 crashed inside Debian's Simbody in our measurements; -O2 is the measured-safe level.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(ADOM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ADOM_SANITIZE)
  # Undefined behaviour aborts, so a test that triggers it fails instead of printing and passing.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer (clang only): everything is instrumented; scripts/fuzz builds and runs the target.
option(ADOM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(ADOM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(fcl REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian builds it as a shared library (its README.Debian)

# The revision, when configured from a git checkout (empty otherwise), for --version.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ADOM_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
configure_file(src/version/version.h.in ${PROJECT_BINARY_DIR}/generated/adom/version.h @ONLY)

add_subdirectory(proto)
add_subdirectory(src)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(examples)

if(ADOM_FUZZ)
  add_subdirectory(test/fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()

option(ADOM_BENCH "Build the benchmarks in bench/" ON)
if(ADOM_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
