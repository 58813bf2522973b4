# SPDX-License-Identifier: Apache-2.0
"""The runs from Python give what the CLI gives: each summary equals `velbench ... --json` of the
same run (wall times and the CLI's output-file keys aside), and the recorded series is the CLI's
--csv, handed over as numpy views into the C++ series (no copy)."""
import csv
import os

import numpy as np
import pytest

import velbench

CLI_ONLY = {"wall_s", "street_wall_s", "csv", "incomplete_logs", "predictions_file"}


def same_run(py, cli):
    """The two summaries without wall times and the keys only the CLI writes (its files)."""
    strip = lambda d: {k: v for k, v in d.items() if k not in CLI_ONLY}  # noqa: E731
    return strip(py) == strip(cli)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def test_single_run_summary_and_series_equal_the_cli(cli, tmp_path):
    out = tmp_path / "ti.csv"
    expected = cli("scenario", "torque-inversion", "--controller", "PI", "--seed", "3", "--rate", "500",
                   "--quiet", "--csv", str(out))
    summary, series = velbench.run_scenario("torque-inversion", controller="PI", seed=3, record_rate_hz=500)
    assert same_run(summary, expected)
    columns, values = read_csv(out)
    assert list(series) == columns
    for i, name in enumerate(columns):
        np.testing.assert_array_equal(series[name], values[:, i], err_msg=name)


def test_series_are_views_into_one_buffer_not_copies():
    _, series = velbench.run_scenario("torque-inversion")
    arrays = list(series.values())
    first = arrays[0]
    stride = 8 * len(arrays)                            # row-major: one row of doubles per sample
    for k, a in enumerate(arrays):
        assert a.dtype == np.float64 and a.ndim == 1 and len(a) == len(first)
        assert not a.flags["OWNDATA"] and a.base is not None   # a view of memory numpy does not own
        assert not a.flags["WRITEABLE"]                         # the run's record, read-only
        assert a.strides == (stride,)
        # column k starts k doubles after column 0: the C++ TimeSeries' own buffer
        assert a.__array_interface__["data"][0] - first.__array_interface__["data"][0] == 8 * k


def test_series_outlive_the_summary_and_each_other():
    _, series = velbench.run_scenario("speed-ramp")
    t = series["t_s"]
    last = float(t[-1])
    del series                   # the capsule that owns the buffer lives as long as any array
    import gc
    gc.collect()
    assert float(t[-1]) == last and t[0] == 0.0


def test_delay_sweep_equals_the_cli(cli):
    expected = cli("scenario", "delay-sweep", "--draws", "12", "--quiet")
    summary, draws = velbench.run_scenario("delay-sweep", draws=12)
    assert same_run(summary, expected)
    assert len(draws["T_m_s"]) == 12
    assert list(draws["T_m_s"]) == [r["T_m_s"] for r in expected["runs"]]


def test_param_uncertainty_equals_the_cli(cli):
    expected = cli("scenario", "param-uncertainty", "--draws", "3", "--controller", "LQ", "--quiet")
    summary, draws = velbench.run_scenario("param-uncertainty", draws=3, controller="LQ")
    assert same_run(summary, expected)
    assert len(draws["stable"]) == 1 + 3 * 3


def test_analyze_equals_the_cli(cli):
    assert velbench.analyze(extra_delay_s=[0.0, 100e-6]) == cli("analyze", "--extra-delay", "0,100e-6")


def test_street_model_equals_the_cli(cli):
    expected = cli("replay", "--model", "street", "--mode", "forward", "--cycle", "wltc_class1",
                   "--vehicle", "nissan_leaf_40kwh", "--quiet")
    summary, series = velbench.run_street("wltc_class1", velbench.load_vehicle("nissan_leaf_40kwh"), mode="forward")
    assert same_run(summary, expected)
    assert summary["valid"]
    assert series["t_s"][-1] == pytest.approx(summary["duration_s"], abs=0.2)


def test_bench_replay_levels_equal_the_cli(cli, root):
    maneuver = os.path.join(root, "config", "maneuvers", "example_launch.csv")
    narx = os.path.join(root, "config", "narx", "virtual_vcu.narx")
    runs = {
        1: ({"maneuver": maneuver}, ["--maneuver", maneuver]),
        2: ({"cycle": "wltc_class1"}, ["--cycle", "wltc_class1"]),
        3: ({"cycle": "wltc_class1", "narx": narx}, ["--cycle", "wltc_class1", "--narx", narx]),
    }
    for level, (kwargs, args) in runs.items():
        expected = cli("replay", "--bench", "vel", "--level", str(level), *args, "--quiet")
        summary, series = velbench.run_bench_replay(level, **kwargs)
        assert same_run(summary, expected), level
        assert summary["level"] == level and len(series["t_s"]) > 100


def test_bench_replay_level_1_pedal_from_a_can_log_equals_the_cli(cli, root):
    maneuver = os.path.join(root, "config", "maneuvers", "example_launch.csv")
    log = os.path.join(root, "config", "maneuvers", "example_pedal.log")
    dbc = os.path.join(root, "config", "can", "velbench.dbc")
    expected = cli("replay", "--bench", "vel", "--level", "1", "--maneuver", maneuver, "--pedal-log", log,
                   "--dbc", dbc, "--pedal-signal", "VCU_Pedal.AccelPedal", "--quiet")
    summary, _ = velbench.run_bench_replay(1, maneuver=maneuver, pedal_log=log, dbc=dbc,
                                           pedal_signal="VCU_Pedal.AccelPedal")
    assert same_run(summary, expected)
    assert summary["pedal_log"]["path"] == log and summary["pedal_log"]["frames"] > 0
    default_dbc, _ = velbench.run_bench_replay(1, maneuver=maneuver, pedal_log=log)
    assert same_run(default_dbc, summary)
    without_log, _ = velbench.run_bench_replay(1, maneuver=maneuver)
    assert "pedal_log" not in without_log


def test_bench_replay_pedal_log_arguments_are_checked(root):
    maneuver = os.path.join(root, "config", "maneuvers", "example_launch.csv")
    with pytest.raises(ValueError, match="pedal_log"):
        velbench.run_bench_replay(2, cycle="wltc_class1", pedal_log="x.log")
    with pytest.raises(ValueError, match="pedal_log"):
        velbench.run_bench_replay(1, maneuver=maneuver, dbc="x.dbc")


def test_bench_replay_rejects_a_level_without_its_input():
    with pytest.raises(ValueError, match="narx"):
        velbench.run_bench_replay(3, cycle="wltc_class1")


def test_roller_equals_the_cli(cli):
    expected = cli("replay", "--bench", "roller", "--cycle", "nedc", "--friction", "none", "--quiet")
    summary, series = velbench.run_roller("nedc", friction="none")
    assert same_run(summary, expected)
    assert "t_s" in series


def test_narx_evaluation_equals_the_cli(cli, tmp_path, root):
    import subprocess
    subprocess.run([os.environ.get("VELBENCH_CLI", f"{root}/build/release/velbench"), "narx", "generate",
                    "--out", str(tmp_path), "--train-duration", "60"], check=True, capture_output=True)
    model = os.path.join(root, "config", "narx", "virtual_vcu.narx")
    data = str(tmp_path / "validation.csv")
    expected = cli("narx", "eval", "--model", model, "--data", data)
    summary, predictions = velbench.narx_evaluate(model, data)
    assert same_run(summary, expected)
    assert set(predictions) == {"t_s", "me_nm", "me_free_run_nm", "me_one_step_nm"}
    assert len(predictions["t_s"]) == expected["data"]["samples"]


def test_unknown_scenario_and_controller_are_value_errors():
    with pytest.raises(ValueError, match="unknown scenario"):
        velbench.run_scenario("no-such-scenario")
    with pytest.raises(ValueError):
        velbench.run_scenario("torque-inversion", controller="PID")
    assert "torque-inversion" in velbench.scenarios()


def test_narx_data_at_another_sample_period_fails_as_the_cli_does(tmp_path, root):
    import subprocess
    data = tmp_path / "at_50_hz.csv"
    rows = [f"{0.02 * k:.2f},{0.1 * k},{min(100.0, k)},{k},{0.5 * k}" for k in range(200)]
    data.write_text("t_s,vx_m_s,pedal_pct,omega_rad_s,me_nm\n" + "\n".join(rows) + "\n")
    model = os.path.join(root, "config", "narx", "virtual_vcu.narx")
    out = subprocess.run([os.environ.get("VELBENCH_CLI", f"{root}/build/release/velbench"), "narx", "eval",
                          "--model", model, "--data", str(data)], capture_output=True, text=True, check=False)
    assert out.returncode != 0
    with pytest.raises(RuntimeError, match="differs from the model's") as error:
        velbench.narx_evaluate(model, str(data))
    assert str(error.value) in out.stderr
