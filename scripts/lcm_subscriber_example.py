#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Example LCM subscriber for the bench daemon's telemetry (velbenchd, rt::LcmPublisher).

Prints the bench state at a reduced rate (the daemon publishes it every control step, far faster
than anyone can read) and reports gaps in `seq` per channel: every velbench message carries a
per-channel sequence number 0, 1, 2, ..., so a jump means messages were lost on the network or in
this subscriber (a slow handler lets the kernel's receive buffer overflow). Queue drops inside the
daemon never get a seq; they are counted in loop_stats_t.lcm_dropped.

Needs the PyPI `lcm` package (`pip install lcm`) and the Python types generated from
lcmtypes/velbench at build time, i.e. build/release/lcmtypes/python on PYTHONPATH:

  PYTHONPATH=build/release/lcmtypes/python scripts/lcm_subscriber_example.py \
      [--url udpm://239.255.76.67:7667?ttl=0] [--prefix P] [--print-hz 2] [--duration S]
      [--until-summary]

Stops after --duration seconds (default: run until Ctrl-C) or, with --until-summary, when a
run_summary_t arrives (the daemon's last message). Prints one line per channel at the end and
"total gaps: N"; exits 0 (1 with --fail-on-gaps if N > 0).
"""
import argparse
import signal
import sys
import time

try:
    import lcm
except ImportError as e:
    print(f"skipped: python module lcm not available ({e})")
    sys.exit(77)

try:
    from velbench import (bench_state_t, bench_status_t, can_inputs_t, controller_status_t,
                          energy_state_t, loop_stats_t, run_summary_t)
except ImportError as e:
    print(f"cannot import the velbench LCM types ({e}); put build/release/lcmtypes/python on PYTHONPATH")
    sys.exit(2)

# Default channel names (include/velbench/io/lcm_channels.hpp) and their types.
CHANNELS = {
    "VELBENCH_STATE": bench_state_t,
    "VELBENCH_ENERGY": energy_state_t,
    "VELBENCH_STATUS": bench_status_t,
    "VELBENCH_CONTROLLER": controller_status_t,
    "VELBENCH_CAN_INPUTS": can_inputs_t,
    "VELBENCH_LOOP_STATS": loop_stats_t,
    "VELBENCH_SUMMARY": run_summary_t,
}


class SeqTracker:
    """Messages, gaps and lost messages of one channel, from its seq numbers."""

    def __init__(self):
        self.count = 0
        self.first = None
        self.last = None
        self.gaps = 0
        self.lost = 0
        self.restarts = 0

    def update(self, seq):
        self.count += 1
        if self.last is None:
            self.first = seq  # joining a running publisher late is not a gap
        elif seq == self.last + 1:
            pass
        elif seq > self.last + 1:
            self.gaps += 1
            self.lost += seq - self.last - 1
        else:
            self.restarts += 1  # seq went back: the publisher restarted (or reordering)
        self.last = seq


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", default="udpm://239.255.76.67:7667?ttl=0")
    ap.add_argument("--prefix", default="", help="channel prefix of the publisher")
    ap.add_argument("--print-hz", type=float, default=2.0, help="bench-state lines per second")
    ap.add_argument("--duration", type=float, default=0.0, help="seconds; 0 = until Ctrl-C")
    ap.add_argument("--until-summary", action="store_true", help="stop at the first run_summary_t")
    ap.add_argument("--fail-on-gaps", action="store_true")
    ap.add_argument("--queue", type=int, default=100000,
                    help="LCM receive queue per channel, messages (LCM's default is 30)")
    args = ap.parse_args()

    lc = lcm.LCM(args.url)
    trackers = {}
    state = {"last_print": 0.0, "summary": None}

    def handler(channel, data):
        name = channel[len(args.prefix):]
        msg = CHANNELS[name].decode(data)
        trackers.setdefault(name, SeqTracker()).update(msg.seq)
        now = time.monotonic()
        if name == "VELBENCH_STATE" and now - state["last_print"] >= 1.0 / args.print_hz:
            state["last_print"] = now
            print(f"t={msg.utime / 1e6:9.3f} s  step {msg.step:8d}  seq {msg.seq:8d}  "
                  f"omega_hub {msg.omega_hub_rad_s[0]:8.3f} {msg.omega_hub_rad_s[1]:8.3f} rad/s  "
                  f"v {msg.vehicle_speed_m_s:6.2f} m/s", flush=True)
        elif name == "VELBENCH_STATUS":
            print(f"status {msg.state} {msg.message!r} (seq {msg.seq})", flush=True)
        elif name == "VELBENCH_LOOP_STATS":
            print(f"loop: {msg.steps} steps, {msg.overruns} overruns, wake-up p99 {msg.wakeup_p99_us:.1f} us, "
                  f"compute p99 {msg.compute_p99_us:.1f} us, lcm dropped {msg.lcm_dropped}", flush=True)
        elif name == "VELBENCH_SUMMARY":
            state["summary"] = msg
            print(f"summary: {msg.exit_reason!r}, {msg.steps} steps in {msg.duration_s:.3f} s, "
                  f"{msg.overruns} overruns, lcm dropped {msg.lcm_dropped}", flush=True)

    for name in CHANNELS:
        subscription = lc.subscribe(args.prefix + name, handler)
        # LCM keeps at most 30 received messages per subscription by default and silently drops
        # the rest while the handler lags (a Python handler at the daemon's 10 kHz state rate
        # does, at every print or garbage collection): those drops would show up as seq gaps.
        subscription.set_queue_capacity(args.queue)
    # Subscribing binds and joins the group: from here on nothing published is missed (the
    # integration test starts the publisher when it sees this line).
    print(f"subscribed to {len(CHANNELS)} channels on {args.url}", flush=True)

    stop = {"flag": False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(flag=True))
    signal.signal(signal.SIGTERM, lambda *_: stop.update(flag=True))
    end = time.monotonic() + args.duration if args.duration > 0 else None
    while not stop["flag"]:
        if end is not None and time.monotonic() >= end:
            break
        if args.until_summary and state["summary"] is not None:
            break
        lc.handle_timeout(100)

    total_gaps = 0
    for name in CHANNELS:
        t = trackers.get(name)
        if t is None:
            continue
        total_gaps += t.gaps
        print(f"{args.prefix}{name}: {t.count} messages, seq {t.first}..{t.last}, {t.gaps} gaps "
              f"({t.lost} lost), {t.restarts} restarts")
    print(f"total gaps: {total_gaps}")
    return 1 if args.fail_on_gaps and total_gaps > 0 else 0


if __name__ == "__main__":
    sys.exit(main())
