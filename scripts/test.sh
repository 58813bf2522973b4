#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite: setup + release build, the format check, clang-tidy on the product code
# (src/, apps/; zero warnings), every ctest test (with the fuzz corpus replays), then the `fuzz` build
# (clang-14, libFuzzer, AddressSanitizer, UndefinedBehaviorSanitizer): the unit tests, the corpus
# replays and a short bounded fuzzing run of every target, and the `tsan` build's tests of the
# threaded code (scripts/tsan.sh). Stages print their wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS=0
scripts/setup.sh
echo "== setup and release build: ${SECONDS} s"

echo "== format (clang-format-14, SPDX lines)"
scripts/format.sh --check

# clang-tidy on the product code (src/, apps/) in CI: the whole tree (tests/, bench/ too) took 23 of
# the 45 minutes; run `scripts/tidy.sh` (every folder) or `scripts/tidy.sh FILE...` before a
# commit that touches tests or benchmarks.
echo "== clang-tidy (src/, apps/)"
start=$SECONDS
TIDY_DIRS="src apps" scripts/tidy.sh
echo "== clang-tidy: $((SECONDS - start)) s"

echo "== release build: all tests"
ctest --preset release -j2

echo "== fuzz build (clang-14, libFuzzer, ASan, UBSan): unit tests, corpus replays, short fuzzing"
start=$SECONDS
if [[ ! -f build/fuzz/build.ninja ]]; then
  cmake --preset fuzz >build/fuzz-configure.log 2>&1 || { cat build/fuzz-configure.log; exit 1; }
fi
cmake --build --preset fuzz --target velbench_unit_tests velbench_fuzz_targets >build/fuzz-build.log 2>&1 ||
  { cat build/fuzz-build.log; exit 1; }
echo "== fuzz build: $((SECONDS - start)) s"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset fuzz -j2
start=$SECONDS
ctest --test-dir build/fuzz -L fuzz_short -j2 --output-on-failure
echo "== short fuzzing: $((SECONDS - start)) s"

echo "== ThreadSanitizer build: the threaded code's tests"
scripts/tsan.sh
echo "== whole suite: ${SECONDS} s"
