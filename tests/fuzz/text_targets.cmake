# SPDX-License-Identifier: Apache-2.0
# Fuzz targets: text inputs (tests/fuzz/CMakeLists.txt has velbench_fuzz_target).
velbench_fuzz_target(drive_cycle LIBS velbench_io)
velbench_fuzz_target(maneuver_csv LIBS velbench_io)
velbench_fuzz_target(dbc LIBS velbench_io)
velbench_fuzz_target(candump_log LIBS velbench_io)
velbench_fuzz_target(narx_model LIBS velbench_narx)
velbench_fuzz_target(narx_data LIBS velbench_narx)
velbench_fuzz_target(plant_log LIBS velbench_fit)
velbench_fuzz_target(battery_log LIBS velbench_fit)
velbench_fuzz_target(coastdown_log LIBS velbench_fit)
