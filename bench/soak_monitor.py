#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""bench/soak.sh's monitor: an LCM subscriber of velbenchd's telemetry and a 1 s sampler of its process.

Counts the messages of every channel and the gaps in their `seq` (every velbench message starts
with the LCM fingerprint, then `int64 utime` and `int64 seq`: the high-rate channels are counted
from those 24 bytes, without decoding), keeps the latest bench_status_t, and every second appends
one row to the CSV: the daemon's VmRSS, VmSize, open FDs (/proc/PID/fd), threads (/proc/PID/task),
the loop's overruns (bench_status_t.overruns, since the daemon started), the lifecycle, run state
and maneuver of the last status, the messages and gaps so far and the machine's 1-minute load
average. bench/soak.sh reads the last row to follow the lifecycle. At SIGTERM/SIGINT (or when the
daemon has exited) writes the per-channel counts as JSON and exits 0.

  PYTHONPATH=build/release/lcmtypes/python bench/soak_monitor.py --url URL --pid PID \
      --csv samples.csv --channels channels.json
"""
import argparse
import json
import os
import signal
import struct
import sys
import time

import lcm
from velbench import bench_status_t, run_summary_t

CHANNELS = ["VELBENCH_STATE", "VELBENCH_ENERGY", "VELBENCH_STATUS", "VELBENCH_CONTROLLER",
            "VELBENCH_CAN_INPUTS", "VELBENCH_LOOP_STATS", "VELBENCH_SUMMARY"]
COLUMNS = ["t_s", "rss_kib", "vm_size_kib", "fds", "threads", "overruns", "lifecycle", "run_state",
           "maneuver_index", "status_msgs", "state_msgs", "summaries", "gaps", "lost", "load1"]
SEQ = struct.Struct(">q")  # after the 8-byte fingerprint and the int64 utime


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
        elif seq > self.last + 1:
            self.gaps += 1
            self.lost += seq - self.last - 1
        elif seq <= self.last:
            self.restarts += 1  # seq went back: the publisher restarted (or reordering)
        self.last = seq


def proc_sample(pid):
    """(VmRSS KiB, VmSize KiB, open FDs, threads) of a live process, None once it has gone."""
    try:
        fields = {}
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                key, _, value = line.partition(":")
                fields[key] = value.split()[0] if value.split() else ""
        return (int(fields["VmRSS"]), int(fields["VmSize"]), len(os.listdir(f"/proc/{pid}/fd")),
                len(os.listdir(f"/proc/{pid}/task")))
    except (OSError, KeyError):
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", required=True)
    ap.add_argument("--pid", type=int, required=True, help="velbenchd's pid")
    ap.add_argument("--csv", required=True)
    ap.add_argument("--channels", required=True, help="per-channel counts (JSON) at the end")
    ap.add_argument("--queue", type=int, default=100000, help="LCM receive queue per channel")
    args = ap.parse_args()

    lc = lcm.LCM(args.url)
    trackers = {name: SeqTracker() for name in CHANNELS}
    last = {"status": None, "summaries": []}

    def handler(channel, data):
        trackers[channel].update(SEQ.unpack_from(data, 16)[0])
        if channel == "VELBENCH_STATUS":
            last["status"] = bench_status_t.decode(data)
        elif channel == "VELBENCH_SUMMARY":
            s = run_summary_t.decode(data)
            last["summaries"].append({"exit_reason": s.exit_reason, "duration_s": s.duration_s,
                                      "overruns": s.overruns, "lcm_dropped": s.lcm_dropped})

    for name in CHANNELS:
        lc.subscribe(name, handler).set_queue_capacity(args.queue)
    print(f"soak_monitor: subscribed on {args.url}, sampling pid {args.pid}", flush=True)

    stop = {"flag": False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(flag=True))
    signal.signal(signal.SIGTERM, lambda *_: stop.update(flag=True))
    t0 = time.monotonic()
    next_sample = t0
    with open(args.csv, "w", buffering=1) as csv:
        csv.write(",".join(COLUMNS) + "\n")
        while not stop["flag"]:
            now = time.monotonic()
            if now >= next_sample:
                next_sample += 1.0
                if next_sample < now:  # descheduled for more than a period: keep the 1 s grid
                    next_sample = now + 1.0
                proc = proc_sample(args.pid)
                if proc is None:
                    break  # the daemon has exited
                st = last["status"]
                with open("/proc/loadavg") as f:
                    load1 = f.read().split()[0]
                row = [f"{now - t0:.1f}", *map(str, proc),
                       str(st.overruns if st else -1), str(st.lifecycle if st else -1),
                       str(st.state if st else -1), str(st.maneuver_index if st else -1),
                       str(trackers["VELBENCH_STATUS"].count), str(trackers["VELBENCH_STATE"].count),
                       str(trackers["VELBENCH_SUMMARY"].count),
                       str(sum(t.gaps for t in trackers.values())), str(sum(t.lost for t in trackers.values())),
                       load1]
                csv.write(",".join(row) + "\n")
            lc.handle_timeout(max(1, min(100, int((next_sample - time.monotonic()) * 1000))))
        # What is still queued (the daemon's last summary and status) before counting.
        while lc.handle_timeout(200) > 0:
            pass
    with open(args.channels, "w") as f:
        json.dump({"channels": {name: vars(t) for name, t in trackers.items()},
                   "summaries": last["summaries"]}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
