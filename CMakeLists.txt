# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(velbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(VELBENCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(VELBENCH_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

# --- Dependencies (Debian bookworm packages, see scripts/setup.sh) ---------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode nvecserial)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# Project code: warnings on and fatal. Third-party headers are SYSTEM includes.
add_library(velbench_warnings INTERFACE)
target_compile_options(velbench_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
if(VELBENCH_SANITIZE)
  target_compile_options(velbench_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(velbench_warnings INTERFACE -fsanitize=address,undefined)
endif()

set(VELBENCH_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config" CACHE PATH "Default configuration directory")

add_subdirectory(src)
add_subdirectory(apps)
# cmake --install, the exported CMake package and the Debian package (docs/deployment.md).
include(cmake/VelbenchInstall.cmake)

enable_testing()
add_subdirectory(tests)
if(VELBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
