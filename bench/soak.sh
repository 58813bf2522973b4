#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Issue 17 soak: velbenchd as a server on the real clock at 10 kHz (SCHED_FIFO, mlockall, the loop
# pinned to CPU) for MINUTES, on the loading-machine drives over UDP (`velbench drive-sim`, hardware
# udp:...), with the car's CAN from `velbench ecu-sim` and an LCM subscriber (bench/soak_monitor.py)
# counting every channel's messages and seq gaps. Maneuvers run back to back through the command
# channel (`velbench bench start`), the controllers in turn (LQI*, PI, LQ, LQI); each maneuver is the
# first MANEUVER_S seconds of MANEUVER (wltc_class1: 80 s end at standstill), driven by its own
# ecu-sim run started after the START's ack; every STOP_EVERY-th is stopped by `velbench bench stop`
# halfway (the next START waits for the wheels at rest). A FAULT is RESET and counted. Every second
# the monitor samples the daemon's VmRSS, open FDs, threads and overruns into a CSV; at the end
# `velbench bench shutdown` and the summary with PASS/FAIL (bench/soak_report.py).
#
#   bench/soak.sh [MINUTES=30]            from the source tree, after the release build
#
# Environment: PRIORITY (80) CPU (1) the loop's; DRIVES_PRIORITY (70, 0: normal) drive-sim's
# SCHED_FIFO on the other CPUs; MANEUVER (wltc_class1) MANEUVER_S (80) STOP_EVERY (3, 0: never);
# DELAY_CYCLES (1) MAX_MISSED (1000) WATCHDOG_S (0.5) of the drives' link (a host that is not
# isolated: its missed cycles counted, not a drive fault; see bench/daemon_latency.sh); WARMUP_S (60);
# RSS_GROWTH_KIB (1024) the bound on RSS growth after warm-up; SOAK_DIR (a new /tmp/velbench-soak.*)
# keeps samples.csv, the daemon's JSON summaries, maneuvers.tsv, channels.json, the logs, report.txt.
# Ports: 9000-9499 (BASE = 9000 + 5k: LCM BASE, CAN BASE+1/+2, drives BASE+3/+4), below the
# kernel's ephemeral ports (32768-60999) and the tests' ranges (10000 and up).
set -euo pipefail
MINUTES=${1:-30}
PRIORITY=${PRIORITY:-80}; CPU=${CPU:-1}; DRIVES_PRIORITY=${DRIVES_PRIORITY:-70}
MANEUVER=${MANEUVER:-wltc_class1}; MANEUVER_S=${MANEUVER_S:-80}; STOP_EVERY=${STOP_EVERY:-3}
DELAY_CYCLES=${DELAY_CYCLES:-1}; MAX_MISSED=${MAX_MISSED:-1000}; WATCHDOG_S=${WATCHDOG_S:-0.5}
WARMUP_S=${WARMUP_S:-60}; RSS_GROWTH_KIB=${RSS_GROWTH_KIB:-1024}
CONTROLLERS=("LQI*" PI LQ LQI)
BASE=$((9000 + RANDOM % 100 * 5))
URL="udpm://239.255.76.67:$BASE?ttl=0"
DIR=${SOAK_DIR:-$(mktemp -d /tmp/velbench-soak.XXXXXX)}; mkdir -p "$DIR"
source "$(dirname "$0")/daemon_procs.sh"
# The programs as they are now: a build during the soak (other work on the tree) must not change the
# velbench that each maneuver's ecu-sim and `velbench bench` run. The configuration is the tree's.
B=$DIR/bin; mkdir -p "$B"; cp build/release/velbenchd build/release/velbench "$B/"
export VELBENCH_CONFIG_DIR=$PWD/config

PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
INTERRUPTED=""
trap 'INTERRUPTED=1' INT TERM  # ends the maneuvers; the shutdown and the report follow

log() { echo "soak $(date +%H:%M:%S): $*" | tee -a "$DIR/soak.log" >&2; }
# The latest value of a column of the monitor's CSV (bench/soak_monitor.py COLUMNS).
latest() { awk -F, -v c="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next } { v = $k } END { print v }' "$DIR/samples.csv"; }
bench() { $B/velbench bench "$@" --lcm-url "$URL" --json --timeout 3 || true; }
LIFECYCLE_INACTIVE=1; LIFECYCLE_ACTIVE=2; LIFECYCLE_FAULT=3  # bench_status_t

daemon_config "$DIR/daemon.yaml" "$BASE" "$PRIORITY" "$CPU" "$URL"
OTHER=$(other_cpus "$CPU")
start_drive_sim "$BASE" "$OTHER" "$WATCHDOG_S" "$DIR/drives.json" "$DIR/drives.err" "$DRIVES_PRIORITY"
PIDS+=("$DRIVES")
$B/velbenchd --config "$DIR/daemon.yaml" --json --hardware "$(drive_hardware_url "$BASE" "$DELAY_CYCLES" "$MAX_MISSED")" \
  > "$DIR/daemon.json" 2> "$DIR/daemon.err" &
DAEMON=$!; PIDS+=("$DAEMON")
PYTHONPATH=build/release/lcmtypes/python taskset -c "$OTHER" python3 "$(dirname "$0")/soak_monitor.py" \
  --url "$URL&recv_buf_size=2097152" --pid "$DAEMON" --csv "$DIR/samples.csv" --channels "$DIR/channels.json" \
  > "$DIR/monitor.log" 2>&1 &
MONITOR=$!; PIDS+=("$MONITOR")
log "velbenchd $DAEMON, drive-sim $DRIVES, monitor $MONITOR; ports $BASE-$((BASE + 4)); $MINUTES min in $DIR; load average $(cut -d' ' -f1-3 /proc/loadavg)"
T0=$(date +%s); END=$((T0 + $(awk "BEGIN { print int($MINUTES * 60) }")))
for _ in $(seq 100); do [ "$(latest lifecycle 2>/dev/null)" = "$LIFECYCLE_INACTIVE" ] && break; sleep 0.1; done
[ "$(latest lifecycle)" = "$LIFECYCLE_INACTIVE" ] || { log "velbenchd not INACTIVE within 10 s"; cat "$DIR/daemon.err" >&2; exit 1; }

# START (retried while the wheels still turn after a STOP, RESET after a FAULT); sets INDEX to the
# maneuver's index, empty when the soak's time is up first or after 10 rejections for another reason.
start_maneuver() {
  local ack outcome reason attempts=0 others=0
  INDEX=""
  while [ -z "$INTERRUPTED" ] && [ "$(date +%s)" -lt "$END" ] && [ "$others" -lt 10 ]; do
    attempts=$((attempts + 1))
    [ "$(latest lifecycle)" = "$LIFECYCLE_FAULT" ] && { log "FAULT: $(bench reset | jq -r .reason)"; RESETS=$((RESETS + 1)); }
    ack=$(bench start --maneuver "$MANEUVER" --controller "$1" --duration "$MANEUVER_S")
    outcome=$(jq -r .outcome <<< "$ack")
    if [ "$outcome" = accepted ]; then
      INDEX=$(jq -r .maneuver_index <<< "$ack")
      [ "$attempts" -gt 1 ] && log "START accepted after $attempts attempts"
      return 0
    fi
    reason=$(jq -r .reason <<< "$ack")
    case "$reason" in *"wheels turn"*) ;; *) others=$((others + 1)) ;; esac
    [ "$attempts" = 1 ] || [ "$others" -gt 0 ] && log "START $outcome: $reason; retrying every second"
    sleep 1
  done
}

# Waits until maneuver $1 is no longer ACTIVE; STOP at $2 s after its start (0: never), at the
# soak's end or at Ctrl-C. Sets ENDED_BY: end, stop or timeout.
wait_maneuver() {
  local started=$SECONDS
  ENDED_BY=end
  while [ "$(latest maneuver_index)" != "$1" ] || [ "$(latest lifecycle)" = "$LIFECYCLE_ACTIVE" ]; do
    if [ "$ENDED_BY" = end ] && { [ -n "$INTERRUPTED" ] || [ "$(date +%s)" -ge "$END" ] ||
      { [ "$2" != 0 ] && [ $((SECONDS - started)) -ge "$2" ]; }; }; then
      ENDED_BY=stop
      log "maneuver $1: $(bench stop | jq -r .reason)"
    fi
    [ $((SECONDS - started)) -gt $((MANEUVER_S + 60)) ] && { ENDED_BY=timeout; break; }
    sleep 1
  done
}

MANEUVERS=0; RESETS=0; START_FAILED=0
printf "index\tcontroller\tended_by\tfault\tstart_s\tend_s\n" > "$DIR/maneuvers.tsv"
while [ -z "$INTERRUPTED" ] && [ "$(date +%s)" -lt "$END" ]; do
  CONTROLLER=${CONTROLLERS[$((MANEUVERS % ${#CONTROLLERS[@]}))]}
  start_maneuver "$CONTROLLER"
  if [ -z "$INDEX" ]; then
    [ -z "$INTERRUPTED" ] && [ "$(date +%s)" -lt "$END" ] && { START_FAILED=1; log "START: rejected 10 times, giving up"; }
    break
  fi
  T_START=$(($(date +%s) - T0))
  taskset -c "$OTHER" $B/velbench ecu-sim --cycle "$MANEUVER" --duration "$((MANEUVER_S + 5))" --quiet \
    --bus "$(car_bus_url "$BASE")" 2> "$DIR/ecu-sim.err" &
  ECU=$!; PIDS+=("$ECU")
  STOP_AT=0
  [ "$STOP_EVERY" -gt 0 ] && [ $(((MANEUVERS + 1) % STOP_EVERY)) = 0 ] && STOP_AT=$((MANEUVER_S / 2))
  wait_maneuver "$INDEX" "$STOP_AT"  # ecu-sim goes on 5 s longer: the maneuver's time lags at overruns
  kill -TERM "$ECU" 2>/dev/null || true; wait "$ECU" 2>/dev/null || true
  FAULT=no; [ "$(latest lifecycle)" = "$LIFECYCLE_FAULT" ] && FAULT=yes
  MANEUVERS=$((MANEUVERS + 1))
  printf "%s\t%s\t%s\t%s\t%s\t%s\n" "$INDEX" "$CONTROLLER" "$ENDED_BY" "$FAULT" "$T_START" "$(($(date +%s) - T0))" \
    >> "$DIR/maneuvers.tsv"
  log "maneuver $INDEX ($CONTROLLER) ended by $ENDED_BY, fault $FAULT"
done

[ "$(latest lifecycle)" = "$LIFECYCLE_ACTIVE" ] && { bench stop > /dev/null; sleep 2; }  # interrupted at a START
[ "$(latest lifecycle)" = "$LIFECYCLE_FAULT" ] && bench reset > /dev/null
log "load average $(cut -d' ' -f1-3 /proc/loadavg); shutdown: $(bench shutdown | jq -r .reason)"
for _ in $(seq 150); do kill -0 "$DAEMON" 2>/dev/null || break; sleep 0.1; done
kill -0 "$DAEMON" 2>/dev/null && { log "velbenchd still running: SIGTERM"; kill -TERM "$DAEMON"; }
DAEMON_EXIT=0; wait "$DAEMON" || DAEMON_EXIT=$?
wait "$MONITOR" || true  # ends when the daemon has gone
kill -TERM "$DRIVES"; wait "$DRIVES" || true
python3 "$(dirname "$0")/soak_report.py" "$DIR" --minutes "$MINUTES" --daemon-exit "$DAEMON_EXIT" \
  --resets "$RESETS" --start-failed "$START_FAILED" --warmup-s "$WARMUP_S" --rss-growth-kib "$RSS_GROWTH_KIB" | tee "$DIR/report.txt"
