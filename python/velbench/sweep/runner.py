# SPDX-License-Identifier: Apache-2.0
"""Runs a sweep's points as Dask tasks and streams the rows into the Parquet dataset."""
import logging
import os
import sys
import time

from . import report, store
from .tasks import point_inputs, run_point

EXIT_OK, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 2, 130


class SweepInterrupted(Exception):
    """SIGINT: the points done are written; a rerun of the same command resumes."""


def load(spec_path):
    """The spec and its points; a bad spec raises velbench.ConfigError before any task runs."""
    from velbench._velbench import expand_sweep, load_sweep_spec

    spec = load_sweep_spec(spec_path)
    return spec.info, expand_sweep(spec)


def connect(scheduler, workers):
    """A Client of the cluster at `scheduler`, or of an embedded LocalCluster (`workers` processes,
    default one per core, one thread each). Returns (client, cluster or None)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler)
        if workers:
            client.wait_for_workers(workers, timeout=120)
        return client, None
    cluster = LocalCluster(
        n_workers=workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    return Client(cluster), cluster


def _progress(total, quiet):
    from tqdm import tqdm

    return tqdm(total=total, unit="pt", file=sys.stderr, disable=quiet, dynamic_ncols=True, smoothing=0.05)


def _row(future, result, points):
    """The row of a finished future: the task's own row, or an error row when the task itself
    failed (its worker died more often than distributed.scheduler.allowed-failures allows)."""
    if future.status == "finished":
        return result
    point = points.pop(future.key)
    row = point_inputs(point)
    error = result[1] if isinstance(result, tuple) else result
    row.update(status="error", error=f"{type(error).__name__}: {error}", wall_s=None, task_s=None)
    return row


def run_points(client, points, results, quiet=False, window=None):
    """Submits `points` (a window ahead of the results, so SIGINT stops submitting at once) and
    adds each row to `results` as it completes. Returns the number of failed points."""
    from dask.distributed import as_completed

    workers = max(1, len(client.scheduler_info().get("workers", {})))
    window = window or max(32, 8 * workers)
    todo = iter(points)
    by_key = {}
    pending = as_completed([], with_results=True, raise_errors=False)

    def submit(n):
        for point in todo:
            key = f"velbench-sweep-{point['hash']}"
            by_key[key] = point
            pending.add(client.submit(run_point, point, key=key, pure=False))
            n -= 1
            if n == 0:
                break

    failed = 0
    bar = _progress(len(points), quiet)

    def record(future, result):
        nonlocal failed
        row = _row(future, result, by_key)
        by_key.pop(future.key, None)
        results.add(row)
        failed += row["status"] != "ok"
        bar.update(1)
        bar.set_postfix(failed=failed, refresh=False)
        future.release()

    try:
        submit(window)
        for future, result in pending:
            record(future, result)
            submit(1)
    except KeyboardInterrupt:
        client.cancel(list(pending.futures))
        while pending.has_ready():  # finished before the signal: keep them
            record(*pending.queue.get_nowait())
        raise SweepInterrupted() from None
    finally:
        bar.close()
        results.flush()
    return failed


def default_out(spec_path):
    return os.path.splitext(os.path.basename(spec_path))[0] + ".parquet"


def plot_path(out):
    return os.path.splitext(out.rstrip("/"))[0] + ".png"


def sweep(spec_path, out=None, scheduler=None, workers=None, metric=None, quiet=False, flush_rows=100, flush_s=5.0):
    """Runs the sweep of `spec_path` into `out` (a Parquet dataset directory) and returns
    (exit code, summary dict). Points whose hash is in `out` already are skipped."""
    info, points = load(spec_path)
    metric = metric or info["metric"]
    out = out or default_out(spec_path)
    results = store.ResultStore(out, flush_rows=flush_rows, flush_s=flush_s)
    done_before = store.written_hashes(out)
    todo = [p for p in points if p["hash"] not in done_before]
    start = time.perf_counter()
    failed, code = 0, EXIT_OK
    if todo:
        client, cluster = connect(scheduler, workers)
        try:
            failed = run_points(client, todo, results, quiet=quiet)
        except SweepInterrupted:
            code = EXIT_INTERRUPTED
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    wall = time.perf_counter() - start
    rows = store.read_results(out).to_pylist()
    counts = {
        "total": len(points),
        "done": results.written,
        "skipped": len(points) - len(todo),
        "failed": failed,
        "failed_total": sum(r.get("status") != "ok" for r in rows),
    }
    summary = {"counts": counts, "wall_s": wall, "out": out, "metric": metric, "plot": None}
    summary["lines"] = report.summary_lines(counts, wall, rows, metric)
    if code == EXIT_OK:
        path = plot_path(out)
        if report.plot(rows, metric, info["grid"], info["draws"] > 0, path, info["name"]):
            summary["plot"] = path
    return code, summary
