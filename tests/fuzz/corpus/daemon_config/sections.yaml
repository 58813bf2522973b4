bench: ../bench/table_jw0464.yaml
vehicle: ../vehicles/nissan_leaf_40kwh.yaml
controller: PI
hardware: {url: "udp:listen=127.0.0.1:6001,peer=127.0.0.1:6002,delay_cycles=0"}
realtime: {period_s: 1.0e-4, priority: 0, cpu: -1, lock_memory: false, overrun: catch_up, max_catch_up: 3}
can: {url: "log:../maneuvers/example_pedal.log?fast", dbc: ../can/vehicle.dbc, input_timeout_s: 0.1, torque_command_rate_hz: 50}
lcm: {url: "udpm://239.255.76.67:7667?ttl=0", channel_prefix: X_, state_rate_hz: 100, stats_rate_hz: 1, status_rate_hz: 10}
