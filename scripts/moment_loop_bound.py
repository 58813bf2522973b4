#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""How well eq. 4.30 can follow a replay's drive-moment reference on a perfect bench.

The moment loop of LQI* (ch. 4.3.8, eq. 4.30) is M* = k_FF M_ref + k_I,M int(M_ref - M_sum) dt.
On an ideal bench (M_sum = M* at once: no plant, no drive lag, no dead time) it is the filter
(k_FF s + k_I,M)/(s + k_I,M), a lag of about (1 - k_FF)/k_I,M at low frequency. This script runs
that filter on the reference column of a `velbench replay --bench vel --csv` file and prints Pearson
and RMSE against the reference next to the bench's own figures, and the extra traction work and
missing braking work that the lag costs at the hubs, so a moment or energy error can be split into
what the loop design costs and what the bench adds.

  velbench replay --bench vel --cycle wltc_class3b --csv run.csv --quiet
  scripts/moment_loop_bound.py run.csv [--k-ff 0.2] [--k-i 8 16 40] [--ratio 10]

--ratio converts wheel-level moments to motor level (i_g i_D; 10 for the default vehicle), as the
replay's summary reports the drive moment at motor level. Pearson does not depend on it.
"""
import argparse
import csv
import sys

import numpy as np


def pearson(x, y):
    return float(np.corrcoef(x, y)[0, 1])


def rmse(x, y):
    return float(np.sqrt(np.mean((np.asarray(x) - np.asarray(y)) ** 2)))


def work_kj(t, moment, omega):
    """Traction and braking work, kJ: M*omega summed separately by sign (rectangle rule)."""
    traction = braking = 0.0
    for k in range(len(t) - 1):
        p = moment[k] * omega[k] * (t[k + 1] - t[k])
        if p > 0:
            traction += p
        else:
            braking += p
    return traction / 1e3, braking / 1e3


def ideal_loop(t, ref, k_ff, k_i, substeps=20):
    """M* of eq. 4.30 with M_sum = M*, the reference linear between samples (explicit Euler on
    substeps of the sample interval; the integrator's time constant 1/k_i is >> the substep)."""
    out, integral = [], 0.0
    for k in range(len(ref)):
        out.append(k_ff * ref[k] + integral)
        if k + 1 == len(ref):
            break
        h = (t[k + 1] - t[k]) / substeps
        for j in range(substeps):
            r = ref[k] + (ref[k + 1] - ref[k]) * j / substeps
            integral += h * k_i * (r - (k_ff * r + integral))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--k-ff", type=float, default=0.2)
    ap.add_argument("--k-i", type=float, nargs="+", default=[8.0])
    ap.add_argument("--ratio", type=float, default=10.0)
    args = ap.parse_args()
    t, ref, bench, omega = [], [], [], []
    with open(args.csv, newline="") as f:
        for line, row in enumerate(csv.DictReader(f), start=2):
            try:
                t.append(float(row["t_s"]))
                ref.append(float(row["M_drive_ref_nm"]))
                bench.append(float(row["M_drive_bench_nm"]))
                omega.append(0.5 * (float(row["w_hub_fl_rad_s"]) + float(row["w_hub_fr_rad_s"])))
            except (KeyError, TypeError, ValueError) as e:
                print(f"{args.csv}:{line}: not a bench replay CSV row ({e})", file=sys.stderr)
                return 2
    if len(ref) < 2:
        print(f"{args.csv}: fewer than two samples", file=sys.stderr)
        return 2
    sigma = float(np.std(ref)) / args.ratio
    print(f"{args.csv}: {len(ref)} samples, reference sigma {sigma:.2f} N*m (motor level)")
    traction0, braking0 = work_kj(t, ref, omega)
    print(f"  {'case':<34} {'pearson':>9} {'RMSE N*m':>9} {'traction work':>14} {'braking work':>13}")
    print(f"  {'reference (street)':<34} {1.0:9.6f} {0.0:9.3f} {traction0:11.1f} kJ {braking0:10.1f} kJ")

    def row(label, m):
        traction, braking = work_kj(t, m, omega)
        print(f"  {label:<34} {pearson(ref, m):9.6f} {rmse(ref, m) / args.ratio:9.3f} "
              f"{traction - traction0:+11.1f} kJ {braking - braking0:+10.1f} kJ")

    row("bench (the replay)", bench)
    for k_i in args.k_i:
        row(f"ideal bench, k_FF {args.k_ff:g}, k_I,M {k_i:g}", ideal_loop(t, ref, args.k_ff, k_i))
    print("  (work: at the hubs' mean speed, M * omega summed by sign; for the cases, the excess over the reference)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
