# SPDX-License-Identifier: Apache-2.0
"""Configurations from Python: overrides by dotted path change what runs on them, a bad override
is a velbench.ConfigError that names its file, line and key, as the CLI's error does."""
import pytest

import velbench


def test_default_config_loads_from_the_source_tree(root):
    cfg = velbench.load_bench_config()
    assert cfg.source_file.endswith("config/bench/default.yaml")
    assert cfg.step_s > 0


def test_an_override_changes_the_analysis():
    nominal = velbench.analyze()
    heavier = velbench.analyze(velbench.load_bench_config(overrides={"plant.J_W_kgm2": 0.2}))
    assert nominal["plant"]["J_W_kgm2"] != 0.2
    assert heavier["plant"]["J_W_kgm2"] == 0.2
    # the plant's poles move with its inertia
    assert heavier["plant"]["poles"] != nominal["plant"]["poles"]


def test_a_bad_override_value_is_a_located_config_error():
    with pytest.raises(velbench.ConfigError) as info:
        velbench.load_bench_config(overrides={"plant.J_W_kgm2": "heavy"})
    err = info.value
    assert isinstance(err, ValueError)
    assert err.file == "override"
    assert err.key == "plant.J_W_kgm2"
    assert isinstance(err.line, int)
    assert "plant.J_W_kgm2" in str(err)


def test_an_unknown_key_is_a_config_error_naming_it():
    with pytest.raises(velbench.ConfigError) as info:
        velbench.load_bench_config(overrides={"plant.no_such_key": 1.0})
    assert info.value.key == "plant.no_such_key"


def test_a_bad_file_value_names_the_file_and_line(tmp_path, root):
    text = open(f"{root}/config/bench/default.yaml").read()
    bad = tmp_path / "bad.yaml"
    lines = text.splitlines()
    index = next(i for i, line in enumerate(lines) if line.strip().startswith("J_W_kgm2:"))
    lines[index] = lines[index].split(":")[0] + ": -1"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(velbench.ConfigError) as info:
        velbench.load_bench_config(str(bad))
    assert info.value.file == str(bad)
    assert info.value.line == index + 1
    assert info.value.key.endswith("J_W_kgm2")


def test_same_error_text_as_the_cli(tmp_path, root):
    import os
    import subprocess
    bad = tmp_path / "bad.yaml"
    text = open(f"{root}/config/bench/default.yaml").read()
    bad.write_text(text.replace("J_W_kgm2:", "J_W_kgm2: -1 #", 1))
    with pytest.raises(velbench.ConfigError) as info:
        velbench.load_bench_config(str(bad))
    cli = os.environ.get("VELBENCH_CLI", f"{root}/build/release/velbench")
    out = subprocess.run([cli, "analyze", "--config", str(bad)], capture_output=True, text=True)
    assert out.returncode != 0
    assert str(info.value) in out.stderr


def test_vehicle_overrides():
    nominal = velbench.load_vehicle()
    leaf = velbench.load_vehicle("nissan_leaf_40kwh", {"battery.initial_soc": 0.5})
    assert leaf.name != nominal.name
    assert leaf.initial_soc == 0.5
    with pytest.raises(velbench.ConfigError) as info:
        velbench.load_vehicle(None, {"battery.initial_soc": "full"})
    assert info.value.key == "battery.initial_soc"
