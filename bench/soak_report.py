#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""bench/soak.sh's summary: the samples, the maneuvers and PASS/FAIL against the soak's bounds.

  bench/soak_report.py SOAK_DIR [--minutes M] [--daemon-exit N] [--resets N] [--warmup-s 60]
                       [--rss-growth-kib 1024]

Reads SOAK_DIR/samples.csv (bench/soak_monitor.py), daemon.json (velbenchd --json: one document per
maneuver), maneuvers.tsv (bench/soak.sh), channels.json (the monitor's per-channel counts) and
drives.json (drive-sim --json). Warm-up is the first sample after WARMUP_S seconds and after the
first maneuver's summary. The bounds (exit 1 if one fails):
  - RSS: the largest VmRSS after warm-up minus VmRSS at warm-up < --rss-growth-kib;
  - open FDs and threads: constant (min == max) from warm-up to the end;
  - every START accepted (a START refused while the wheels turn is retried), every maneuver run
    has its summary, no heap allocation on the loop thread, at least one
    maneuver finished; velbenchd exited 0 after `velbench bench shutdown`.
Overruns (the loop's, since the daemon started) and the subscriber's seq gaps are reported with
the machine's load average, not bounded: on a shared host they measure the host.
"""
import argparse
import csv
import json
import os
import sys


def read_json_stream(path):
    """The JSON documents written one after another (velbenchd --json, one per maneuver)."""
    text = open(path).read() if os.path.exists(path) else ""
    decoder, docs, i = json.JSONDecoder(), [], 0
    while True:
        while i < len(text) and text[i].isspace():
            i += 1
        if i >= len(text):
            return docs
        doc, i = decoder.raw_decode(text, i)
        docs.append(doc)


def load_samples(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def load_maneuvers(path):
    with open(path) as f:
        return list(csv.DictReader(f, delimiter="\t"))


def span(rows, key):
    values = [r[key] for r in rows]
    return int(min(values)), int(max(values))


def maneuver_lines(maneuvers, summaries):
    """One line per maneuver. velbenchd's summary counts the loop's overruns per maneuver (since
    its START) and its allocations since the daemon started: "+N" of the allocations is the
    difference to the summary before (the maneuver and the idle time, FAULT and RESET before it)."""
    lines, allocations_before = [], 0
    for i, m in enumerate(maneuvers):
        s = summaries[i] if i < len(summaries) else None
        if s is None:
            lines.append(f"  {m['index']:>3} {m['controller']:<5} ended by {m['ended_by']:<7} NO SUMMARY")
            continue
        verdict = s["exit_reason"] + (f", FAULT: {s['trip_reason']}" if m["fault"] == "yes" else "")
        rmse = s["tracking"]["speed_rmse_rad_s"]
        lines.append(f"  {m['index']:>3} {m['controller']:<5} ended by {m['ended_by']:<4} {s['duration_s']:6.1f} s  "
                     f"{verdict:<20} overruns {s['overruns']:<6}  speed RMSE {rmse[0]:.4f}/{rmse[1]:.4f} "
                     f"rad/s  CAN {s['can']['frames']} frames  loop allocations +{s['loop_allocations'] - allocations_before}")
        allocations_before = s["loop_allocations"]
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--minutes", type=float, default=0.0)
    ap.add_argument("--daemon-exit", type=int, default=0)
    ap.add_argument("--resets", type=int, default=0)
    ap.add_argument("--start-failed", type=int, default=0, help="1: bench/soak.sh gave up a START")
    ap.add_argument("--warmup-s", type=float, default=60.0)
    ap.add_argument("--rss-growth-kib", type=float, default=1024.0)
    a = ap.parse_args()
    d = a.dir
    rows = load_samples(os.path.join(d, "samples.csv"))
    maneuvers = load_maneuvers(os.path.join(d, "maneuvers.tsv"))
    summaries = read_json_stream(os.path.join(d, "daemon.json"))
    channels = json.load(open(os.path.join(d, "channels.json")))["channels"]
    checks = []  # (name, passed, text)

    if not rows:
        print("soak: no samples")
        return 1
    warm = next((i for i, r in enumerate(rows) if r["t_s"] >= a.warmup_s and r["summaries"] >= 1), None)
    end = rows[-1]
    load = [r["load1"] for r in rows]
    print(f"velbench soak: {a.minutes:g} min asked, {end['t_s']:.0f} s sampled ({len(rows)} samples, {d})")
    print(f"load average (1 min) during the run: mean {sum(load) / len(load):.2f}, min {min(load):.2f}, "
          f"max {max(load):.2f} (2 CPUs here: {os.cpu_count()})")
    if warm is None:
        checks.append(("warm-up", False, f"no sample after {a.warmup_s:g} s and the first maneuver's summary"))
        after = rows
    else:
        w = rows[warm]
        after = rows[warm:]
        growth = max(r["rss_kib"] for r in after) - w["rss_kib"]
        print(f"RSS      warm-up {w['rss_kib']:.0f} KiB (t = {w['t_s']:.0f} s), end {end['rss_kib']:.0f} KiB, "
              f"max growth after warm-up {growth:.0f} KiB; whole run {span(rows, 'rss_kib')[0]}..{span(rows, 'rss_kib')[1]} KiB")
        print(f"VmSize   warm-up {w['vm_size_kib']:.0f} KiB, end {end['vm_size_kib']:.0f} KiB")
        checks.append(("RSS growth after warm-up", growth < a.rss_growth_kib,
                       f"{growth:.0f} KiB < {a.rss_growth_kib:g} KiB"))
    for key, name in (("fds", "open FDs"), ("threads", "threads")):
        lo, hi = span(after, key)
        all_lo, all_hi = span(rows, key)
        print(f"{name:<8} after warm-up {lo}..{hi}; whole run {all_lo}..{all_hi}")
        checks.append((f"{name} constant after warm-up", lo == hi, f"{lo}..{hi}"))

    steps = end["t_s"] * 1e4
    print(f"overruns {int(end['overruns'])} of the loop since the daemon started (about {steps:.3g} periods "
          f"of 100 us: {end['overruns'] / max(steps, 1) * 100:.3g} %); before warm-up "
          f"{int(rows[warm]['overruns']) if warm is not None else '-'}")
    total_gaps = sum(c["gaps"] for c in channels.values())
    total_lost = sum(c["lost"] for c in channels.values())
    print(f"LCM subscriber: {total_gaps} seq gaps ({total_lost} messages lost) over all channels")
    for name, c in channels.items():
        print(f"  {name:<20} {c['count']:>9} messages, {c['gaps']} gaps ({c['lost']} lost), {c['restarts']} restarts")

    finished = sum(1 for s in summaries if s["exit_reason"] in ("finished", "duration reached"))
    faults = sum(1 for m in maneuvers if m["fault"] == "yes")
    if summaries:
        print(f"velbenchd warnings (real-time set-up: SCHED_FIFO, CPU, mlockall): {summaries[0]['warnings'] or 'none'}")
    print(f"maneuvers: {len(maneuvers)} run ({finished} to their end, the others stopped), {len(summaries)} "
          f"summaries, {faults} ended in FAULT, {a.resets} RESETs")
    for line in maneuver_lines(maneuvers, summaries):
        print(line)
    allocations = max((s["loop_allocations"] for s in summaries), default=0)  # since the daemon started
    drives_path = os.path.join(d, "drives.json")
    if os.path.exists(drives_path) and os.path.getsize(drives_path) > 0:
        s = json.load(open(drives_path))
        trips = ", ".join(f"{t['t_s']:.1f} s" for t in s["trips"])
        print(f"drive-sim: {s['cycles']} cycles, {s['commands_lost']} command frames lost, "
              f"{s['watchdog_trips']} watchdog trips ({s['watchdog_s'] * 1e3:g} ms) at {trips or '-'} of its "
              f"{s['simulated_s']:.1f} s (one at its very end is the daemon's shutdown)")
    checks.append(("a summary per maneuver", len(summaries) == len(maneuvers), f"{len(summaries)} of {len(maneuvers)}"))
    checks.append(("every START accepted (or retried until the wheels were at rest)", a.start_failed == 0,
                   "gave up" if a.start_failed else f"{len(maneuvers)} started"))
    checks.append(("a maneuver ran to its end", finished >= 1, f"{finished}"))
    checks.append(("no allocation on the loop thread", allocations == 0, f"{allocations}"))
    checks.append(("velbenchd exit 0 after shutdown", a.daemon_exit == 0, f"exit {a.daemon_exit}"))

    print("checks:")
    for name, ok, text in checks:
        print(f"  {'PASS' if ok else 'FAIL'}  {name}: {text}")
    passed = all(ok for _, ok, _ in checks)
    print(f"soak: {'PASS' if passed else 'FAIL'}")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
