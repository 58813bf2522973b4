# SPDX-License-Identifier: Apache-2.0
# Fuzz targets: binary inputs (tests/fuzz/CMakeLists.txt has velbench_fuzz_target).

# A cannelloni datagram at the UDP CAN port (the codec is internal to velbench_can: src/can).
velbench_fuzz_target(cannelloni LIBS velbench_can)
target_include_directories(fuzz_cannelloni PRIVATE ${PROJECT_SOURCE_DIR}/src/can)
# A datagram of the drive process image, as command and as status.
velbench_fuzz_target(process_image LIBS velbench_drive)
# An operator command on VELBENCH_COMMAND (the LCM payload), a START prepared for real.
velbench_fuzz_target(lcm_command LIBS velbench_daemon)

# The seed corpora above, written with the program's encoders (run by hand, output committed):
#   fuzz_binary_seeds tests/fuzz/corpus
add_executable(fuzz_binary_seeds EXCLUDE_FROM_ALL binary_seeds.cpp)
target_include_directories(fuzz_binary_seeds PRIVATE ${PROJECT_SOURCE_DIR}/src/can)
target_link_libraries(fuzz_binary_seeds PRIVATE velbench_can velbench_drive velbench_lcmtypes velbench_warnings)
