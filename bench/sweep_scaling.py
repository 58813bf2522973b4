#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Sweep scaling (docs/PERFORMANCE.md "Sweeps on Dask"): a torque-inversion Monte Carlo of
`--points` points (default 1000; LQI*, 10 s scenario, K_Ax and the powertrain inertias drawn)
run three ways, one after the other, in each of `--rounds` rounds (default 3):

  bare      the points one after the other in this process, no Dask: run_sweep_point's own C++
            wall time (`wall_s`: configuration, design, simulation) and the loop's time around it;
  1 worker  an embedded LocalCluster (velbench.sweep.runner.connect) with one worker process;
  2 workers the same with two.

Reported a round: the sweep's wall time from the first submission to the last row (the
cluster's start apart), the per-point overhead of the sweep against the same round's bare C++ run,
  overhead = (workers * T_sweep / points - mean bare wall_s) / mean bare wall_s,
the parallel efficiency T_1 / (2 T_2), and Dask's own cost a task on the same cluster (as many
tasks that do nothing, wall time per task); the verdict is on the median over the rounds. This
machine's cores have run the same code at two speeds that switched within seconds (the C++ run
took ~15 or ~26 ms on 2026-12-18 at 05:30; docs/PERFORMANCE.md), so a round is three runs in the
same minute and the median of several rounds is the figure, with each round printed beside it.
Targets (issue 18): efficiency >= 85 %, overhead <= 5 %.

    python3 bench/sweep_scaling.py [--points 1000] [--rounds 3] [--json]
"""
import argparse
import json
import os
import resource
import statistics
import sys
import tempfile
import time

SPEC = """\
study: scenario
scenario: torque-inversion
controllers: [LQI*]
seed: 2024
set:
  control.design_plant.J_Ax_kgm2: 3.7e-4
  control.design_plant.J_g_kgm2: 0.0524
  control.design_plant.K_Ax_nm_per_rad: 7700
  limits.machine_moment_nm: 1.0e6
  limits.drive_moment_nm: 1.0e6
monte_carlo:
  draws: {points}
  parameters:
    plant.J_Ax_kgm2: {{distribution: uniform, from: 0.5, to: 1.5, scale: true}}
    plant.J_g_kgm2: {{distribution: uniform, from: 0.5, to: 1.5, scale: true}}
    plant.K_Ax_nm_per_rad: {{distribution: uniform, from: 0.5, to: 1.5, scale: true}}
metric: peak_error_after_event_rad_s
"""


class Rows:
    """A result sink that keeps the rows in memory (the benchmark times Dask, not Parquet)."""

    def __init__(self):
        self.rows = []

    def add(self, row):
        self.rows.append(row)

    def flush(self):
        pass


def bare(points):
    from velbench._velbench import run_sweep_point

    walls = []
    start = time.perf_counter()
    for p in points:
        walls.append(run_sweep_point(p)["wall_s"])
    return time.perf_counter() - start, walls


def _noop(i):
    return {"i": i}


def noop_cost(client, n):
    """Dask's own wall time a task on this cluster: `n` tasks that do nothing, same pattern."""
    from dask.distributed import as_completed

    start = time.perf_counter()
    futures = client.map(_noop, range(n), pure=False)
    for batch in as_completed(futures).batches():
        client.gather(batch)
    return (time.perf_counter() - start) / n


def on_dask(points, workers):
    from velbench.sweep.runner import connect, run_points

    load = os.getloadavg()[0]
    start = time.perf_counter()
    client, cluster = connect(None, workers)
    started = time.perf_counter() - start
    try:
        rows = Rows()
        cpu = resource.getrusage(resource.RUSAGE_SELF)
        start = time.perf_counter()
        failed = run_points(client, points, rows, quiet=True)
        wall = time.perf_counter() - start
        used = resource.getrusage(resource.RUSAGE_SELF)
        # the client and the embedded scheduler run in this process: their CPU time per point
        scheduler_cpu = (used.ru_utime - cpu.ru_utime) + (used.ru_stime - cpu.ru_stime)
        noop_s = noop_cost(client, len(points))
    finally:
        client.close()
        cluster.close()
    assert failed == 0 and len(rows.rows) == len(points)
    return {"workers": workers, "startup_s": started, "wall_s": wall,
            "cxx_mean_s": statistics.mean(r["wall_s"] for r in rows.rows),
            "task_mean_s": statistics.mean(r["task_s"] for r in rows.rows),
            "cpu_mean_s": statistics.mean(r["cpu_s"] for r in rows.rows),
            "scheduler_cpu_per_point_s": scheduler_cpu / len(points), "load_before": load,
            "noop_task_s": noop_s}


def one_round(points):
    bare_loop_s, walls = bare(points)
    cxx = statistics.mean(walls)
    runs = [on_dask(points, 1), on_dask(points, 2)]
    for r in runs:
        r["per_point_s"] = r["workers"] * r["wall_s"] / len(points)
        r["overhead"] = (r["per_point_s"] - cxx) / cxx
        # against the CPU time of the same tasks' C++ runs: the host's speed of the minute cancels
        r["overhead_cpu"] = (r["per_point_s"] - r["cpu_mean_s"]) / r["cpu_mean_s"]
    return {
        "bare_loop_s": bare_loop_s, "bare_cxx_mean_s": cxx, "bare_cxx_median_s": statistics.median(walls),
        "bare_binding_overhead": (bare_loop_s / len(points) - cxx) / cxx,
        "runs": runs, "efficiency": runs[0]["wall_s"] / (2 * runs[1]["wall_s"]),
        "efficiency_cpu": (runs[0]["wall_s"] / runs[0]["cpu_mean_s"]) / (2 * runs[1]["wall_s"] / runs[1]["cpu_mean_s"]),
    }


def print_round(i, r):
    print(f"round {i}: bare {r['bare_loop_s']:.2f} s, C++ run {1e3 * r['bare_cxx_mean_s']:.2f} ms a point "
          f"(median {1e3 * r['bare_cxx_median_s']:.2f} ms; binding call {100 * r['bare_binding_overhead']:+.2f} %)")
    print("| workers | cluster start | sweep wall | per point x workers | C++ run on the worker (CPU) | overhead "
          "| overhead against the C++ CPU | client+scheduler CPU a point | no-op task | load before |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for w in r["runs"]:
        print(f"| {w['workers']} | {w['startup_s']:.2f} s | {w['wall_s']:.2f} s | {1e3 * w['per_point_s']:.2f} ms | "
              f"{1e3 * w['cxx_mean_s']:.2f} ms ({1e3 * w['cpu_mean_s']:.2f} ms) | {100 * w['overhead']:+.2f} % | "
              f"{100 * w['overhead_cpu']:+.2f} % | "
              f"{1e3 * w['scheduler_cpu_per_point_s']:.2f} ms | {1e3 * w['noop_task_s']:.2f} ms | "
              f"{w['load_before']:.2f} |")
    print(f"parallel efficiency 1 -> 2 workers: {100 * r['efficiency']:.1f} % "
          f"(against the C++ CPU: {100 * r['efficiency_cpu']:.1f} %)", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--rounds", type=int, default=3, help="bare, 1 and 2 workers this many times")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    from velbench._velbench import expand_sweep, load_sweep_spec

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scaling.yaml")
        with open(path, "w") as f:
            f.write(SPEC.format(points=args.points))
        points = expand_sweep(load_sweep_spec(path))
    if not args.json:
        print(f"{len(points)} points of torque-inversion (10 s, LQI*), {os.cpu_count()} cores, {args.rounds} rounds")
    rounds = []
    for i in range(1, args.rounds + 1):
        rounds.append(one_round(points))
        if not args.json:
            print_round(i, rounds[-1])
    median = {
        "efficiency": statistics.median(r["efficiency"] for r in rounds),
        "overhead_1_worker": statistics.median(r["runs"][0]["overhead"] for r in rounds),
        "overhead_2_workers": statistics.median(r["runs"][1]["overhead"] for r in rounds),
        "efficiency_cpu": statistics.median(r["efficiency_cpu"] for r in rounds),
        "overhead_cpu_1_worker": statistics.median(r["runs"][0]["overhead_cpu"] for r in rounds),
    }
    if args.json:
        print(json.dumps({"points": len(points), "cores": os.cpu_count(), "rounds": rounds, "median": median}, indent=2))
        return 0
    ok = median["efficiency"] >= 0.85 and median["overhead_1_worker"] <= 0.05
    print(f"median of {len(rounds)} rounds: efficiency {100 * median['efficiency']:.1f} % (target >= 85 %), "
          f"overhead 1 worker {100 * median['overhead_1_worker']:+.2f} % (target <= 5 %), "
          f"2 workers {100 * median['overhead_2_workers']:+.2f} %: {'PASS' if ok else 'FAIL'}")
    ok = median["efficiency_cpu"] >= 0.85 and median["overhead_cpu_1_worker"] <= 0.05
    print(f"against the C++ CPU time of the same tasks: efficiency {100 * median['efficiency_cpu']:.1f} %, "
          f"overhead 1 worker {100 * median['overhead_cpu_1_worker']:+.2f} %: {'PASS' if ok else 'FAIL'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
