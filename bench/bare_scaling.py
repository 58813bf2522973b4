#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Do the cores scale without Dask? (docs/PERFORMANCE.md "Sweeps on Dask", quiet machine.)

Runs POINTS torque-inversion scenarios (LQI*, 10 s, seeds 1..POINTS) through velbench.run_scenario
in this process and prints the mean C++ run time (`wall_s`). Run one alone, then two at once:

    python3 bench/bare_scaling.py alone
    python3 bench/bare_scaling.py pairA & python3 bench/bare_scaling.py pairB & wait
"""
import statistics
import sys
import time

import velbench

POINTS = 300


def main():
    label = sys.argv[1] if len(sys.argv) > 1 else "run"
    cfg = velbench.load_bench_config()
    walls = []
    start = time.perf_counter()
    for i in range(POINTS):
        summary, _ = velbench.run_scenario("torque-inversion", config=cfg, controller="LQI*", seed=i + 1, record=False)
        walls.append(summary["wall_s"])
    print(f"{label}: mean run wall_s {1e3 * statistics.mean(walls):.2f} ms, loop {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
