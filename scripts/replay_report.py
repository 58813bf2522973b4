#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Turn a bench replay (100 Hz CSV + run summary JSON) into a self-contained HTML report.

    velbench replay --bench vel --level 2 --cycle wltc_class3b --csv run.csv --json > run.json
    python3 scripts/replay_report.py run.csv --summary run.json -o report.html [--png-dir DIR] [--title T]

The page has the run facts (and the velbench version that made the run, from the summary's
"version"), the metrics (with pass/fail when the summary carries "targets"), the
energy balance and the plots (PNG, embedded as base64 data URIs; inline CSS, no external
resources). --png-dir also writes the PNGs as files.

Columns are looked up by name; a plot whose columns are missing is skipped with a note on the page.
Names of the current `velbench replay --bench vel` CSV are accepted as aliases (w_ref_rad_s for
both wheels' reference, w_hub_left/right_rad_s, M_drive_cmd_nm for the bench's drive moment).
Long traces are min/max decimated to at most MAX_POINTS points per line so spikes stay visible.

Exit status: 0 report written, 2 unusable input (missing/empty/unreadable CSV or summary, fewer
than 2 data rows, no usable columns), 1 unexpected failure.
"""
import argparse
import base64
import datetime
import html
import io
import json
import math
import os
import sys
import time

import warnings

import numpy as np

_FIGURE = None  # matplotlib.figure.Figure, imported on first use (input errors stay fast)

MAX_POINTS = 20000  # per plotted line
DPI = 100
WIDE = (10.0, 3.5)  # one panel
TALL = (10.0, 6.0)  # two panels
ZOOM_S = 10.0

# Canonical column -> accepted names, first found wins.
ALIASES = {
    "w_ref_fl_rad_s": ["w_ref_fl_rad_s", "w_ref_left_rad_s", "w_ref_rad_s"],
    "w_ref_fr_rad_s": ["w_ref_fr_rad_s", "w_ref_right_rad_s", "w_ref_rad_s"],
    "w_hub_fl_rad_s": ["w_hub_fl_rad_s", "w_hub_left_rad_s"],
    "w_hub_fr_rad_s": ["w_hub_fr_rad_s", "w_hub_right_rad_s"],
    "M_drive_bench_nm": ["M_drive_bench_nm", "M_drive_cmd_nm"],
}

# Known metrics: (label, RMSE unit, note)
METRICS = {
    "wheel_speed_fl": ("Wheel speed FL", "rad/s", ""),
    "wheel_speed_fr": ("Wheel speed FR", "rad/s", ""),
    "drive_moment": ("Drive moment", "N·m", "motor level"),
    "mech_power": ("Mechanical power", "W", ""),
}


class InputError(Exception):
    """Unusable input: reported on stderr, exit status 2."""


# --------------------------------------------------------------------------------------- input


def read_csv(path):
    """Returns (columns dict name -> float array, notes list)."""
    notes = []
    try:
        f = open(path, "r", encoding="utf-8", errors="replace")
    except OSError as e:
        raise InputError(f"cannot read CSV {path}: {e.strerror or e}")
    with f:
        header = f.readline()
        if not header.strip():
            raise InputError(f"CSV {path} is empty (no header row)")
        names = [h.strip() for h in header.strip().split(",")]
        body_start = f.tell()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # "input contained no data": handled below
                data = np.loadtxt(f, delimiter=",", ndmin=2, dtype=float, comments="#")
        except ValueError:
            # Ragged or garbled lines (e.g. a run killed mid-write): keep the well-formed rows.
            f.seek(body_start)
            rows, bad = [], 0
            for line in f:
                cells = line.strip().split(",")
                if not line.strip() or line.lstrip().startswith("#"):
                    continue
                if len(cells) != len(names):
                    bad += 1
                    continue
                try:
                    rows.append([float(c) for c in cells])
                except ValueError:
                    bad += 1
            data = np.array(rows, dtype=float).reshape(-1, len(names))
            notes.append(f"{bad} malformed CSV line(s) skipped.")
    if data.shape[0] == 0:
        raise InputError(f"CSV {path} has no data rows (header only); nothing to report")
    if data.shape[0] < 2:
        raise InputError(f"CSV {path} has only 1 data row; need at least 2 to report")
    if data.shape[1] != len(names):
        raise InputError(f"CSV {path}: header has {len(names)} columns, rows have {data.shape[1]}")
    cols = {}
    for i, n in enumerate(names):
        if n and n not in cols:
            cols[n] = data[:, i]
    return cols, notes


def read_summary(path):
    if path is None:
        return {}
    try:
        with open(path, "r", encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise InputError(f"cannot read summary {path}: {e.strerror or e}")
    if not text.strip():
        raise InputError(f"summary {path} is empty")
    try:
        s = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"summary {path} is not valid JSON: {e}")
    if not isinstance(s, dict):
        raise InputError(f"summary {path}: expected a JSON object at top level")
    return s


def resolve(cols):
    """Canonical name -> (array, source column name)."""
    out = {}
    for name, arr in cols.items():
        out[name] = (arr, name)
    for canon, names in ALIASES.items():
        if canon in cols:
            continue
        for n in names:
            if n in cols:
                out[canon] = (cols[n], n)
                break
    return out


# --------------------------------------------------------------------------------- numerics


def minmax_decimate(t, y, max_points=MAX_POINTS):
    """At most ~max_points points: per bucket the min and the max, in time order."""
    n = len(y)
    if n <= max_points:
        return t, y
    nb = max(1, (max_points - 2) // 2)
    b = -(-n // nb)
    nfull = n // b
    m = nfull * b
    blk = y[:m].reshape(nfull, b)
    nan = np.isnan(blk)
    imin = np.where(nan, np.inf, blk).argmin(axis=1)
    imax = np.where(nan, -np.inf, blk).argmax(axis=1)
    base = np.arange(nfull) * b
    idx = np.column_stack([base + np.minimum(imin, imax), base + np.maximum(imin, imax)]).ravel()
    if m < n:
        tail = y[m:]
        tn = np.isnan(tail)
        a = int(np.where(tn, np.inf, tail).argmin()) + m
        c = int(np.where(tn, -np.inf, tail).argmax()) + m
        idx = np.concatenate([idx, [min(a, c), max(a, c)]])
    return t[idx], y[idx]


def finite_stats(e):
    f = e[np.isfinite(e)]
    if f.size == 0:
        return float("nan"), float("nan")
    return float(np.sqrt(np.mean(f * f))), float(np.max(np.abs(f)))


def fnum(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


# --------------------------------------------------------------------------------- formatting


def esc(x):
    return html.escape(str(x), quote=True)


def fmt_pearson(p):
    return "—" if p is None or not math.isfinite(p) else f"{p:.7f}"


def fmt_val(x):
    if x is None or not math.isfinite(x):
        return "—"
    if abs(x) >= 1000:
        return f"{x:.1f}"
    return f"{x:.4g}"


def fmt_duration(s):
    if s is None:
        return "—"
    m, sec = divmod(s, 60.0)
    return f"{s:.2f} s ({int(m)}:{sec:05.2f} min)" if s >= 60 else f"{s:.2f} s"


def fmt_int(x):
    try:
        return f"{int(x):,}".replace(",", "\u2009")
    except (TypeError, ValueError):
        return esc(x)


# --------------------------------------------------------------------------------------- plots


def new_fig(size, nrows=1):
    global _FIGURE
    if _FIGURE is None:
        import matplotlib

        matplotlib.use("Agg")
        matplotlib.rcParams["agg.path.chunksize"] = 20000
        from matplotlib.figure import Figure

        _FIGURE = Figure
    fig = _FIGURE(figsize=size, dpi=DPI)
    axes = fig.subplots(nrows, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.6)
    axes[-1].set_xlabel("t in s")
    return fig, axes


def line(ax, t, y, label, decimate=True, **kw):
    kw.setdefault("lw", 0.8)
    if decimate:
        t, y = minmax_decimate(t, y)
    if len(y) > 3000:
        # Dashes are invisible on a dense trace and make Agg several times slower: solid, thinner.
        kw["ls"] = "-"
    ax.plot(t, y, label=label, **kw)


def png_bytes(fig):
    """PNG of the figure, reduced to a 128-colour palette (about 4x smaller for dense traces, no
    visible loss on line plots); plain matplotlib PNG if Pillow is not usable."""
    fig.tight_layout()
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from PIL import Image

        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        img = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3], "RGB")
        img = img.quantize(colors=128, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
        buf = io.BytesIO()
        img.save(buf, format="PNG")
        return buf.getvalue()
    except Exception:  # noqa: BLE001  (old Pillow, no Pillow: fall back to the full-colour PNG)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=DPI)
        return buf.getvalue()


def build_plots(c, t):
    """Returns list of dicts: {key, title, png | None, note}."""
    plots = []

    def have(*names):
        return [n for n in names if n not in c]

    def skip(key, title, missing):
        plots.append({"key": key, "title": title, "png": None,
                      "note": "skipped: missing column(s) " + ", ".join(missing)})

    def arr(n):
        return c[n][0]

    # Shared reference (current velbench CSV: one w_ref for both wheels)?
    shared_ref = ("w_ref_fl_rad_s" in c and "w_ref_fr_rad_s" in c
                  and c["w_ref_fl_rad_s"][1] == c["w_ref_fr_rad_s"][1])

    # (1) wheel speed tracking
    title = "Wheel speed tracking: reference vs hub"
    sides = [s for s in ("fl", "fr") if not have(f"w_ref_{s}_rad_s", f"w_hub_{s}_rad_s")]
    if not sides:
        skip("wheel_speed", title, have("w_ref_fl_rad_s", "w_hub_fl_rad_s", "w_ref_fr_rad_s", "w_hub_fr_rad_s"))
    else:
        fig, (ax,) = new_fig(WIDE)
        if shared_ref:
            line(ax, t, arr("w_ref_fl_rad_s"), "ω_ref (street)", color="k", lw=1.2)
        colors = {"fl": ("tab:blue", "tab:cyan"), "fr": ("tab:red", "tab:orange")}
        for s in sides:
            if not shared_ref:
                line(ax, t, arr(f"w_ref_{s}_rad_s"), f"ω_ref {s.upper()}", color=colors[s][1], lw=1.2)
            line(ax, t, arr(f"w_hub_{s}_rad_s"), f"ω_hub {s.upper()} (bench)", color=colors[s][0], ls="--")
        ax.set_ylabel("ω in rad/s")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
        note = "" if len(sides) == 2 else "only " + ", ".join(s.upper() for s in sides) + " available"
        plots.append({"key": "wheel_speed", "title": title, "png": png_bytes(fig), "note": note})

    # (2) tracking error
    title = "Wheel speed tracking error ω_hub − ω_ref"
    errors = {}
    for s in ("fl", "fr"):
        if not have(f"w_ref_{s}_rad_s", f"w_hub_{s}_rad_s"):
            errors[s] = arr(f"w_hub_{s}_rad_s") - arr(f"w_ref_{s}_rad_s")
    if not errors:
        skip("speed_error", title, have("w_ref_fl_rad_s", "w_hub_fl_rad_s", "w_ref_fr_rad_s", "w_hub_fr_rad_s"))
    else:
        fig, (ax,) = new_fig(WIDE)
        for s, e in errors.items():
            rms, mx = finite_stats(e)
            line(ax, t, e, f"{s.upper()}  RMS {fmt_val(rms)}, max |e| {fmt_val(mx)} rad/s",
                 color="tab:blue" if s == "fl" else "tab:red", alpha=0.8)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("e in rad/s")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
        plots.append({"key": "speed_error", "title": title, "png": png_bytes(fig), "note": ""})

    # (3) moments
    title = "Moments: drive (street reference vs bench), brake; bench machines and hubs"
    top = [n for n in ("M_drive_ref_nm", "M_drive_bench_nm", "M_brake_nm") if n in c]
    bottom = [n for n in ("M_machine_fl_nm", "M_machine_fr_nm", "M_hub_sum_nm") if n in c]
    if not top and not bottom:
        skip("moments", title, ["M_drive_ref_nm", "M_drive_bench_nm", "M_brake_nm", "M_machine_fl_nm", "M_machine_fr_nm"])
    else:
        panels = [p for p in (top, bottom) if p]
        fig, axes = new_fig(TALL if len(panels) == 2 else WIDE, len(panels))
        labels = {"M_drive_ref_nm": ("M_drive,ref (street)", "k", "-"),
                  "M_drive_bench_nm": ("M_drive (bench)", "tab:blue", "--"),
                  "M_brake_nm": ("M_brake", "tab:green", "-"),
                  "M_machine_fl_nm": ("M_machine FL", "tab:blue", "-"),
                  "M_machine_fr_nm": ("M_machine FR", "tab:red", "--"),
                  "M_hub_sum_nm": ("M_hub sum (measured)", "tab:purple", "-")}
        for ax, names in zip(axes, panels):
            for n in names:
                lab, col, ls = labels[n]
                line(ax, t, arr(n), lab, color=col, ls=ls, alpha=0.85)
            ax.set_ylabel("M in N·m")
            ax.legend(loc="upper right", fontsize=8)
        axes[0].set_title(title, fontsize=10)
        missing = have("M_drive_ref_nm", "M_drive_bench_nm", "M_brake_nm", "M_machine_fl_nm", "M_machine_fr_nm")
        note = ("missing column(s) " + ", ".join(missing)) if missing else ""
        plots.append({"key": "moments", "title": title, "png": png_bytes(fig), "note": note})

    # (4) mechanical power
    title = "Mechanical power: street vs bench"
    miss = have("P_street_w", "P_bench_w")
    if len(miss) == 2:
        skip("power", title, miss)
    else:
        fig, (ax,) = new_fig(WIDE)
        if "P_street_w" in c:
            line(ax, t, arr("P_street_w") / 1000.0, "P street", color="k", lw=1.2)
        if "P_bench_w" in c:
            line(ax, t, arr("P_bench_w") / 1000.0, "P bench", color="tab:blue", ls="--")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("P in kW")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
        plots.append({"key": "power", "title": title, "png": png_bytes(fig),
                      "note": ("missing column(s) " + ", ".join(miss)) if miss else ""})

    # (5) SOC
    title = "State of charge: street vs bench"
    miss = have("soc_street", "soc_bench")
    if len(miss) == 2:
        skip("soc", title, miss)
    else:
        present = [n for n in ("soc_street", "soc_bench") if n in c]
        peak = max(float(np.nanmax(np.abs(arr(n)))) if np.isfinite(arr(n)).any() else 0.0 for n in present)
        scale = 100.0 if peak <= 1.5 else 1.0  # fraction -> %
        fig, (ax,) = new_fig(WIDE)
        if "soc_street" in c:
            line(ax, t, arr("soc_street") * scale, "SOC street", color="k", lw=1.2)
        if "soc_bench" in c:
            line(ax, t, arr("soc_bench") * scale, "SOC bench", color="tab:blue", ls="--")
        ax.set_ylabel("SOC in %")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
        plots.append({"key": "soc", "title": title, "png": png_bytes(fig),
                      "note": ("missing column(s) " + ", ".join(miss)) if miss else ""})

    # (6) zoom around the largest speed-tracking error
    title = f"Zoom: {ZOOM_S:g} s around the largest speed-tracking error"
    if not errors:
        skip("zoom", title, have("w_ref_fl_rad_s", "w_hub_fl_rad_s", "w_ref_fr_rad_s", "w_hub_fr_rad_s"))
    else:
        best = None
        for s, e in errors.items():
            a = np.where(np.isfinite(e), np.abs(e), -1.0)
            i = int(np.argmax(a))
            if a[i] >= 0 and (best is None or a[i] > best[2]):
                best = (s, i, float(a[i]), float(e[i]))
        if best is None:
            plots.append({"key": "zoom", "title": title, "png": None, "note": "skipped: no finite speed error"})
        else:
            s, i, _, e_val = best
            tc = float(t[i])
            t0, t1 = float(t[0]), float(t[-1])
            lo = max(t0, min(tc - ZOOM_S / 2, t1 - ZOOM_S))
            hi = min(t1, lo + ZOOM_S)
            sel = (t >= lo) & (t <= hi)
            mom = [n for n in ("M_drive_ref_nm", "M_drive_bench_nm", "M_brake_nm", "M_hub_sum_nm") if n in c]
            fig, axes = new_fig(TALL if mom else WIDE, 2 if mom else 1)
            ax = axes[0]
            tz = t[sel]
            if shared_ref:
                line(ax, tz, arr("w_ref_fl_rad_s")[sel], "ω_ref (street)", False, color="k", lw=1.2)
            for side in errors:
                if not shared_ref:
                    line(ax, tz, arr(f"w_ref_{side}_rad_s")[sel], f"ω_ref {side.upper()}", False,
                         color="tab:cyan" if side == "fl" else "tab:orange", lw=1.2)
                line(ax, tz, arr(f"w_hub_{side}_rad_s")[sel], f"ω_hub {side.upper()}", False,
                     color="tab:blue" if side == "fl" else "tab:red", ls="--")
            ax.set_ylabel("ω in rad/s")
            ax.set_title(f"{title}: {s.upper()} e = {e_val:+.4g} rad/s at t = {tc:.2f} s", fontsize=10)
            ax.legend(loc="upper right", fontsize=8)
            if mom:
                labels = {"M_drive_ref_nm": ("M_drive,ref (street)", "k", "-"),
                          "M_drive_bench_nm": ("M_drive (bench)", "tab:blue", "--"),
                          "M_brake_nm": ("M_brake", "tab:green", "-"),
                          "M_hub_sum_nm": ("M_hub sum", "tab:purple", "-")}
                for n in mom:
                    lab, col, ls = labels[n]
                    line(axes[1], tz, arr(n)[sel], lab, False, color=col, ls=ls)
                axes[1].set_ylabel("M in N·m")
                axes[1].legend(loc="upper right", fontsize=8)
            for a in axes:
                a.axvline(tc, color="tab:red", lw=0.8, alpha=0.6)
            axes[-1].set_xlim(lo, hi)
            plots.append({"key": "zoom", "title": title, "png": png_bytes(fig),
                          "note": f"t = {lo:.2f} … {hi:.2f} s"
                                  + ("" if mom else "; moment panel skipped: no moment columns")})
    return plots, errors


# ---------------------------------------------------------------------------------------- HTML

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:1.5em auto;
max-width:1060px;color:#222;padding:0 1em;line-height:1.35}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0;font-size:.92em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums;font-family:ui-monospace,Menlo,Consolas,monospace}
.flag{color:#fff;background:#c0392b;font-weight:bold}.ok{color:#1e7b34}
.pass{background:#d4edda;color:#155724;font-weight:bold;text-align:center}
.fail{background:#f8d7da;color:#721c24;font-weight:bold;text-align:center}
.na{color:#888;text-align:center}.note{color:#8a6d3b;background:#fcf8e3;padding:.3em .6em;border-left:3px solid #e0c060}
.sub{color:#666;font-size:.9em}figure{margin:1em 0}figcaption{font-size:.9em;color:#444;margin-bottom:.3em;font-weight:bold}
img{max-width:100%;height:auto;border:1px solid #ddd}
details pre{background:#f7f7f7;padding:.6em;overflow:auto;font-size:.8em}
"""


def facts_table(summary, t, csv_path, notes):
    rows = []

    def row(k, v, cls=""):
        rows.append(f"<tr><th>{esc(k)}</th><td{f' class={chr(34)}{cls}{chr(34)}' if cls else ''}>{v}</td></tr>")

    g = summary.get
    for key, label in (("cycle", "Cycle"), ("vehicle", "Vehicle"), ("bench", "Bench"), ("level", "Level"),
                       ("controller", "Controller")):
        v = g(key)
        row(label, esc(v) if v is not None else "—")
    duration = fnum(g("duration_s"))
    span = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    dt = float(np.median(np.diff(t))) if len(t) > 1 else float("nan")
    row("Duration", esc(fmt_duration(duration)) if duration is not None else "— (summary) · CSV span " + esc(fmt_duration(span)))
    row("Steps", fmt_int(g("steps")) if g("steps") is not None else "—")
    wall = fnum(g("wall_s"))
    row("Wall time", esc(f"{wall:.3f} s") if wall is not None else "—")
    if duration is not None and wall is not None and wall > 0:
        row("Real-time factor", esc(f"{duration / wall:,.0f}× real time" if duration / wall >= 10 else f"{duration / wall:.2f}× real time"))
    else:
        row("Real-time factor", "—")
    inter = g("interrupted")
    if inter is None:
        row("Interrupted", "—")
    elif inter:
        row("Interrupted", "YES — run stopped early, results cover the recorded part only", "flag")
    else:
        row("Interrupted", "no", "ok")
    trip = g("tripped")
    reason = g("trip_reason")
    if trip is None:
        row("Safety trip", "—")
    elif trip:
        row("Safety trip", "YES" + (f" — {esc(reason)}" if reason not in (None, "", "none") else ""), "flag")
    else:
        row("Safety trip", "no", "ok")
    rate = f", {1.0 / dt:.4g} Hz" if dt > 0 and math.isfinite(dt) else ""
    row("CSV", f"{esc(os.path.basename(csv_path))}: {fmt_int(len(t))} rows, t = {t[0]:.2f} … {t[-1]:.2f} s{esc(rate)}")
    if duration is not None and math.isfinite(dt) and dt > 0 and span + 2 * dt < duration:
        notes.append(f"CSV covers {span:.2f} s of the {duration:.2f} s in the summary (truncated run?).")
    return "<table>\n" + "\n".join(rows) + "\n</table>"


def verdict(ok):
    if ok is None:
        return '<td class="na">n/a</td>'
    return '<td class="pass">PASS</td>' if ok else '<td class="fail">FAIL</td>'


def metrics_table(summary, checks):
    metrics = summary.get("metrics")
    if not isinstance(metrics, dict) or not metrics:
        return '<p class="note">No metrics in the summary.</p>'
    targets = summary.get("targets") if isinstance(summary.get("targets"), dict) else {}
    have_targets = any(isinstance(targets.get(k), dict) for k in metrics)
    order = [k for k in METRICS if k in metrics] + sorted(k for k in metrics if k not in METRICS)
    head = "<tr><th>Signal</th><th>Pearson ρ</th><th>RMSE</th>"
    head += "<th>Target</th><th>Result</th></tr>" if have_targets else "</tr>"
    rows = [head]
    for k in order:
        m = metrics.get(k) if isinstance(metrics.get(k), dict) else {}
        label, unit, note = METRICS.get(k, (k, m.get("unit", ""), ""))
        p, r = fnum(m.get("pearson")), fnum(m.get("rmse"))
        name = esc(label) + (f' <span class="sub">({esc(note)})</span>' if note else "")
        ptd = f'<td class="num" title="{esc(m.get("pearson"))}">{fmt_pearson(p)}</td>'
        rtd = f'<td class="num" title="{esc(m.get("rmse"))}">{esc(fmt_val(r))} {esc(unit)}</td>' if r is not None else '<td class="num">—</td>'
        cells = f"<tr><td>{name}</td>{ptd}{rtd}"
        if have_targets:
            tg = targets.get(k) if isinstance(targets.get(k), dict) else {}
            pmin, rmax = fnum(tg.get("pearson_min")), fnum(tg.get("rmse_max"))
            desc, oks = [], []
            if pmin is not None:
                desc.append(f"ρ ≥ {pmin:g}")
                oks.append(None if p is None or not math.isfinite(p) else p >= pmin)
            if rmax is not None:
                desc.append(f"RMSE ≤ {rmax:g} {unit}".rstrip())
                oks.append(None if r is None or not math.isfinite(r) else r <= rmax)
            if not oks:
                cells += '<td class="na">—</td><td class="na">—</td>'
            else:
                ok = False if False in oks else (None if None in oks else True)
                checks.append(ok)
                cells += f"<td>{esc(', '.join(desc))}</td>{verdict(ok)}"
        rows.append(cells + "</tr>")
    return "<table>\n" + "\n".join(rows) + "\n</table>"


def energy_table(summary, checks):
    en = summary.get("energy")
    if not isinstance(en, dict) or not en:
        return '<p class="note">No energy figures in the summary.</p>'
    s, b, d = fnum(en.get("street_j")), fnum(en.get("bench_j")), fnum(en.get("diff_pct"))
    if d is None and s is not None and b is not None and s != 0:
        d = (b - s) / abs(s) * 100.0
    targets = summary.get("targets") if isinstance(summary.get("targets"), dict) else {}
    tg = targets.get("energy") if isinstance(targets.get("energy"), dict) else {}
    dmax = fnum(tg.get("diff_pct_max", targets.get("diff_pct_max")))

    def e(j):
        if j is None:
            return '<td class="num">—</td><td class="num">—</td>'
        return f'<td class="num" title="{j!r} J">{j / 3.6e6:.4f} kWh</td><td class="num">{j / 3600.0:.1f} Wh</td>'

    rows = ["<tr><th></th><th>kWh</th><th>Wh</th></tr>",
            f"<tr><th>Street (battery)</th>{e(s)}</tr>",
            f"<tr><th>Bench (battery)</th>{e(b)}</tr>"]
    dcell = f'<td class="num" colspan="2">{d:+.3f} %</td>' if d is not None else '<td class="num" colspan="2">—</td>'
    rows.append(f"<tr><th>Difference (bench − street) / street</th>{dcell}</tr>")
    if dmax is not None:
        ok = None if d is None else abs(d) <= dmax
        checks.append(ok)
        cell = verdict(ok).replace("<td", '<td colspan="2"', 1)
        rows.append(f"<tr><th>Target |difference| ≤ {dmax:g} %</th>{cell}</tr>")
    return "<table>\n" + "\n".join(rows) + "\n</table>"


def error_table(errors, t):
    if not errors:
        return ""
    rows = ["<tr><th>Side</th><th>RMS</th><th>max |e|</th><th>at t</th></tr>"]
    for s, e in errors.items():
        rms, mx = finite_stats(e)
        a = np.where(np.isfinite(e), np.abs(e), -1.0)
        i = int(np.argmax(a))
        at = f"{float(t[i]):.2f} s" if a[i] >= 0 else "—"
        rows.append(f'<tr><td>{s.upper()}</td><td class="num">{esc(fmt_val(rms))} rad/s</td>'
                    f'<td class="num">{esc(fmt_val(mx))} rad/s</td><td class="num">{at}</td></tr>')
    return ("<h3>Speed-tracking error ω_hub − ω_ref (from the CSV)</h3><table>\n"
            + "\n".join(rows) + "\n</table>")


def render(title, summary, cols_info, t, csv_path, plots, errors, notes, elapsed_s):
    checks = []
    facts = facts_table(summary, t, csv_path, notes)
    metrics = metrics_table(summary, checks)
    energy = energy_table(summary, checks)
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             '<meta name="viewport" content="width=device-width, initial-scale=1">',
             f"<title>{esc(title)}</title><style>{CSS}</style></head><body>",
             f"<h1>{esc(title)}</h1>"]
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    made_by = f" · run by velbench {summary['version']}" if isinstance(summary.get("version"), str) else ""
    parts.append(f'<p class="sub">Generated {esc(stamp)} by scripts/replay_report.py from {esc(csv_path)}{esc(made_by)}</p>')
    flags = []
    if summary.get("interrupted"):
        flags.append("run INTERRUPTED")
    if summary.get("tripped"):
        flags.append("SAFETY TRIP" + (f" ({summary.get('trip_reason')})" if summary.get("trip_reason") not in (None, "", "none") else ""))
    if checks:
        n_fail = sum(1 for c in checks if c is False)
        n_na = sum(1 for c in checks if c is None)
        cls = "fail" if n_fail else ("na" if n_na else "pass")
        txt = (f"{len(checks) - n_fail - n_na} of {len(checks)} targets met" + (f", {n_fail} failed" if n_fail else "")
               + (f", {n_na} not evaluable" if n_na else ""))
        parts.append(f'<p><span class="{cls}" style="padding:.2em .6em">{"FAIL" if n_fail else ("INCOMPLETE" if n_na else "PASS")}</span> {esc(txt)}</p>')
    if flags:
        parts.append(f'<p><span class="flag" style="padding:.2em .6em">{esc(" · ".join(flags))}</span></p>')
    parts.append("<h2>Run</h2>" + facts)
    parts.append("<h2>Metrics (bench against street, 100 Hz)</h2>" + metrics)
    parts.append(error_table(errors, t))
    parts.append("<h2>Energy</h2>" + energy)
    if notes:
        parts.append("<h2>Notes</h2>" + "".join(f'<p class="note">{esc(n)}</p>' for n in notes))
    parts.append("<h2>Plots</h2>")
    for i, p in enumerate(plots, 1):
        if p["png"] is None:
            parts.append(f'<p class="note">Plot {i} — {esc(p["title"])}: {esc(p["note"])}</p>')
            continue
        b64 = base64.b64encode(p["png"]).decode("ascii")
        cap = esc(p["title"]) + (f' <span class="sub">({esc(p["note"])})</span>' if p["note"] else "")
        parts.append(f'<figure id="{esc(p["key"])}"><figcaption>{i}. {cap}</figcaption>'
                     f'<img src="data:image/png;base64,{b64}" alt="{esc(p["title"])}"></figure>')
    if summary:
        parts.append("<details><summary>Run summary JSON</summary><pre>"
                     + html.escape(json.dumps(summary, indent=2, sort_keys=True, ensure_ascii=False), quote=False) + "</pre></details>")
    parts.append(f'<p class="sub">Columns used: {esc(", ".join(cols_info))}. '
                 f"Traces with more than {MAX_POINTS} samples are min/max decimated for plotting. "
                 f"Report built in {elapsed_s:.1f} s.</p>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


# ---------------------------------------------------------------------------------------- main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", metavar="RUN.csv", help="100 Hz time series of the replay")
    ap.add_argument("--summary", metavar="RUN.json", help="run summary (velbench replay --json)")
    ap.add_argument("-o", "--output", metavar="report.html", help="HTML output (default: RUN.html next to the CSV)")
    ap.add_argument("--png-dir", metavar="DIR", help="also write the plots as PNG files into DIR")
    ap.add_argument("--title", help="page title (default: from the cycle)")
    a = ap.parse_args(argv)
    t_start = time.perf_counter()
    try:
        summary = read_summary(a.summary)
        cols, notes = read_csv(a.csv)
    except InputError as e:
        print(f"replay_report: error: {e}", file=sys.stderr)
        return 2
    c = resolve(cols)
    if "t_s" in c:
        t = c["t_s"][0]
    else:
        t = np.arange(len(next(iter(cols.values())))) * 0.01
        notes.append("No t_s column: time axis assumed 100 Hz from t = 0.")
    known = {"t_s", "speed_m_s", "pedal", *ALIASES, "M_drive_ref_nm", "M_hub_sum_nm", "M_brake_nm",
             "M_machine_fl_nm", "M_machine_fr_nm", "P_street_w", "P_bench_w", "soc_street", "soc_bench"}
    used_src = sorted({c[k][1] for k in known if k in c})
    if len(used_src) <= (1 if "t_s" in c else 0):
        print(f"replay_report: error: CSV {a.csv} has none of the expected columns "
              f"(found: {', '.join(cols) or 'none'})", file=sys.stderr)
        return 2
    if not a.summary:
        notes.append("No --summary given: run facts, metrics and energy are not available.")
    alias_used = [f"{k} ← {c[k][1]}" for k in ALIASES if k in c and c[k][1] != k]
    if alias_used:
        notes.append("Column aliases used: " + "; ".join(alias_used) + ".")

    plots, errors = build_plots(c, t)
    cycle = summary.get("cycle")
    title = a.title or (f"Bench replay report — {cycle}" if cycle else f"Bench replay report — {os.path.basename(a.csv)}")
    out = a.output or os.path.splitext(a.csv)[0] + ".html"
    page = render(title, summary, used_src, t, a.csv, plots, errors, notes, time.perf_counter() - t_start)
    try:
        with open(out, "w", encoding="utf-8") as f:
            f.write(page)
        if a.png_dir:
            os.makedirs(a.png_dir, exist_ok=True)
            for i, p in enumerate(plots, 1):
                if p["png"] is not None:
                    with open(os.path.join(a.png_dir, f"{i:02d}_{p['key']}.png"), "wb") as f:
                        f.write(p["png"])
    except OSError as e:
        print(f"replay_report: error: cannot write output: {e}", file=sys.stderr)
        return 2
    n_img = sum(1 for p in plots if p["png"] is not None)
    print(f"replay_report: {out}: {n_img} plot(s), {len(page.encode('utf-8')) / 1e6:.2f} MB, "
          f"{time.perf_counter() - t_start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
