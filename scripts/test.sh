#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite: setup + release build, the format check, clang-tidy on every translation
# unit (zero warnings), every ctest test, then the unit tests again built with AddressSanitizer and
# UndefinedBehaviorSanitizer. Stages print their wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS=0
scripts/setup.sh
echo "== setup and release build: ${SECONDS} s"

echo "== format (clang-format-14, SPDX lines)"
scripts/format.sh --check

echo "== clang-tidy (every translation unit)"
start=$SECONDS
scripts/tidy.sh
echo "== clang-tidy: $((SECONDS - start)) s"

echo "== release build: all tests"
ctest --preset release -j2

echo "== ASan + UBSan build: unit tests"
if [[ ! -f build/asan/build.ninja ]]; then
  cmake --preset asan >build/asan-configure.log 2>&1 || { cat build/asan-configure.log; exit 1; }
fi
cmake --build --preset asan --target velbench_unit_tests >build/asan-build.log 2>&1 || { cat build/asan-build.log; exit 1; }
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan -j2
echo "== whole suite: ${SECONDS} s"
