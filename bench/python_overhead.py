#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Python binding call overhead (docs/PERFORMANCE.md "Python binding overhead"): a 10 s scenario
(torque-inversion, LQI*, seed 1, the 1 kHz record of 22 columns) run from Python and by the CLI in
the same run, alternating, `--reps` times each after one warm-up of each:

  cli        `velbench scenario torque-inversion --json`: its own timing, the summary's wall_s
             (the simulation alone, as the CLI measures it), and the process's wall time;
  python     velbench.run_scenario("torque-inversion", config=cfg): the call's wall time around
             it (time.perf_counter) and the summary's wall_s of the same call;
  python+cfg the same with the configuration loaded inside the call (config=None);
  no record  run_scenario(..., config=cfg, record=False): no series (the sweeps' case).

Reported as medians: the call's overhead over the run it makes (call - its own wall_s: argument
conversion, the GIL release, BenchSetup and the controllers' design, the summary dict, the numpy
views), and the call against the CLI's own timing (call / CLI wall_s).

    python3 bench/python_overhead.py [--reps 21] [--cli build/release/velbench] [--json]
"""
import argparse
import json
import os
import statistics
import subprocess
import time

import velbench

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cli_run(cli):
    start = time.perf_counter()
    out = subprocess.run([cli, "scenario", "torque-inversion", "--json", "--quiet"], capture_output=True,
                         text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout)["wall_s"], time.perf_counter() - start


def python_run(cfg, record=True):
    start = time.perf_counter()
    summary, series = velbench.run_scenario("torque-inversion", config=cfg, record=record)
    call = time.perf_counter() - start
    assert summary["duration_s"] == 10.0 and len(series.get("t_s", ())) == (10000 if record else 0)
    return summary["wall_s"], call


def measure(reps, cli):
    cfg = velbench.load_bench_config()
    cli_run(cli), python_run(cfg), python_run(None)  # warm-up: page cache, first-touch allocations
    rows = {"cli_wall_s": [], "cli_process_s": [], "py_wall_s": [], "py_call_s": [], "py_cfg_wall_s": [],
            "py_cfg_call_s": [], "py_norec_wall_s": [], "py_norec_call_s": []}
    for _ in range(reps):
        wall, process = cli_run(cli)
        rows["cli_wall_s"].append(wall)
        rows["cli_process_s"].append(process)
        wall, call = python_run(cfg)
        rows["py_wall_s"].append(wall)
        rows["py_call_s"].append(call)
        wall, call = python_run(None)
        rows["py_cfg_wall_s"].append(wall)
        rows["py_cfg_call_s"].append(call)
        wall, call = python_run(cfg, record=False)
        rows["py_norec_wall_s"].append(wall)
        rows["py_norec_call_s"].append(call)
    med = {k: statistics.median(v) for k, v in rows.items()}
    med["py_overhead_s"] = statistics.median(c - w for c, w in zip(rows["py_call_s"], rows["py_wall_s"]))
    med["py_cfg_overhead_s"] = statistics.median(c - w for c, w in zip(rows["py_cfg_call_s"], rows["py_cfg_wall_s"]))
    med["py_norec_overhead_s"] = statistics.median(
        c - w for c, w in zip(rows["py_norec_call_s"], rows["py_norec_wall_s"]))
    med["py_call_over_cli_wall"] = med["py_call_s"] / med["cli_wall_s"]
    med["reps"] = reps
    return med


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=21)
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "release", "velbench"))
    parser.add_argument("--json", action="store_true", help="print the medians as JSON")
    args = parser.parse_args()
    m = measure(args.reps, args.cli)
    if args.json:
        print(json.dumps(m, indent=2))
        return
    ms = lambda s: f"{1e3 * s:8.2f} ms"  # noqa: E731
    print(f"torque-inversion (10 s simulated, 10 kHz loop, 1 kHz record), median of {args.reps}:")
    print(f"  CLI's own timing (wall_s)                  {ms(m['cli_wall_s'])}")
    print(f"  CLI process (start to exit)                {ms(m['cli_process_s'])}")
    print(f"  Python run_scenario(config=cfg): wall_s    {ms(m['py_wall_s'])}, call {ms(m['py_call_s'])}")
    print(f"    overhead over its own run (call-wall_s)  {ms(m['py_overhead_s'])}")
    print(f"  Python run_scenario(): wall_s              {ms(m['py_cfg_wall_s'])}, call {ms(m['py_cfg_call_s'])}")
    print(f"    overhead with the config load            {ms(m['py_cfg_overhead_s'])}")
    print(f"  Python run_scenario(record=False): call     {ms(m['py_norec_call_s'])}, "
          f"overhead {ms(m['py_norec_overhead_s'])}")
    print(f"  Python call / CLI wall_s                   {m['py_call_over_cli_wall']:.3f}")


if __name__ == "__main__":
    main()
