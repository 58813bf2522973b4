# SPDX-License-Identifier: Apache-2.0
"""The Dask task of a sweep: one point in, one row out (runs on the workers)."""
import contextlib
import math
import os
import pickle
import threading
import time


def _simulation_slots():
    """At most VELBENCH_SWEEP_SIMULATIONS points simulate at once in this process; unset: as many
    as the worker has threads. The embedded cluster (runner.connect) gives each worker two task
    threads and one simulation: while one point's C++ run has the core, the other thread takes
    the next point in and the finished one out (Dask's bookkeeping, 1-3 ms a task), so the
    simulations follow each other without waiting for Dask. Read once, when the worker first
    imports this module: the nanny sets the worker's environment before that."""
    count = os.environ.get("VELBENCH_SWEEP_SIMULATIONS")
    return threading.BoundedSemaphore(int(count)) if count else contextlib.nullcontext()


_SIMULATIONS = _simulation_slots()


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
    try:
        with _SIMULATIONS:  # the slot for the C++ run only; the rest overlaps the other thread's run
            start, cpu_start = time.perf_counter(), time.thread_time()
            result = run_sweep_point(point)
    except Exception as error:  # noqa: BLE001  (any failure of a point is recorded, not fatal)
        row.update(status="error", error=f"{type(error).__name__}: {error}", wall_s=None)
    else:
        metrics = _flatten(result["metrics"])
        for key, value in metrics.items():
            row.setdefault(key, value)  # the inputs win: controller, seed, scenario
        row.update(status="ok", error=None, wall_s=result["wall_s"])
    row["task_s"] = time.perf_counter() - start
    row["cpu_s"] = time.thread_time() - cpu_start  # task_s - cpu_s: the time the thread waited for a core
    return row


def run_point_packed(point):
    """The Dask task: run_point's row pickled. Dask serializes a dict column by column (a
    dispatch and a pickle each, ~25 columns), a bytes result as one frame; the client unpickles."""
    return pickle.dumps(run_point(point), protocol=pickle.HIGHEST_PROTOCOL)
