#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Issue 15 (one closed-loop step behind BenchHardware): the speed of two builds side by side, in
# one session, alternating them (A B B A A B ...: drift and warm-up fall on both alike), and the
# medians of the rounds compared. Usage, from anywhere:
#
#   bench/compare_before_after.sh OLD_BUILD NEW_BUILD [ROUNDS=5]
#   e.g. bench/compare_before_after.sh /work/base-wt/build/release build/release
#
# A build folder needs velbench, velbenchd, bench/velbench_two_wheel_bench and
# bench/velbench_replay_bench. Per build and round:
#   two-wheel step   velbench_two_wheel_bench --benchmark_filter=^BM_TwoWheelStep, median of 5
#                    repetitions (ns per 100 us period of the axle with LQI*)
#   replay 18 M      velbench_replay_bench BM_VelReplayWltc3bLevel2: WLTC 3b, level 2, 10 kHz,
#                    18,000,000 bench steps, the whole job (s) and its bench loop (ns/step); without
#                    the binary `velbench replay --bench vel --level 2 --cycle wltc_class3b --json`
#                    wall_s
#   daemon           velbenchd --clock sim in lockstep on a log:FILE?fast bus, the configuration of
#                    the HIL test (tests/integration/golden_summaries_test.py), the input the HIL
#                    golden's ecu-sim log (tests/golden/hil/) played DAEMON_REPEAT times (default
#                    10: 600 s, 6 M steps), stopped by --duration just before its end: compute_us.p99
#                    (1 us histogram bins) and the process's wall time per step (start-up included),
#                    DAEMON_RUNS (3) runs per round; then once per build under callgrind (CALLGRIND=0:
#                    not) the instructions per step of its loop thread on 60 s of that input
# The table: per metric the medians, the change and the verdict (|change| <= 5 %), the change of the
# minima (a second estimate: noise only ever adds time) and each side's spread over its samples,
# (max - min) / median: a verdict on a metric whose spread is larger than its margin deserves a
# rerun. Run it with OLD = NEW to see the noise (docs/PERFORMANCE.md, issue 15). Exit 1 if a
# metric got slower by more than 5 %.
#
# It takes /tmp/velbench-build.lock itself (waits for a running build; set VELBENCH_LOCK_HELD=1 if
# the caller already holds it). PIN_CPU=N runs every measured process under `taskset -c N`.
set -euo pipefail
if [ $# -lt 2 ] || [ ! -d "$1" ] || [ ! -d "$2" ]; then
  sed -n '3,/^set /{/^#/p}' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
if [ "${VELBENCH_LOCK_HELD:-0}" != 1 ]; then
  exec env VELBENCH_LOCK_HELD=1 flock /tmp/velbench-build.lock "$0" "$@"
fi
HERE=$(cd "$(dirname "$0")/.." && pwd)
OLD=$(cd "$1" && pwd); NEW=$(cd "$2" && pwd); ROUNDS=${3:-5}
REPEAT=${DAEMON_REPEAT:-10}; DAEMON_RUNS=${DAEMON_RUNS:-3}
PIN=(); [ -n "${PIN_CPU:-}" ] && PIN=(taskset -c "$PIN_CPU")
LOG_GZ=$HERE/tests/golden/hil/ecu_sim_wltc_class1_60s.candump.gz
TMP=$(mktemp -d /tmp/velbench_compare.XXXXXX); trap 'rm -rf "$TMP"' EXIT
SAMPLES=$TMP/samples.txt; : > "$SAMPLES"

# The source tree a build was configured from (its configuration files), else this one.
source_of() {
  local s; s=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$1/CMakeCache.txt" 2>/dev/null || true)
  [ -d "$s/config" ] && echo "$s" || echo "$HERE"
}
describe() {
  local s; s=$(source_of "$1")
  echo "$(git -C "$s" rev-parse --short HEAD 2>/dev/null || echo '?')$(git -C "$s" diff --quiet HEAD -- 2>/dev/null || echo '+changes') ($s)"
}

# The daemon's input: the golden log REPEAT times, each copy 60 s later (its frames are 0..59.99 s).
python3 - "$LOG_GZ" "$TMP/daemon.candump" "$REPEAT" <<'PY'
import gzip, sys
lines = gzip.open(sys.argv[1], "rt").read().splitlines()
with open(sys.argv[2], "w") as f:
    for k in range(int(sys.argv[3])):
        for line in lines:
            stamp, rest = line.split(") ", 1)
            sec, usec = stamp[1:].split(".")
            us = int(sec) * 1000000 + int(usec) + k * 60000000
            f.write(f"({us // 1000000}.{us % 1000000:06d}) {rest}\n")
PY
DAEMON_DURATION=$(python3 -c "print($REPEAT * 60 - 0.1)")
LCM_PORT=$((61000 + RANDOM % 900 * 5 + 3))
for side in old new; do
  B=$OLD; [ $side = new ] && B=$NEW
  S=$(source_of "$B")
  cat > "$TMP/daemon_$side.yaml" <<YAML
bench: $S/config/bench/default.yaml
vehicle: a_class_research_ev
realtime: {priority: 0, cpu: -1, lock_memory: false}
can: {url: 'log:$TMP/daemon.candump?fast', dbc: '$S/config/can/vehicle.dbc', input_timeout_s: 0.05}
lcm: {url: 'udpm://239.255.76.67:$LCM_PORT?ttl=0', state_rate_hz: 100, stats_rate_hz: 10}
YAML
done

sample() { echo "$1 $2 $3" >> "$SAMPLES"; }  # metric side value
NS='NS = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}'  # Google Benchmark's time_unit in ns
measure() {  # side build
  local side=$1 B=$2 j t0 t1
  if [ -x "$B/bench/velbench_two_wheel_bench" ]; then
    j=$("${PIN[@]}" "$B/bench/velbench_two_wheel_bench" --benchmark_filter='^BM_TwoWheelStep' \
      --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=json 2> "$TMP/err") \
      || { cat "$TMP/err" >&2; exit 1; }
    sample two_wheel_step_ns "$side" "$(python3 -c "$NS"'
import json,sys
b=[x for x in json.load(sys.stdin)["benchmarks"] if x.get("aggregate_name")=="median"]
print(b[0]["real_time"] * NS[b[0]["time_unit"]] if b else "nan")' <<< "$j")"
  fi
  if [ -x "$B/bench/velbench_replay_bench" ]; then
    j=$("${PIN[@]}" "$B/bench/velbench_replay_bench" --benchmark_format=json 2> "$TMP/err") \
      || { cat "$TMP/err" >&2; exit 1; }
    read -r total ns <<< "$(python3 -c "$NS"'
import json,sys
b=json.load(sys.stdin)["benchmarks"][0]
print(b["real_time"] * NS[b["time_unit"]] / 1e9, b.get("bench_ns_per_step", "nan"))' <<< "$j")"
    sample replay_18M_s "$side" "$total"
    sample replay_18M_bench_ns_per_step "$side" "$ns"
  else
    j=$(cd "$(source_of "$B")" && "${PIN[@]}" "$B/velbench" replay --bench vel --level 2 --cycle wltc_class3b --json --quiet)
    sample replay_18M_s "$side" "$(python3 -c 'import json,sys; print(json.load(sys.stdin)["wall_s"])' <<< "$j")"
  fi
  for _ in $(seq 1 "$DAEMON_RUNS"); do
    t0=$(date +%s%N)
    "${PIN[@]}" "$B/velbenchd" --config "$TMP/daemon_$side.yaml" --clock sim --duration "$DAEMON_DURATION" --json \
      > "$TMP/daemon.json" 2> "$TMP/daemon.err" || { cat "$TMP/daemon.err" >&2; exit 1; }
    t1=$(date +%s%N)
    read -r p99 per_step <<< "$(python3 -c 'import json,sys
d=json.load(open(sys.argv[1])); print(d["compute_us"]["p99"], (int(sys.argv[2]) - int(sys.argv[3])) / d["steps"])' \
      "$TMP/daemon.json" "$t1" "$t0")"
    sample daemon_compute_p99_us "$side" "$p99"
    sample daemon_wall_ns_per_step "$side" "$per_step"
  done
}

# Instructions of the daemon's loop thread per step under callgrind (its busiest thread; the
# lockstep run is deterministic, so once per build is enough): the noise-free figure on a VM
# whose wall clock wanders by several per cent. 60 s of input, about 8 s per build.
instructions() {  # side build
  local side=$1 B=$2
  rm -f "$TMP"/cg.out*
  valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$TMP/cg.out" \
    "$B/velbenchd" --config "$TMP/daemon_$side.yaml" --clock sim --duration 59.9 --json \
    > "$TMP/daemon.json" 2> "$TMP/valgrind.err" || { cat "$TMP/valgrind.err" >&2; exit 1; }
  sample daemon_loop_instructions_per_step "$side" "$(python3 -c 'import glob,json,re,sys
tmp = sys.argv[1]
counts = [int(re.search(r"^summary: (\d+)", open(f).read(), re.M).group(1)) for f in glob.glob(tmp + "/cg.out-*")]
print(max(counts) / json.load(open(tmp + "/daemon.json"))["steps"])' "$TMP")"
}

echo "old: $(describe "$OLD")"
echo "new: $(describe "$NEW")"
echo "$ROUNDS rounds, order A B B A ...; daemon input ${REPEAT} x 60 s; load $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$ROUNDS"); do
  if [ $((r % 2)) = 1 ]; then order="old new"; else order="new old"; fi
  for side in $order; do
    B=$OLD; [ $side = new ] && B=$NEW
    measure $side "$B"
  done
  echo "  round $r of $ROUNDS done"
done
if [ "${CALLGRIND:-1}" != 0 ] && command -v valgrind > /dev/null; then
  instructions old "$OLD"
  instructions new "$NEW"
  echo "  callgrind done"
fi
echo "load at the end $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$SAMPLES" <<'PY'
import statistics, sys
rows, order = {}, []
for line in open(sys.argv[1]):
    metric, side, value = line.split()
    if metric not in rows:
        order.append(metric)
    rows.setdefault(metric, {"old": [], "new": []})[side].append(float(value))
units = {"two_wheel_step_ns": "ns", "replay_18M_s": "s", "replay_18M_bench_ns_per_step": "ns",
         "daemon_compute_p99_us": "us", "daemon_wall_ns_per_step": "ns", "daemon_loop_instructions_per_step": ""}
def spread(v):
    m = statistics.median(v)
    return 100.0 * (max(v) - min(v)) / m if m else float("nan")
print()
print(f"| {'metric':33} | {'old (median)':>13} | {'new (median)':>13} | {'change':>8} | {'verdict':25} "
      f"| {'change of min':>13} | {'spread old / new':>17} |")
print(f"|{'-' * 35}|{'-' * 15}|{'-' * 15}|{'-' * 10}|{'-' * 27}|{'-' * 15}|{'-' * 19}|")
failed = 0
for metric in order:
    old, new = rows[metric]["old"], rows[metric]["new"]
    mo, mn = statistics.median(old), statistics.median(new)
    change = 100.0 * (mn - mo) / mo if mo else float("nan")
    if abs(change) <= 5.0:
        verdict = "ok (within 5 %)"
    elif metric == "daemon_compute_p99_us" and abs(mn - mo) <= 1.0:
        verdict = "one 1-us bin: see ns/step"
    elif change > 0:
        verdict, failed = "SLOWER by > 5 %", failed + 1
    else:
        verdict = "faster by > 5 %"
    unit = units.get(metric, "")
    fmt = (lambda x: f"{x:.5g} {unit}".strip())
    min_change = 100.0 * (min(new) - min(old)) / min(old) if min(old) else float("nan")
    print(f"| {metric:33} | {fmt(mo):>13} | {fmt(mn):>13} | {change:+7.2f}% | {verdict:25} | {min_change:+12.2f}% | "
          f"{spread(old):6.1f}% / {spread(new):5.1f}% |")
print()
print("samples per side:", ", ".join(f"{m} {len(rows[m]['old'])}" for m in order))
for metric in order:
    print(f"  {metric}: old {' '.join(f'{x:.4g}' for x in rows[metric]['old'])}; "
          f"new {' '.join(f'{x:.4g}' for x in rows[metric]['new'])}")
sys.exit(1 if failed else 0)
PY
