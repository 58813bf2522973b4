# SPDX-License-Identifier: Apache-2.0
"""A run releases the GIL: while one is in flight in a thread, Python code in another thread keeps
running. Deterministic on a loaded 2-core machine: no timing ratio, only whether the main thread
ran at all inside the run's own time window (with the GIL held it cannot run there)."""
import threading
import time

import velbench


def progress_during(run):
    """How often the main thread ran Python code within the middle 80 % of `run()` in a thread."""
    window = {}

    def worker():
        window["start"] = time.perf_counter()
        run()
        window["end"] = time.perf_counter()

    t = threading.Thread(target=worker)
    samples = []
    t.start()
    while t.is_alive():
        samples.append(time.perf_counter())
    t.join()
    start, end = window["start"], window["end"]
    margin = 0.1 * (end - start)
    return sum(1 for s in samples if start + margin < s < end - margin), end - start


def test_main_thread_runs_while_a_scenario_is_in_flight():
    inside, seconds = progress_during(lambda: velbench.run_scenario("delay-sweep", draws=6))
    assert seconds > 0.05
    assert inside > 1000, f"main thread ran {inside} times during a {seconds:.3f} s run: GIL held?"


def test_main_thread_runs_during_a_street_replay_and_analyze():
    inside, _ = progress_during(lambda: velbench.run_street("wltc_class3b", mode="forward"))
    assert inside > 1000
    inside, _ = progress_during(lambda: [velbench.analyze() for _ in range(5)])
    assert inside > 100


def test_two_runs_in_threads_give_the_results_of_one():
    single, _ = velbench.run_scenario("torque-inversion", seed=7)
    results = [None, None]

    def run(i):
        results[i] = velbench.run_scenario("torque-inversion", seed=7)[0]

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    strip = lambda d: {k: v for k, v in d.items() if k != "wall_s"}  # noqa: E731
    assert strip(results[0]) == strip(single) == strip(results[1])
