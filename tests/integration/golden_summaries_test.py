#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Golden --json summaries of the main commands, compared field by field (CONTRIBUTING.md: results
stay bit for bit across refactors). Wall times and the version are left out of the comparison.

  golden_summaries_test.py --cli build/release/velbench            compare (ctest)
  golden_summaries_test.py --cli build/release/velbench --update   rewrite tests/golden/summaries/
A run whose figures change on purpose regenerates the files in the same commit and says why.
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GOLDEN = os.path.join(ROOT, "tests", "golden", "summaries")
IGNORED = {"wall_s", "street_wall_s", "version"}

# name -> arguments of `velbench` (each prints one JSON summary on stdout)
RUNS = {
    "replay_vel_l1_example": ["replay", "--bench", "vel", "--level", "1", "--maneuver", "config/maneuvers/example_launch.csv",
                              "--pedal-log", "config/maneuvers/example_pedal.log"],
    "replay_vel_l2_wltc3b": ["replay", "--bench", "vel", "--level", "2", "--cycle", "wltc_class3b"],
    "replay_vel_l3_wltc3b": ["replay", "--bench", "vel", "--level", "3", "--narx", "config/narx/virtual_vcu.narx",
                             "--cycle", "wltc_class3b"],
    "replay_street_backward_wltc3b": ["replay", "--model", "street", "--cycle", "wltc_class3b"],
    "replay_street_forward_wltc3b": ["replay", "--model", "street", "--mode", "forward", "--cycle", "wltc_class3b"],
    "replay_street_backward_nedc": ["replay", "--model", "street", "--cycle", "nedc"],
    "replay_roller_nedc": ["replay", "--bench", "roller", "--cycle", "nedc"],
}
for scenario in ["speed-ramp", "torque-inversion", "torque-inversion-ideal", "disturbance-levels", "noise",
                 "delay-sweep", "param-uncertainty", "two-wheel", "mismatch"]:
    RUNS["scenario_" + scenario] = ["scenario", scenario, "--controller", "LQI*"]


def flatten(value, path=""):
    if isinstance(value, dict):
        for key, item in value.items():
            if key not in IGNORED:
                yield from flatten(item, f"{path}.{key}" if path else key)
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from flatten(item, f"{path}[{i}]")
    else:
        yield path, value


def run(cli, args):
    proc = subprocess.run([cli] + args + ["--json", "--quiet"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    if proc.returncode not in (0, 4):  # the mismatch scenario trips by design (exit 4)
        raise RuntimeError(f"velbench {' '.join(args)}: exit {proc.returncode}\n{proc.stderr}")
    return json.loads(proc.stdout)


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b and type(a) is type(b)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--update", action="store_true")
    o = parser.parse_args()
    failures = 0
    for name, args in RUNS.items():
        got = run(o.cli, args)
        path = os.path.join(GOLDEN, name + ".json")
        if o.update:
            with open(path, "w") as f:
                json.dump(got, f, indent=1, sort_keys=True)
                f.write("\n")
            continue
        with open(path) as f:
            want = dict(flatten(json.load(f)))
        have = dict(flatten(got))
        diffs = [(k, want.get(k, "<missing>"), have.get(k, "<missing>")) for k in sorted(set(want) | set(have))
                 if not same(want.get(k), have.get(k))]
        print(f"{name}: {'identical' if not diffs else f'{len(diffs)} fields differ'} ({len(want)} fields)")
        for k, w, h in diffs[:20]:
            print(f"    {k}: golden {w!r}, now {h!r}")
        failures += bool(diffs)
    if not o.update:
        print(f"{len(RUNS) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
