#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Issue 6 benchmark: velbenchd on the real clock for S seconds at 10 kHz, fed by ecu-sim (WLTC 3b,
# real time) over the UDP CAN bus, publishing states at 1 kHz to a Python subscriber that checks
# the sequence numbers; then cyclictest with the same period, loop count, priority and CPU in the
# same session. Prints both latency summaries and the p99 ratio. Run from the source tree after
# the release build:  bench/daemon_latency.sh [SECONDS=60] [PRIORITY=80] [CPU=1]
# Issue 16: HARDWARE=udp runs the bench on the loading-machine drives in another process instead
# of in-process: `velbench drive-sim` (on the other CPUs, as a drive gateway on the bench network)
# behind velbenchd --hardware udp:...; DELAY_CYCLES (default 1, the fieldbus cycle) and MAX_MISSED
# (default 5) go into the URL, WATCHDOG_S (default 0.02) to drive-sim. The summary adds the drives'
# link (frames, missed and stale cycles, round trip) and drive-sim's counts (cycles, lost frames,
# watchdog trips). On a host that is not isolated, the link's missed cycles can be counted instead
# of faulting the run:  HARDWARE=udp MAX_MISSED=1000000 WATCHDOG_S=0.5 bench/daemon_latency.sh 30
set -euo pipefail
S=${1:-60}; PRIO=${2:-80}; CPU=${3:-1}
HARDWARE=${HARDWARE:-sim}; DELAY_CYCLES=${DELAY_CYCLES:-1}; MAX_MISSED=${MAX_MISSED:-5}; WATCHDOG_S=${WATCHDOG_S:-0.02}
B=build/release
PORT=$((30000 + RANDOM % 20000))  # CAN PORT+1, PORT+2; drives PORT+3, PORT+4
URL="udpm://239.255.76.67:$PORT?ttl=0"
TMP=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$TMP"' EXIT
source "$(dirname "$0")/daemon_procs.sh"  # daemon_config, other_cpus, the drives, the car's bus
daemon_config "$TMP/daemon.yaml" "$PORT" "$PRIO" "$CPU" "$URL"
OTHER=$(other_cpus "$CPU")
HW_ARGS=()
case "$HARDWARE" in
  sim) ;;
  udp)
    start_drive_sim "$PORT" "$OTHER" "$WATCHDOG_S" "$TMP/drives.json" "$TMP/drives.err"
    HW_ARGS=(--hardware "$(drive_hardware_url "$PORT" "$DELAY_CYCLES" "$MAX_MISSED")")
    ;;
  *) echo "HARDWARE=$HARDWARE: sim or udp" >&2; exit 2 ;;
esac
PYTHONPATH=$B/lcmtypes/python taskset -c "$OTHER" python3 scripts/lcm_subscriber_example.py --url "$URL" --until-summary \
  --print-hz 0.2 --duration $((S + 30)) > "$TMP/sub.txt" 2>&1 &
SUB=$!
sleep 1
$B/velbenchd --config "$TMP/daemon.yaml" --duration "$S" --json "${HW_ARGS[@]}" > "$TMP/daemon.json" 2> "$TMP/daemon.err" &
DAEMON=$!
sleep 0.5
taskset -c "$OTHER" $B/velbench ecu-sim --cycle wltc_class3b --duration "$((S + 5))" --quiet \
  --bus "$(car_bus_url "$PORT")" &
ECU=$!
wait $DAEMON || { echo "velbenchd: exit $?" >&2; cat "$TMP/daemon.err" >&2; }
if [ "$HARDWARE" = udp ]; then kill -TERM $DRIVES; wait $DRIVES || true; fi  # before its watchdog sees the end
wait $SUB || true
kill $ECU 2>/dev/null || true
LOOPS=$(python3 -c "print(int($S * 10000))")
cyclictest -m -q -i 100 -l "$LOOPS" -p "$PRIO" -t 1 -a "$CPU" -h 10000 > "$TMP/cyclictest.txt" 2>&1 || true
python3 - "$TMP" <<'PY'
import json, sys, re
tmp = sys.argv[1]
d = json.load(open(f"{tmp}/daemon.json"))
hist = {}
for line in open(f"{tmp}/cyclictest.txt"):
    m = re.match(r"^(\d+)\s+(\d+)\s*$", line)
    if m: hist[int(m.group(1))] = int(m.group(2))
total = sum(hist.values())
def pct(q):
    acc = 0
    for us in sorted(hist):
        acc += hist[us]
        if acc >= q * total: return us + 1   # upper edge of the 1 us bin, as RtLoop reports
    return float("nan")
mx = max((l for l in open(f"{tmp}/cyclictest.txt") if "Max Latencies" in l), default="")
w, c = d["wakeup_us"], d["compute_us"]
print(f"velbenchd  {d['duration_s']:.1f} s, {d['steps']} steps, {d['overruns']} overruns; warnings: {d['warnings']}")
print(f"  wake-up us   p50 {w['p50']:.0f}  p99 {w['p99']:.0f}  p99.9 {w['p999']:.0f}  max {w['max']:.0f}")
print(f"  compute us   p50 {c['p50']:.2f}  p99 {c['p99']:.2f}  max {c['max']:.1f}")
print(f"  CAN frames {d['can']['frames']}, LCM published {d['lcm']['published']} dropped {d['lcm']['dropped']}")
print(f"cyclictest {total} samples: p50 {pct(0.5)}  p99 {pct(0.99)}  p99.9 {pct(0.999)}  {mx.strip()}")
print(f"ratio p99 daemon / cyclictest: {w['p99'] / pct(0.99):.2f}")
print("subscriber: " + " | ".join(l.strip() for l in open(f"{tmp}/sub.txt") if "gaps" in l or "VELBENCH_STATE" in l))
if "drives" in d:
    dr, rt = d["drives"], d["drives"]["round_trip_us"]
    print(f"drives     {dr['url']}: {dr['frames_sent']} frames, {dr['replies_received']} replies, "
          f"{dr['missed_cycles']} missed ({dr['stale_cycles']} stale, at most {dr['max_consecutive_missed']} in a row), "
          f"{dr['malformed']} malformed, state {dr['state']} {dr['error']}")
    print(f"  round trip us p50 {rt['p50']}  p99 {rt['p99']}  max {rt['max']} (live: seen at the next Read)")
    s = json.load(open(f"{tmp}/drives.json"))
    print(f"drive-sim  {s['cycles']} cycles, {s['commands_lost']} command frames lost, {s['malformed']} malformed, "
          f"{s['watchdog_trips']} watchdog trips ({s['watchdog_s'] * 1e3:g} ms): {s['trips']}")
PY
