# SPDX-License-Identifier: Apache-2.0
# A user's own HIL test built against an installed velbench (docs/deployment.md "The CMake
# package"): nothing here refers to the velbench source or build tree.
#   cmake -S tests/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<velbench prefix>
#   cmake --build /tmp/consumer && ctest --test-dir /tmp/consumer
cmake_minimum_required(VERSION 3.25)
project(velbench_consumer LANGUAGES CXX)

find_package(velbench 0.1 REQUIRED)

add_executable(two_wheel_tracking_test two_wheel_tracking_test.cpp)
target_compile_features(two_wheel_tracking_test PRIVATE cxx_std_20)
target_compile_options(two_wheel_tracking_test PRIVATE -Wall -Wextra -Werror)
target_link_libraries(two_wheel_tracking_test PRIVATE velbench::loop velbench::scenario)

enable_testing()
# The installed configuration tree, not the source tree's (the program is outside the prefix).
add_test(NAME two_wheel_tracking COMMAND two_wheel_tracking_test "${velbench_CONFIG_DIR}")
set_tests_properties(two_wheel_tracking PROPERTIES ENVIRONMENT "VELBENCH_CONFIG_DIR=${velbench_CONFIG_DIR}")
