# SPDX-License-Identifier: Apache-2.0
"""Runs a sweep's points as Dask tasks and streams the rows into the Parquet dataset."""
import logging
import os
import pickle
import sys
import time

from velbench._velbench import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK  # core/exit_codes.hpp

from . import report, store
from .tasks import point_inputs, run_point_packed

# The embedded LocalCluster's Dask settings (connect). Every task is a root task: with the default
# worker-saturation (1.1) a worker gets its next point only after a round trip through the
# scheduler; "inf" queues the window's points on the workers. The worker's statistical profiler
# (a stack sample every 10 ms) and the 20 ms / 100 ms / 500 ms health, memory and system monitors
# take 5 % of a core a process even when idle, on the cores the points run on; they feed Dask's
# dashboard, which the embedded cluster does not serve. An external `dask scheduler` / `dask
# worker` takes the same settings from its environment (docs/sweeps.md, "Clusters").
EMBEDDED_CONFIG = {
    "distributed.scheduler.worker-saturation": float("inf"),
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}


class SweepInterrupted(Exception):
    """SIGINT: the points done are written; a rerun of the same command resumes."""


def load(spec_path):
    """The spec and its points; a bad spec raises velbench.ConfigError before any task runs."""
    from velbench._velbench import expand_sweep, load_sweep_spec

    spec = load_sweep_spec(spec_path)
    return spec.info, expand_sweep(spec)


def connect(scheduler, workers):
    """A Client of the cluster at `scheduler`, or of an embedded LocalCluster (`workers` processes,
    default one per core, each running one point at a time). Returns (client, cluster or None)."""
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler)
        if workers:
            client.wait_for_workers(workers, timeout=120)
        return client, None
    with dask.config.set(EMBEDDED_CONFIG):  # the worker processes inherit it
        cluster = LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            # one simulation at a time a worker, a second thread to take the next point in while
            # it runs (tasks.simulation_slots)
            threads_per_worker=2,
            env={"VELBENCH_SWEEP_SIMULATIONS": "1"},
            processes=True,
            host="127.0.0.1",  # the embedded cluster listens on loopback only
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    # rows are fetched from the workers directly, not relayed by the scheduler
    return Client(cluster, direct_to_workers=True), cluster


def _progress(total, quiet):
    from tqdm import tqdm

    return tqdm(total=total, unit="pt", file=sys.stderr, disable=quiet, dynamic_ncols=True, smoothing=0.05)


def _error_row(point, error):
    """The row of a task that itself failed: its worker died more often than
    distributed.scheduler.allowed-failures allows (KilledWorker), or it was lost."""
    row = point_inputs(point)
    row.update(status="error", error=f"{type(error).__name__}: {error}", wall_s=None, task_s=None, cpu_s=None)
    return row


class _PointRunner:
    """The state of one run_points call: the points still to submit, the futures in flight (by
    key, with their points), the progress bar. The futures' states are read every `poll_s` in
    this thread (a Future's status is an attribute): as_completed's coroutine and condition
    variable a future were a third of the client's event-loop CPU a point (docs/PERFORMANCE.md)."""

    def __init__(self, client, points, results, quiet, window, poll_s=0.02):
        self.client, self.results = client, results
        self.window, self.poll_s = window, poll_s
        self.todo = list(reversed(points))  # pop() from the end: the points in order
        self.in_flight = {}  # key -> (point, future)
        self.failed = 0
        self.bar = _progress(len(points), quiet)

    def submit(self, n):
        batch = [self.todo.pop() for _ in range(min(n, len(self.todo)))]
        if batch:
            keys = [f"velbench-sweep-{p['hash']}" for p in batch]
            futures = self.client.map(run_point_packed, batch, key=keys, pure=False)
            self.in_flight.update(zip(keys, zip(batch, futures)))

    def ready(self):
        """Finished or failed. A future whose result went with a killed worker is "pending" or
        "lost" again: it stays in flight and Dask runs it again."""
        return [f for _, f in self.in_flight.values() if f.status in ("finished", "error")]

    def record(self, batch):
        # out of flight before the rows are added: a SIGINT in here loses some of these rows
        # (the rerun runs their points), it never writes one twice
        status = {f.key: f.status for f in batch}
        batch = [f for f in batch if status[f.key] in ("finished", "error")]  # not lost since ready()
        points = {f.key: self.in_flight.pop(f.key)[0] for f in batch}
        done = [f for f in batch if status[f.key] == "finished"]
        errors = [f for f in batch if status[f.key] == "error"]
        rows = [pickle.loads(packed) for packed in self.client.gather(done)] if done else []
        rows += [_error_row(points[f.key], f.exception()) for f in errors]
        for row in rows:
            self.results.add(row)
            self.failed += row["status"] != "ok"
        for f in batch:
            f.release()
        self.bar.update(len(rows))
        self.bar.set_postfix(failed=self.failed, refresh=False)

    def run(self):
        self.submit(self.window)
        last_record = time.monotonic()
        while self.in_flight:
            time.sleep(self.poll_s)
            ready = self.ready()
            # one gather for a quarter of the window, or for what finished within 0.5 s, or the last
            due = len(ready) >= self.window // 4 or time.monotonic() - last_record >= 0.5
            if ready and (due or len(ready) == len(self.in_flight)):
                self.record(ready)
                last_record = time.monotonic()
            free = self.window - len(self.in_flight)
            if free >= self.window // 4 or not self.in_flight:  # in chunks: one update_graph for many points
                self.submit(free)

    def interrupt(self):
        """After SIGINT: cancel what runs, keep the rows of what finished before it."""
        ready = self.ready()
        keys = {f.key for f in ready}
        self.client.cancel([f for key, (_, f) in self.in_flight.items() if key not in keys])
        self.record(ready)  # the rest: rerun next time


def run_points(client, points, results, quiet=False, window=None):
    """Submits `points` (a window ahead of the results, so SIGINT stops submitting at once) and
    adds each row to `results` as it completes. Returns the number of failed points.

    Tasks go out with client.map a quarter of the window at a time as others finish, and their
    rows (pickled on the worker: one frame, not one serialization a column) come back with one
    client.gather for a quarter of the window or whatever finished within 0.5 s: one
    update_graph and one round trip to the workers for many points. The window, 32 points a
    worker (64 at least), keeps the workers' queues full between the client's polls."""
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    runner = _PointRunner(client, points, results, quiet, window or max(64, 32 * workers))
    try:
        runner.run()
    except KeyboardInterrupt:
        runner.interrupt()
        raise SweepInterrupted() from None
    finally:
        runner.bar.close()
        results.flush()
    return runner.failed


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
