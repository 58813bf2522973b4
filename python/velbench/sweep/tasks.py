# SPDX-License-Identifier: Apache-2.0
"""The Dask task of a sweep: one point in, one row out (runs on the workers)."""
import math
import os
import pickle
import threading
import time


_SLOTS = {}  # (pid, VELBENCH_SWEEP_SIMULATIONS's value) -> its SimulationSlots, made at the first task
_SLOTS_LOCK = threading.Lock()


def simulation_slots():
    """At most VELBENCH_SWEEP_SIMULATIONS points simulate at once in this process; unset (None): as
    many as the worker has threads. The embedded cluster (runner.connect) gives each worker two
    task threads and one simulation thread: while one point's C++ run has a core, the other task
    thread takes the next point in and the finished one out (Dask's bookkeeping, 1-3 ms a task).
    The C++ runs go to the simulation thread (SimulationSlots), which runs point after point and
    so keeps its core's caches; a run handed over while the last one ends starts at once, without
    the GIL. Read at each task, not at import: a worker process may import this module (with the
    user's script, as multiprocessing's spawn does) before its nanny sets the variable. Made
    anew in a forked child, which does not have its parent's threads."""
    count = os.environ.get("VELBENCH_SWEEP_SIMULATIONS")
    if not count:
        return None
    key = (os.getpid(), count)
    with _SLOTS_LOCK:
        if key not in _SLOTS:
            from velbench._velbench import SimulationSlots

            _SLOTS[key] = SimulationSlots(int(count))
        return _SLOTS[key]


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
        result = run_sweep_point(point, simulation_slots())  # on the simulation thread, without the GIL
    except Exception as error:  # noqa: BLE001  (any failure of a point is recorded, not fatal)
        row.update(status="error", error=f"{type(error).__name__}: {error}", wall_s=None)
        waited, cpu = 0.0, None
    else:
        metrics = _flatten(result["metrics"])
        for key, value in metrics.items():
            row.setdefault(key, value)  # the inputs win: controller, seed, scenario
        row.update(status="ok", error=None, wall_s=result["wall_s"])
        waited, cpu = result["slot_wait_s"], result["cpu_s"]
    # the task's time from its run's start to its row; wall_s - cpu_s: the C++ run's wait for a core
    row["task_s"] = time.perf_counter() - start - waited
    row["cpu_s"] = cpu
    return row


def run_point_packed(point):
    """The Dask task: run_point's row pickled. Dask serializes a dict column by column (a
    dispatch and a pickle each, ~25 columns), a bytes result as one frame; the client unpickles."""
    return pickle.dumps(run_point(point), protocol=pickle.HIGHEST_PROTOCOL)
