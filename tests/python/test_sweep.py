# SPDX-License-Identifier: Apache-2.0
"""velbench sweep on Dask (docs/sweeps.md): a real multi-process cluster on loopback gives the rows
of the embedded one; a worker killed mid-sweep and the sweep still writes every row; SIGINT, then
a rerun that skips the rows written; bad specs fail before any task runs, naming file, line and
key. Small sweeps of shortened scenarios, loopback only, every wait bounded."""
import os
import signal
import socket
import subprocess
import sys
import time

import pytest

from velbench._velbench import expand_sweep, load_sweep_spec
from velbench.sweep import read_results, sweep
from velbench.sweep.store import part_files

TIMEOUT_S = 120
DELAY_BOUNDARY = os.path.join(os.path.dirname(__file__), "..", "..", "config", "sweeps", "delay_boundary.yaml")
IGNORED = {"wall_s", "task_s", "cpu_s"}  # times differ run to run

SMALL_GRID = """\
study: scenario
scenario: torque-inversion
duration_s: 0.3
controllers: [PI, LQI]
grid:
  sensor.T_m_s: {from: 0.5e-3, to: 3.0e-3, steps: 3}
  plant.J_W_kgm2: {values: [0.1243, 0.3]}
metric: rms_error_rad_s
"""

# ~10 ms a point: long enough to interrupt mid-way, short enough to finish in seconds.
LONG_MC = """\
study: scenario
scenario: torque-inversion
duration_s: 3.0
seed: 3
monte_carlo:
  draws: 240
  parameters:
    plant.K_Ax_nm_per_rad: {distribution: uniform, from: 0.5, to: 1.5, scale: true}
metric: peak_error_after_event_rad_s
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def rows_by_hash(out):
    rows = {}
    for row in read_results(out).to_pylist():
        assert row["hash"] not in rows, "a point written twice"
        rows[row["hash"]] = {k: v for k, v in row.items() if k not in IGNORED}
    return rows


def expected_hashes(spec_path):
    return {p["hash"] for p in expand_sweep(load_sweep_spec(spec_path))}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until(predicate, what, timeout=TIMEOUT_S):
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


@pytest.fixture
def cluster():
    """A `dask scheduler` and two `dask worker` processes (no nanny: the pid is the worker) on
    127.0.0.1, each with two task threads and VELBENCH_SWEEP_SIMULATIONS=1. Yields (address,
    [worker processes])."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = [subprocess.Popen(dask + ["--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    # the layout docs/sweeps.md gives for a cluster: two task threads, one simulation a worker
    worker = [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "2", "--no-nanny",
              "--no-dashboard", "--host", "127.0.0.1"]
    env = dict(os.environ, VELBENCH_SWEEP_SIMULATIONS="1")
    workers = [subprocess.Popen(worker, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
               for _ in range(2)]
    procs += workers
    try:
        yield address, workers
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def run_cli(args, **kwargs):
    return subprocess.Popen([sys.executable, "-m", "velbench.sweep", *args, "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kwargs)


def test_cluster_of_processes_gives_the_rows_of_the_embedded_run(tmp_path, cluster):
    address, _ = cluster
    spec = write(tmp_path, "grid.yaml", SMALL_GRID)
    code, embedded = sweep(spec, out=str(tmp_path / "embedded.parquet"), workers=2, quiet=True)
    assert code == 0 and embedded["counts"]["failed"] == 0
    code, remote = sweep(spec, out=str(tmp_path / "remote.parquet"), scheduler=address, workers=2, quiet=True)
    assert code == 0 and remote["counts"]["done"] == 12
    a, b = rows_by_hash(embedded["out"]), rows_by_hash(remote["out"])
    assert set(a) == expected_hashes(spec)
    assert a == b
    assert all(r["status"] == "ok" for r in a.values())
    assert os.path.exists(remote["plot"])


def test_worker_killed_mid_sweep_and_every_row_is_written(tmp_path, cluster):
    address, workers = cluster
    spec = write(tmp_path, "mc.yaml", LONG_MC)
    out = str(tmp_path / "mc.parquet")
    proc = run_cli([spec, "--scheduler", address, "--workers", "2", "--out", out, "--flush-rows", "10"])
    wait_until(lambda: len(part_files(out)) >= 2 or proc.poll() is not None, "rows before the kill")
    assert proc.poll() is None, "the sweep ended before the worker could be killed"
    workers[0].send_signal(signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    assert proc.returncode == 0, stderr
    assert workers[0].wait(timeout=10) == -signal.SIGKILL
    rows = rows_by_hash(out)
    assert set(rows) == expected_hashes(spec)
    assert all(r["status"] == "ok" for r in rows.values()), [r["error"] for r in rows.values() if r["error"]]


def test_sigint_then_rerun_skips_the_rows_written_and_completes(tmp_path):
    spec = write(tmp_path, "mc.yaml", LONG_MC)
    out = str(tmp_path / "mc.parquet")
    proc = run_cli([spec, "--workers", "2", "--out", out, "--flush-rows", "10"])
    wait_until(lambda: len(part_files(out)) >= 2 or proc.poll() is not None, "rows before SIGINT")
    assert proc.poll() is None, "the sweep ended before SIGINT"
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    assert proc.returncode == 130, stderr
    assert "Run the same command again to resume" in stderr
    first = rows_by_hash(out)
    total = len(expected_hashes(spec))
    assert 0 < len(first) < total
    code, summary = sweep(spec, out=out, workers=2, quiet=True)
    assert code == 0
    assert summary["counts"]["skipped"] == len(first)
    assert summary["counts"]["done"] == total - len(first)
    rows = rows_by_hash(out)
    assert set(rows) == expected_hashes(spec)
    assert all(rows[h] == first[h] for h in first)


def test_a_failing_point_is_a_row_and_the_others_keep_their_metrics(tmp_path):
    # 253.15 K passes the vehicle file's range but not the battery model (singular below 260.8 K):
    # the first point fails at run time, the second runs.
    spec = write(tmp_path, "street.yaml", "study: street\nvehicles: [nissan_leaf_40kwh]\ncycles: [nedc]\n"
                 "grid:\n  ambient_K: {values: [253.15, 298.15]}\n")
    code, summary = sweep(spec, out=str(tmp_path / "street.parquet"), workers=1, quiet=True)
    assert code == 0 and summary["counts"]["failed"] == 1
    rows = sorted(read_results(summary["out"]).to_pylist(), key=lambda r: r["index"])
    assert [r["status"] for r in rows] == ["error", "ok"]
    assert "Battery" in rows[0]["error"] and rows[0]["consumption_wh_per_km"] is None
    assert rows[1]["consumption_wh_per_km"] > 0 and rows[1]["error"] is None


@pytest.mark.parametrize(
    "text, line, key",
    [
        ("grid:\n  plant.J_W_kgm3: {values: [0.2]}\n", 4, "plant.J_W_kgm3"),          # unknown key
        ("grid:\n  sensor.T_m_s: {values: [1.0e-3, slow]}\n", 4, "sensor.T_m_s"),      # wrong type
        ("grid:\n  sensor.T_m_s: {values: []}\n", 4, "grid.sensor.T_m_s.values"),      # empty range
        ("grid:\n  sensor.T_m_s: {from: 1.0e-3, to: 2.0e-3, steps: 0}\n", 4, "grid.sensor.T_m_s.steps"),
        ("controllers: [PI]\ncontrolers: [LQ]\n", 4, "controlers"),                    # unknown spec key
    ],
)
def test_bad_spec_fails_before_any_task_naming_file_line_and_key(tmp_path, text, line, key):
    spec = write(tmp_path, "bad.yaml", "study: scenario\nscenario: torque-inversion\n" + text)
    out = tmp_path / "bad.parquet"
    start = time.monotonic()
    proc = run_cli([spec, "--workers", "1", "--out", str(out)])
    stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    assert proc.returncode == 2, stderr
    assert f"{spec}:{line}: {key}:" in stderr
    assert not out.exists(), "the output was created: the sweep started"
    assert time.monotonic() - start < 30  # no cluster was started


@pytest.mark.parametrize("env_value", ["1", "2", None])
def test_a_worker_runs_at_most_its_simulation_slots_at_once(monkeypatch, env_value):
    """Four task threads, three real points each: VELBENCH_SWEEP_SIMULATIONS=N holds the C++ runs
    to N at once (the slots' own count of runs at once); unset: no slots at all."""
    import threading

    import velbench.sweep.tasks as tasks

    if env_value is None:
        monkeypatch.delenv("VELBENCH_SWEEP_SIMULATIONS", raising=False)
    else:
        monkeypatch.setenv("VELBENCH_SWEEP_SIMULATIONS", env_value)
    monkeypatch.setattr(tasks, "_SLOTS", {})
    slots = tasks.simulation_slots()  # read at the task, after the module was imported
    points = expand_sweep(load_sweep_spec(DELAY_BOUNDARY))[:12]
    rows = []
    threads = [threading.Thread(target=lambda i=i: rows.extend(tasks.run_point(p) for p in points[i::4]))
               for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert len(rows) == 12 and all(r["status"] == "ok" for r in rows)
    assert all(0 < r["cpu_s"] <= r["wall_s"] * 1.05 + 1e-3 and r["task_s"] >= r["wall_s"] for r in rows)
    if env_value is None:
        assert slots is None
    else:
        assert (slots.count, slots.peak) == (int(env_value), int(env_value))


def _threads():
    return len(os.listdir("/proc/self/task"))


def test_the_simulation_threads_are_made_once_rethrow_a_failure_and_are_joined(tmp_path):
    """SimulationSlots(2) starts two threads of its own, and points run on them without a thread
    a point. A point that fails raises in the caller, and the threads run on. Dropping the slots
    joins their threads."""
    import gc

    from velbench._velbench import SimulationSlots, run_sweep_point

    spec = write(tmp_path, "street.yaml", "study: street\nvehicles: [nissan_leaf_40kwh]\ncycles: [nedc]\n"
                 "grid:\n  ambient_K: {values: [253.15, 298.15]}\n")
    failing, fine = expand_sweep(load_sweep_spec(spec))  # 253.15 K: the battery model fails at run time
    before = _threads()
    slots = SimulationSlots(2)
    assert _threads() == before + 2
    with pytest.raises(Exception, match="Battery"):
        run_sweep_point(failing, slots)
    results = [run_sweep_point(fine, slots) for _ in range(3)]
    assert all(r["metrics"]["consumption_wh_per_km"] > 0 and r["slot_wait_s"] >= 0 for r in results)
    assert _threads() == before + 2 and slots.peak == 1
    del slots
    gc.collect()
    assert _threads() == before


def test_a_forked_child_gets_simulation_threads_of_its_own(monkeypatch):
    """A forked child has its parent's SimulationSlots but not their threads: running on them is
    an error, not a wait for ever, and tasks.simulation_slots() makes the child its own."""
    import velbench.sweep.tasks as tasks
    from velbench._velbench import run_sweep_point

    monkeypatch.setenv("VELBENCH_SWEEP_SIMULATIONS", "1")
    monkeypatch.setattr(tasks, "_SLOTS", {})
    parents = tasks.simulation_slots()
    point = expand_sweep(load_sweep_spec(DELAY_BOUNDARY))[0]
    read, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: report in one byte, exit without pytest's teardown
        code = b"?"
        try:
            try:
                run_sweep_point(point, parents)
                code = b"r"  # ran on threads it does not have
            except RuntimeError as error:
                code = b"e" if "fork" in str(error) else b"m"
            own = tasks.simulation_slots()
            if own is not parents and run_sweep_point(point, own)["cpu_s"] > 0:
                code += b"o"
        finally:
            os.write(write_end, code)
            os._exit(0)
    os.close(write_end)
    _, status = os.waitpid(pid, 0)
    assert os.read(read, 8) == b"eo" and status == 0


SCRIPT_IMPORTING_THE_SWEEP = """\
import sys
from velbench._velbench import expand_sweep, load_sweep_spec
from velbench.sweep import runner, tasks  # at the top: each spawned worker imports this first


class Rows(list):
    add = list.append

    def flush(self):
        pass


if __name__ == "__main__":
    client, cluster = runner.connect(None, 1)
    try:
        runner.run_points(client, expand_sweep(load_sweep_spec(sys.argv[1]))[:8], Rows(), quiet=True)
        print(list(client.run(lambda: tasks.simulation_slots().peak).values()))
    finally:
        client.close()
        cluster.close()
"""


def test_a_script_that_imports_the_sweep_at_the_top_still_gets_one_simulation_a_worker(tmp_path):
    """Spawn imports the user's script in each worker before the nanny sets the worker's
    environment: the slot is made at the first task, so the worker still simulates one at a time."""
    script = write(tmp_path, "study.py", SCRIPT_IMPORTING_THE_SWEEP)
    spec = write(tmp_path, "grid.yaml", SMALL_GRID)
    done = subprocess.run([sys.executable, script, spec], capture_output=True, text=True, timeout=TIMEOUT_S)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split("\n")[-2] == "[1]"


def test_the_embedded_cluster_gives_each_worker_two_threads_and_one_simulation():
    from velbench.sweep.runner import connect

    client, cluster = connect(None, 1)
    try:
        def slots():
            import velbench.sweep.tasks as tasks

            return tasks.simulation_slots().count

        assert list(client.run(slots).values()) == [1]
        assert [w["nthreads"] for w in client.scheduler_info()["workers"].values()] == [2]
    finally:
        client.close()
        cluster.close()
