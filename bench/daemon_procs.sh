# SPDX-License-Identifier: Apache-2.0
# Sourced by the real-clock benchmarks (bench/daemon_latency.sh, bench/soak.sh): velbenchd's
# configuration on loopback (LCM ttl=0, its own UDP ports), the CPUs besides the loop's, and
# `velbench drive-sim` as the loading-machine drives behind --hardware udp:... . Ports from BASE:
# CAN BASE+1 (daemon) and BASE+2 (car), drives BASE+3 (daemon) and BASE+4 (drive-sim).
#
#   source bench/daemon_procs.sh
#   daemon_config FILE BASE PRIORITY CPU LCM_URL      # writes the daemon's YAML
#   OTHER=$(other_cpus CPU)                            # "0" on 2 cores with CPU 1
#   start_drive_sim BASE CPUS WATCHDOG_S OUT ERR [FIFO_PRIORITY]  # sets DRIVES (its pid)
#   HW_URL=$(drive_hardware_url BASE DELAY_CYCLES MAX_MISSED)
#   car_bus_url BASE                                   # ecu-sim's --bus

daemon_config() {
  cat > "$1" <<YAML
bench: $PWD/config/bench/default.yaml
realtime: {priority: $3, cpu: $4, lock_memory: true}
can: {url: 'udp:listen=127.0.0.1:$(($2 + 1)),peer=127.0.0.1:$(($2 + 2))'}
lcm: {url: '$5', state_rate_hz: 1000, stats_rate_hz: 10}
YAML
}

# The car, the drives and the subscriber run on the other CPUs, as they would on other hosts.
other_cpus() {
  python3 -c "import os; print(','.join(str(c) for c in sorted(os.sched_getaffinity(0)) if c != $1) or '0')"
}

start_drive_sim() {
  local fifo=()
  [ -n "${6:-}" ] && [ "$6" -gt 0 ] && fifo=(chrt -f "$6")  # as a gateway with its own CPU would run
  taskset -c "$2" "${fifo[@]}" "${B:-build/release}/velbench" drive-sim --listen "127.0.0.1:$(($1 + 4))" \
    --peer "127.0.0.1:$(($1 + 3))" --watchdog "$3" --json > "$4" 2> "$5" &
  DRIVES=$!
}

drive_hardware_url() {
  echo "udp:listen=127.0.0.1:$(($1 + 3)),peer=127.0.0.1:$(($1 + 4)),delay_cycles=$2,max_missed=$3"
}

car_bus_url() {
  echo "udp:listen=127.0.0.1:$(($1 + 2)),peer=127.0.0.1:$(($1 + 1))"
}
