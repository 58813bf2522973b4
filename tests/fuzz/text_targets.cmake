# SPDX-License-Identifier: Apache-2.0
# Fuzz targets: text inputs (tests/fuzz/CMakeLists.txt has velbench_fuzz_target).
velbench_fuzz_target(drive_cycle LIBS velbench_io)
