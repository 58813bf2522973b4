#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Integration test of scripts/replay_report.py (run: python3 tests/integration/replay_report_test.py).

Writes synthetic replay CSVs (60 s at 100 Hz, all columns; a truncated run without SOC columns and
with the current `velbench replay` column names; header-only, one-row) and summaries into a temp
directory, runs the script through subprocess and checks exit codes, the embedded PNG count, the
metric values and the notes on the page. Standard library + numpy only. Exit 1 on any failure.
"""
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "replay_report.py"
IMG = '<img src="data:image/png;base64,'

FULL_COLUMNS = ["t_s", "speed_m_s", "pedal", "w_ref_fl_rad_s", "w_ref_fr_rad_s", "w_hub_fl_rad_s",
                "w_hub_fr_rad_s", "M_drive_ref_nm", "M_drive_bench_nm", "M_hub_sum_nm", "M_brake_nm",
                "M_machine_fl_nm", "M_machine_fr_nm", "P_street_w", "P_bench_w", "soc_street", "soc_bench"]

failures = []
checks = 0


def check(cond, what):
    global checks
    checks += 1
    print(("  ok   " if cond else "  FAIL ") + what)
    if not cond:
        failures.append(what)


def synthetic(duration_s, rate_hz=100.0, spike_at_s=None, seed=1):
    """Sinusoid wheel speeds with a small lag and noise; returns dict column -> array."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(duration_s * rate_hz))) / rate_hz
    r_dyn = 0.3
    w_ref = 40.0 + 30.0 * np.sin(2 * np.pi * t / 20.0)
    w_fl = w_ref + 0.05 * np.sin(2 * np.pi * t / 3.0) + 0.01 * rng.standard_normal(t.size)
    w_fr = w_ref - 0.04 * np.sin(2 * np.pi * t / 4.0) + 0.01 * rng.standard_normal(t.size)
    if spike_at_s is not None:
        k = int(round(spike_at_s * rate_hz))
        w_fr[k] += 1.5  # the zoom must find this one
    m_ref = 300.0 * np.cos(2 * np.pi * t / 20.0)
    m_bench = m_ref + 2.0 * rng.standard_normal(t.size)
    m_brake = np.where(m_ref < -150.0, 200.0, 0.0)
    p_street = m_ref * w_ref
    p_bench = m_bench * 0.5 * (w_fl + w_fr)
    soc_street = 0.8 - np.cumsum(p_street) / rate_hz / 1.8e8
    soc_bench = 0.8 - np.cumsum(p_bench) / rate_hz / 1.8e8
    return {
        "t_s": t, "speed_m_s": w_ref * r_dyn, "pedal": np.clip(m_ref / 400.0, 0.0, 1.0),
        "w_ref_fl_rad_s": w_ref, "w_ref_fr_rad_s": w_ref, "w_hub_fl_rad_s": w_fl, "w_hub_fr_rad_s": w_fr,
        "M_drive_ref_nm": m_ref, "M_drive_bench_nm": m_bench, "M_hub_sum_nm": m_bench - m_brake,
        "M_brake_nm": m_brake, "M_machine_fl_nm": -0.5 * m_bench, "M_machine_fr_nm": -0.5 * m_bench,
        "P_street_w": p_street, "P_bench_w": p_bench, "soc_street": soc_street, "soc_bench": soc_bench,
    }


def write_csv(path, cols, names):
    data = np.column_stack([cols[n] for n in names]) if len(cols["t_s"]) else np.zeros((0, len(names)))
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        if data.size:
            np.savetxt(f, data, delimiter=",", fmt="%.10g")


def metrics_of(cols):
    def m(a, b):
        return {"pearson": float(np.corrcoef(a, b)[0, 1]), "rmse": float(np.sqrt(np.mean((a - b) ** 2)))}
    return {
        "wheel_speed_fl": m(cols["w_ref_fl_rad_s"], cols["w_hub_fl_rad_s"]),
        "wheel_speed_fr": m(cols["w_ref_fr_rad_s"], cols["w_hub_fr_rad_s"]),
        "drive_moment": m(cols["M_drive_ref_nm"] / 9.0, cols["M_drive_bench_nm"] / 9.0),
        "mech_power": m(cols["P_street_w"], cols["P_bench_w"]),
    }


def run(*args):
    p = subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def main():
    print(f"replay_report_test: {SCRIPT}")
    with tempfile.TemporaryDirectory(prefix="replay_report_test_") as tmp:
        tmp = Path(tmp)

        # 1. Full run: all columns, targets (wheel speeds pass, drive moment fails), PNG directory.
        print("[full 60 s run, all columns, targets, --png-dir]")
        cols = synthetic(60.0, spike_at_s=37.25)
        write_csv(tmp / "full.csv", cols, FULL_COLUMNS)
        metrics = metrics_of(cols)
        summary = {
            "cycle": "synthetic_sine", "vehicle": "Test <EV> & co", "level": 2, "controller": "LQI*",
            "steps": 600000, "wall_s": 0.25, "duration_s": 60.0, "interrupted": False, "tripped": False,
            "version": "9.8.7-test",
            "metrics": metrics,
            "energy": {"street_j": 3.6e6, "bench_j": 3.618e6, "diff_pct": 0.5},
            "targets": {"wheel_speed_fl": {"pearson_min": 0.999, "rmse_max": 1.0},
                        "wheel_speed_fr": {"pearson_min": 0.999, "rmse_max": 1.0},
                        "drive_moment": {"pearson_min": 0.9999999, "rmse_max": 0.001},
                        "energy": {"diff_pct_max": 1.0}},
        }
        (tmp / "full.json").write_text(json.dumps(summary))
        rc, out, err = run(tmp / "full.csv", "--summary", tmp / "full.json", "-o", tmp / "full.html",
                           "--png-dir", tmp / "png", "--title", "Synthetic <check>")
        check(rc == 0, f"exit 0 (got {rc}; stderr: {err.strip()[:300]})")
        html = (tmp / "full.html").read_text(encoding="utf-8") if (tmp / "full.html").exists() else ""
        check(bool(html), "full.html written")
        check(html.count(IMG) == 6, f"6 embedded PNG plots (found {html.count(IMG)})")
        for key, m in metrics.items():
            check(f"{m['pearson']:.7f}" in html, f"{key} Pearson {m['pearson']:.7f} on the page")
            check(repr(m["pearson"]) in html and repr(m["rmse"]) in html, f"{key} exact values (tooltips) on the page")
        check("LQI*" in html and "synthetic_sine" in html, "controller and cycle in the facts table")
        check("Test &lt;EV&gt; &amp; co" in html, "vehicle name HTML-escaped")
        check("Synthetic &lt;check&gt;" in html, "--title used and escaped")
        check("run by velbench 9.8.7-test</p>" in html, "the summary's velbench version in the header")
        check("240×" in html or "240× real time" in html, "real-time factor 60 s / 0.25 s = 240×")
        check(html.count('class="pass"') >= 3, "PASS cells for wheel speeds and energy")
        check(html.count('<td class="fail">FAIL</td>') == 1, "one FAIL cell (drive moment)")
        check("1.0000 kWh" in html and "1005.0 Wh" in html and "+0.500 %" in html, "energy table kWh / Wh / %")
        check("37.25" in html, "largest speed error located at t = 37.25 s (zoom)")
        check("skipped" not in html, "no plot skipped")
        check("http://" not in html and "https://" not in html and "<link" not in html and "<script" not in html,
              "self-contained: no external resources")
        check(len(html.encode()) < 3_000_000, f"HTML size {len(html.encode()) / 1e6:.2f} MB < 3 MB")
        pngs = sorted((tmp / "png").glob("*.png")) if (tmp / "png").is_dir() else []
        check(len(pngs) == 6 and all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs),
              f"--png-dir holds 6 PNG files (found {len(pngs)})")

        # 2. Truncated / interrupted run with the current velbench column names and no SOC columns.
        print("[truncated run, velbench column names, missing SOC columns, interrupted + tripped]")
        cols = synthetic(23.47, seed=2)
        legacy = {"t_s": cols["t_s"], "w_ref_rad_s": cols["w_ref_fl_rad_s"],
                  "w_hub_left_rad_s": cols["w_hub_fl_rad_s"], "w_hub_right_rad_s": cols["w_hub_fr_rad_s"],
                  "M_drive_ref_nm": cols["M_drive_ref_nm"], "M_drive_cmd_nm": cols["M_drive_bench_nm"],
                  "M_hub_sum_nm": cols["M_hub_sum_nm"], "M_brake_nm": cols["M_brake_nm"],
                  "P_street_w": cols["P_street_w"], "P_bench_w": cols["P_bench_w"],
                  "extra_column": np.ones_like(cols["t_s"])}
        write_csv(tmp / "trunc.csv", legacy, list(legacy))
        with open(tmp / "trunc.csv", "a") as f:
            f.write("23.47,70.1,70")  # a run killed mid-row: incomplete last line, no newline
        (tmp / "trunc.json").write_text(json.dumps({"cycle": "wltc_class3b", "duration_s": 60.0, "interrupted": True,
                                                    "tripped": True, "trip_reason": "overspeed",
                                                    "metrics": {"wheel_speed_fl": {"pearson": 0.987654321}}}))
        rc, out, err = run(tmp / "trunc.csv", "--summary", tmp / "trunc.json", "-o", tmp / "trunc.html")
        check(rc == 0, f"exit 0 (got {rc}; stderr: {err.strip()[:300]})")
        html = (tmp / "trunc.html").read_text(encoding="utf-8") if (tmp / "trunc.html").exists() else ""
        check(html.count(IMG) == 5, f"5 embedded PNG plots, SOC skipped (found {html.count(IMG)})")
        check("soc_street" in html and "skipped" in html, "note for the skipped SOC plot")
        check("0.9876543" in html, "partial metrics shown")
        check('class="flag"' in html and "overspeed" in html, "interrupted / tripped flagged in red")
        check("truncated" in html, "CSV shorter than the summary duration noted")
        check("w_ref_rad_s" in html, "column aliases noted")
        check("1 malformed CSV line(s) skipped" in html, "incomplete last CSV line skipped and noted")
        check("2\u2009347 rows" in html, "2 347 complete rows read")

        # 3. No summary at all (optional), extra columns only partly known.
        print("[no --summary, default output name]")
        rc, out, err = run(tmp / "trunc.csv")
        check(rc == 0 and (tmp / "trunc.html").exists(), f"exit 0 without --summary, default output (rc {rc})")

        # 4. Unusable inputs: exit 2 with a clear message.
        print("[unusable inputs]")
        write_csv(tmp / "empty.csv", {"t_s": np.zeros(0)}, FULL_COLUMNS)
        rc, out, err = run(tmp / "empty.csv", "--summary", tmp / "full.json", "-o", tmp / "empty.html")
        check(rc == 2 and "no data rows" in err, f"header-only CSV: exit 2 + message (rc {rc}, {err.strip()!r})")
        check(not (tmp / "empty.html").exists(), "no HTML written for the header-only CSV")
        (tmp / "zero.csv").write_text("")
        rc, out, err = run(tmp / "zero.csv", "-o", tmp / "zero.html")
        check(rc == 2 and "empty" in err, f"0-byte CSV: exit 2 + message (rc {rc}, {err.strip()!r})")
        one = synthetic(0.01)
        write_csv(tmp / "one.csv", one, FULL_COLUMNS)
        rc, out, err = run(tmp / "one.csv", "-o", tmp / "one.html")
        check(rc == 2 and "1 data row" in err, f"one-row CSV: exit 2 + message (rc {rc}, {err.strip()!r})")
        rc, out, err = run(tmp / "missing.csv", "--summary", tmp / "full.json", "-o", tmp / "m.html")
        check(rc == 2 and "cannot read CSV" in err and "missing.csv" in err,
              f"missing CSV: exit 2 + message (rc {rc}, {err.strip()!r})")
        rc, out, err = run(tmp / "full.csv", "--summary", tmp / "missing.json", "-o", tmp / "m.html")
        check(rc == 2 and "cannot read summary" in err, f"missing summary: exit 2 + message (rc {rc}, {err.strip()!r})")
        (tmp / "bad.json").write_text("{not json")
        rc, out, err = run(tmp / "full.csv", "--summary", tmp / "bad.json", "-o", tmp / "m.html")
        check(rc == 2 and "not valid JSON" in err, f"invalid summary JSON: exit 2 + message (rc {rc})")

    print(f"replay_report_test: {checks - len(failures)} of {checks} checks passed")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
