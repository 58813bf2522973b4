#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Decode an LCM log written by velbench (lcm_log_sample) with Python's lcm.EventLog.

Needs the lcm-gen Python bindings (package `velbench`) on PYTHONPATH; ctest sets it to
<build>/lcmtypes/python. Exits 77 (ctest: skipped) when the `lcm` module is missing.

  lcm_log_decode.py --writer build/.../lcm_log_sample --log /tmp/x.lcmlog [--steps N]
  lcm_log_decode.py --log existing.lcmlog          # just decode and summarise
"""
import argparse
import subprocess
import sys

try:
    import lcm
except ImportError as e:
    print(f"skipped: python module lcm not available ({e})")
    sys.exit(77)

from velbench import bench_state_t, bench_status_t, energy_state_t

TYPES = {
    "VELBENCH_STATE": bench_state_t,
    "VELBENCH_ENERGY": energy_state_t,
    "VELBENCH_STATUS": bench_status_t,
}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--writer", help="lcm_log_sample executable; run first to write --log")
    ap.add_argument("--log", required=True)
    ap.add_argument("--steps", type=int, default=500)
    args = ap.parse_args()
    if args.writer:
        subprocess.run([args.writer, args.log, str(args.steps)], check=True)

    counts = {ch: 0 for ch in TYPES}
    next_seq = {ch: 0 for ch in TYPES}  # seq is per channel: 0, 1, 2, ...
    last = None
    last_utime = -1
    n = 0
    for ev in lcm.EventLog(args.log, "r"):
        if ev.channel not in TYPES:
            print(f"FAIL: event {ev.eventnum}: unknown channel {ev.channel!r}")
            return 1
        msg = TYPES[ev.channel].decode(ev.data)  # raises on a fingerprint mismatch
        if ev.eventnum != n or ev.timestamp < last_utime or msg.utime != ev.timestamp:
            print(f"FAIL: event {ev.eventnum} (#{n}): timestamp {ev.timestamp}, utime {msg.utime}, "
                  f"previous {last_utime}")
            return 1
        if msg.seq != next_seq[ev.channel]:
            print(f"FAIL: event {ev.eventnum}: {ev.channel} seq {msg.seq}, want {next_seq[ev.channel]}")
            return 1
        next_seq[ev.channel] += 1
        last_utime = ev.timestamp
        counts[ev.channel] += 1
        last = (ev.channel, msg)
        n += 1
    print(f"{n} events: " + ", ".join(f"{ch} {c}" for ch, c in counts.items()))
    if last is None:
        print("FAIL: empty log")
        return 1

    if args.writer:
        steps = args.steps
        want = {"VELBENCH_STATE": steps, "VELBENCH_ENERGY": (steps + 1) // 2,
                "VELBENCH_STATUS": (steps + 9) // 10 + 1}
        if counts != want:
            print(f"FAIL: counts {counts}, want {want}")
            return 1
        channel, msg = last
        if (channel != "VELBENCH_STATUS" or msg.state != bench_status_t.FINISHED
                or msg.message != "finished" or msg.utime != 1000 * steps):
            print(f"FAIL: last record {channel} state={msg.state} message={msg.message!r} utime={msg.utime}")
            return 1
    print("OK: last record", last[0], "decodes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
