# SPDX-License-Identifier: Apache-2.0
"""The Dask task of a sweep: one point in, one row out (runs on the workers)."""
import math
import time


def _value(text):
    """An override's YAML text as a column value: a number where it reads as one, else the text."""
    try:
        number = float(text)
    except ValueError:
        return text
    return number if math.isfinite(number) else text


def _flatten(metrics, prefix=""):
    """{"losses_j": {"motor": 1}} -> {"losses_j.motor": 1}."""
    out = {}
    for key, value in metrics.items():
        if isinstance(value, dict):
            out.update(_flatten(value, prefix + key + "."))
        else:
            out[prefix + key] = value
    return out


def point_inputs(point):
    """The columns that name a point: its study, lists and every overridden key's value."""
    row = {
        "hash": point["hash"],
        "index": point["index"],
        "study": point["study"],
        "scenario": point["scenario"],
        "config": point["config"],
        "controller": point["controller"],
        "cycle": point["cycle"],
        "seed": point["seed"],
        "draw": point["draw"],
    }
    for override in point["overrides"]:
        row[override["key"]] = _value(override["value"])
    return row


def run_point(point):
    """Runs `point` (a dict of velbench._velbench.expand_sweep) and returns its row: the inputs,
    status "ok" and the metrics, or status "error" and the error text (a failing point is a row)."""
    from velbench._velbench import run_sweep_point  # imported on the worker

    row = point_inputs(point)
    start = time.perf_counter()
    try:
        result = run_sweep_point(point)
    except Exception as error:  # noqa: BLE001  (any failure of a point is recorded, not fatal)
        row.update(status="error", error=f"{type(error).__name__}: {error}", wall_s=None)
    else:
        metrics = _flatten(result["metrics"])
        for key, value in metrics.items():
            row.setdefault(key, value)  # the inputs win: controller, seed, scenario
        row.update(status="ok", error=None, wall_s=result["wall_s"])
    row["task_s"] = time.perf_counter() - start
    return row
