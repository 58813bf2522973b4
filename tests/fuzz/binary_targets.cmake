# SPDX-License-Identifier: Apache-2.0
# Fuzz targets: binary inputs (tests/fuzz/CMakeLists.txt has velbench_fuzz_target).
