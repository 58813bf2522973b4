#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The fuzzing campaign of docs/RELIABILITY.md: every fuzz target of the `fuzz` preset for MINUTES
# of wall time each, JOBS at a time (default 2, at nice 19), then one table row per target:
# executions, executions per second, coverage (libFuzzer's cov: edges and ft: features), corpus
# entries (seeds + new), crashes.
#   cmake --preset fuzz && cmake --build --preset fuzz --target velbench_fuzz_targets
#   tests/fuzz/campaign.sh 10 2 [TARGET...]     # work dir build/fuzz-campaign, table campaign.md
#   tests/fuzz/campaign.sh 0                    # only the table, from the last runs' logs
# A crash stops only its target; its input is in build/fuzz-campaign/TARGET/crash-*.
# VELBENCH_CAMPAIGN_NICE (default 19) is the fuzzers' nice level.
set -uo pipefail
cd "$(dirname "$0")/../.."
minutes=${1:?usage: campaign.sh MINUTES [JOBS] [TARGET...]}
jobs=${2:-2}
shift $(($# >= 2 ? 2 : 1))
work=${VELBENCH_CAMPAIGN_DIR:-build/fuzz-campaign}
bin=${VELBENCH_CAMPAIGN_BIN:-build/fuzz/tests/fuzz}  # a copy keeps a rebuild from replacing them mid-run
if (($#)); then targets=("$@"); else
  mapfile -t targets < <(find "$bin" -maxdepth 1 -name 'fuzz_*' -type f -executable -printf '%f\n' | sed 's/^fuzz_//' | sort)
fi
((${#targets[@]})) || { echo "campaign: no fuzz targets in $bin (build the fuzz preset)" >&2; exit 1; }
mkdir -p "$work"
if ((minutes > 0)); then
  echo "campaign: ${#targets[@]} targets x $minutes min, $jobs at a time: about $(((${#targets[@]} + jobs - 1) / jobs * minutes)) min"
  printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} sh -c \
    'nice -n "$3" tests/fuzz/run_fuzz.sh "$0/fuzz_{}" {} "$1" "$2" >/dev/null 2>&1; echo "campaign: {} done (exit $?)"' \
    "$bin" "$work" $((minutes * 60)) "${VELBENCH_CAMPAIGN_NICE:-19}"
fi

stat() { grep -m1 "$1" "$2" 2>/dev/null | awk '{print $2}'; }
{
  echo "| target | minutes | executions | exec/s | edges (cov) | features (ft) | corpus (seeds + new) | crashes |"
  echo "|---|---|---|---|---|---|---|---|"
  for t in "${targets[@]}"; do
    log=$work/$t/fuzz.log
    execs=$(stat stat::number_of_executed_units: "$log")
    rate=$(stat stat::average_exec_per_sec: "$log")
    done_line=$(grep -E "DONE|INITED" "$log" 2>/dev/null | tail -n1)
    cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$done_line")
    ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$done_line")
    seeds=$(find "tests/fuzz/corpus/$t" -type f 2>/dev/null | wc -l)
    new=$(find "$work/$t/corpus" -type f 2>/dev/null | wc -l)
    crashes=$(find "$work/$t" -maxdepth 1 \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
    echo "| $t | $minutes | ${execs:-?} | ${rate:-?} | ${cov:-?} | ${ft:-?} | $seeds + $new | $crashes |"
  done
} | tee "$work/campaign.md"
