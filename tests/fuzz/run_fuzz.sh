#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One bounded fuzzing run of a target (the fuzz_short tests and tests/fuzz/campaign.sh):
#   run_fuzz.sh FUZZER NAME WORKDIR SECONDS [libFuzzer options...]
# Fuzzes with the seed corpus tests/fuzz/corpus/NAME (read only) and WORKDIR/NAME/corpus (new
# inputs), the dictionary tests/fuzz/dict/NAME.dict if there is one; a crash is written to
# WORKDIR/NAME/crash-* and the script fails. The last lines of the log are libFuzzer's final
# statistics (executions, coverage).
set -euo pipefail
fuzzer=$1 name=$2 work=$3 seconds=$4
shift 4
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work/$name/corpus"
args=(-max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048
      -artifact_prefix="$work/$name/" "$@")
[[ -f $here/dict/$name.dict ]] && args+=(-dict="$here/dict/$name.dict")
log=$work/$name/fuzz.log
if ! "$fuzzer" "${args[@]}" "$work/$name/corpus" "$here/corpus/$name" >"$log" 2>&1; then
  tail -n 60 "$log"
  echo "run_fuzz: $name failed; the input is in $work/$name/ (add it to tests/fuzz/corpus/$name/)" >&2
  exit 1
fi
grep -E "DONE|stat::number_of_executed_units|stat::peak_rss_mb" "$log" || tail -n 3 "$log"
