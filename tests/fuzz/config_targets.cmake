# SPDX-License-Identifier: Apache-2.0
# Fuzz targets: config inputs (tests/fuzz/CMakeLists.txt has velbench_fuzz_target).
velbench_fuzz_target(bench_config LIBS velbench_loop)
velbench_fuzz_target(vehicle_config LIBS velbench_vehicle)
velbench_fuzz_target(daemon_config LIBS velbench_daemon)
velbench_fuzz_target(url LIBS velbench_can velbench_drive)
velbench_fuzz_target(sweep_spec LIBS velbench_sweep)
