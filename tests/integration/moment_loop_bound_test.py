#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""scripts/moment_loop_bound.py: its eq. 4.30 filter against the closed form, and bad input.

On a ramp M_ref = a t the ideal loop (k_FF s + k_I)/(s + k_I) settles to the error
a (1 - k_FF)/k_I (ch. 4.3.8, eq. 4.30 with M_sum = M*); a constant reference is followed
without steady-state error (spec ch5 §11 D1). A CSV without the replay's columns is an error
naming file and line.
"""
import importlib.util
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "moment_loop_bound.py")
spec = importlib.util.spec_from_file_location("moment_loop_bound", SCRIPT)
mlb = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mlb)


def main() -> int:
    t = [0.01 * k for k in range(1001)]  # 10 s at 100 Hz
    a, k_ff, k_i = 30.0, 0.2, 8.0
    out = mlb.ideal_loop(t, [a * x for x in t], k_ff, k_i)
    want = a * (1 - k_ff) / k_i
    got = a * t[-1] - out[-1]
    if abs(got - want) > 1e-3 * want:
        print(f"FAIL: ramp error {got:.6f}, closed form {want:.6f}")
        return 1
    step = mlb.ideal_loop(t, [50.0] * len(t), k_ff, k_i)
    if abs(step[-1] - 50.0) > 1e-6 or abs(step[0] - k_ff * 50.0) > 1e-12:
        print(f"FAIL: constant reference: M* starts {step[0]}, ends {step[-1]}, want 10 then 50")
        return 1
    with tempfile.TemporaryDirectory() as d:
        bad = os.path.join(d, "bad.csv")
        with open(bad, "w") as f:
            f.write("t_s,M_drive_ref_nm,M_drive_bench_nm,w_hub_fl_rad_s,w_hub_fr_rad_s\n0,1,1,0,0\n0.01,x,1,0,0\n")
        r = subprocess.run([sys.executable, SCRIPT, bad], capture_output=True, text=True)
        if r.returncode != 2 or f"{bad}:3:" not in r.stderr:
            print(f"FAIL: bad CSV gave exit {r.returncode}, stderr {r.stderr!r}")
            return 1
    print(f"OK: ramp error {got:.6f} = a(1-k_FF)/k_I,M {want:.6f}; constant reference followed; bad line named")
    return 0


if __name__ == "__main__":
    sys.exit(main())
