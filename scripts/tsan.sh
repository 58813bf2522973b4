#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The ThreadSanitizer stage (issue 17 item 3): configures the `tsan` preset if needed (clang-14,
# -fsanitize=thread, build/tsan), builds only what the `tsan` label needs (velbench_tsan_tests,
# tests/tsan_tests.cmake; log in build/tsan-build.log, printed on failure), runs
# `ctest --preset tsan -j1` (a failed test once more) and fails on any report, also one in a
# child process (velbenchd started by the HIL tests writes its reports to
# build/tsan/tsan-reports/). Needs the release build's velbench (VELBENCH_TEST_CLI: ecu-sim and
# `velbench bench` in the process tests). Prints its wall time.
#   scripts/tsan.sh            # from anywhere; extra arguments go to ctest (e.g. -R tsan.RtLoop)
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
mkdir -p build
if [[ ! -f build/tsan/build.ninja ]]; then
  cmake --preset tsan >build/tsan-configure.log 2>&1 || { cat build/tsan-configure.log; exit 1; }
fi
cmake --build --preset tsan --target velbench_tsan_tests >build/tsan-build.log 2>&1 ||
  { cat build/tsan-build.log; exit 1; }
echo "== tsan build: $((SECONDS - start)) s"

reports=$PWD/build/tsan/tsan-reports
rm -rf "$reports"
mkdir -p "$reports"
options="halt_on_error=1:second_deadlock_stack=1:history_size=4:log_path=$reports/report"
# Only reports inside uninstrumented third-party libraries are suppressed (each line says why).
[[ -f tests/tsan.supp ]] && options+=":suppressions=$PWD/tests/tsan.supp"
status=0
# One test at a time, and a failed test once more: TSan slows the code 5-15x and some tests
# assert wall-clock behaviour (UDP frames in time, a watchdog); a retry passes those, while any
# race report, in any attempt, fails the stage through its report file below.
TSAN_OPTIONS=$options ctest --preset tsan -j1 --repeat until-pass:2 "$@" || status=$?
if compgen -G "$reports/report*" >/dev/null; then
  cat "$reports"/report*
  echo "tsan: $(grep -l 'WARNING: ThreadSanitizer' "$reports"/report* | wc -l) report file(s) in $reports" >&2
  status=1
fi
echo "== tsan stage (build + tests): $((SECONDS - start)) s"
exit "$status"
