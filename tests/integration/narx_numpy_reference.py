#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Spec ch5 §11 A2: the C++ NARX evaluator against an independent NumPy implementation of
eq. 5.4/5.5 (MathWorks form, mean-centred and scaled regressors) for random models with m = 19 and
n in {1, 10, 50}, free run and one step: max abs error <= 1e-12. The model files are written here
(from the format description in include/velbench/narx/narx_model.hpp, FNV-1a checksum included),
so the file reader is checked too. Exit 77 (ctest: skipped) without numpy.

  narx_numpy_reference.py --tool build/.../narx_reference_tool --dir WORKDIR
"""
import argparse
import os
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    print("numpy not installed: skipped")
    sys.exit(77)

M = 19
NAMES = ([f"vx_m_s[t-{k}]" for k in range(5)] + [f"pedal_pct[t-{k}]" for k in range(5)] +
         [f"omega_rad_s[t-{k}]" for k in range(5)] + [f"me_nm[t-{k}]" for k in range(1, 5)])


def fnv1a64(data: bytes) -> int:
    h = 0xcbf29ce484222325
    for b in data:
        h ^= b
        h = (h * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def write_model(path, mean, scale, y0, lin, s, c, d):
    nums = lambda v: " ".join(repr(float(x)) for x in v)
    lines = ["velbench-narx 1", "sample_period_s 0.01",
             "input vx m/s vehicle_speed", "input pedal % accelerator_pedal_0_100",
             "input omega rad/s mean_driven_wheel_speed", "output me N*m motor_moment",
             "initial_history first_sample_hold", "regressors 19 " + " ".join(NAMES),
             "description numpy reference", "mean " + nums(mean), "scale " + nums(scale),
             "y0 " + repr(float(y0)), "linear " + nums(lin), f"units {len(d)}"]
    for i in range(len(d)):
        lines.append(f"unit {i} {float(c[i])!r} {float(d[i])!r} " + nums(s[i]))
    body = ("\n".join(lines) + "\n").encode()
    with open(path, "wb") as f:
        f.write(body + f"checksum fnv1a64 {fnv1a64(body):016x}\n".encode())


def logistic(z):
    # The same overflow-safe form as the C++ (exponent never positive).
    out = np.empty_like(z)
    pos = z >= 0
    out[pos] = 1.0 / (1.0 + np.exp(-z[pos]))
    e = np.exp(z[~pos])
    out[~pos] = e / (1.0 + e)
    return out


def simulate(mean, scale, y0, lin, s, c, d, vx, sd, w, me, one_step):
    n = len(vx)
    out = np.zeros(n)
    inv = 1.0 / scale
    for t in range(n):
        r = np.zeros(M)
        for k in range(5):  # first-sample hold
            i = max(t - k, 0)
            r[k], r[5 + k], r[10 + k] = vx[i], sd[i], w[i]
        for k in range(1, 5):
            i = t - k
            if i < 0:
                r[14 + k] = me[0]
            else:
                r[14 + k] = me[i] if one_step else out[i]
        z = (r - mean) * inv
        out[t] = y0 + lin @ z + d @ logistic(s @ z + c)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--dir", required=True)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    rng = np.random.default_rng(20240507)
    worst = 0.0
    for units in (1, 10, 50):
        mean = rng.uniform(-20, 20, M)
        scale = rng.uniform(0.5, 40, M)
        lin = rng.uniform(-1, 1, M)
        lin[15:] = rng.uniform(-0.05, 0.05, 4) * scale[15:]  # contractive feedback: bounded free run
        y0 = rng.uniform(-5, 5)
        s = rng.uniform(-1, 1, (units, M))
        c = rng.uniform(-1, 1, units)
        d = rng.uniform(-10, 10, units)
        n = 400
        t = np.arange(n) * 0.01
        vx, sd, w = rng.uniform(0, 35, n), rng.uniform(0, 100, n), rng.uniform(0, 120, n)
        me = rng.uniform(-50, 200, n)
        model = os.path.join(a.dir, f"random_{units}.narx")
        data = os.path.join(a.dir, f"random_{units}.csv")
        out = os.path.join(a.dir, f"random_{units}_cpp.csv")
        write_model(model, mean, scale, y0, lin, s, c, d)
        with open(data, "w") as f:
            f.write("t_s,vx_m_s,pedal_pct,omega_rad_s,me_nm\n")
            for k in range(n):
                f.write(",".join(repr(float(x)) for x in (t[k], vx[k], sd[k], w[k], me[k])) + "\n")
        subprocess.run([a.tool, model, data, out], check=True)
        cpp = np.genfromtxt(out, delimiter=",", names=True)
        for mode, one in (("free_run", False), ("one_step", True)):
            ref = simulate(mean, scale, y0, lin, s, c, d, vx, sd, w, me, one)
            err = float(np.max(np.abs(cpp[mode] - ref)))
            worst = max(worst, err)
            print(f"n = {units:2d} {mode:8s}: max |C++ - NumPy| = {err:.3e} (outputs up to {np.max(np.abs(ref)):.1f} N*m)")
            if not err <= 1e-12:
                print("FAIL: above 1e-12 (spec §11 A2)")
                return 1
    print(f"ok: worst {worst:.3e} <= 1e-12")
    return 0


if __name__ == "__main__":
    sys.exit(main())
