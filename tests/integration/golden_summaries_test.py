#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Golden --json summaries of the main commands, compared field by field (CONTRIBUTING.md: results
stay bit for bit across refactors). Wall times and the version are left out of the comparison.

  golden_summaries_test.py --cli build/release/velbench            compare (ctest)
  golden_summaries_test.py --cli build/release/velbench --update   rewrite tests/golden/summaries/
  golden_summaries_test.py --cli ... --only hil_                   only the runs whose name has hil_
A run whose figures change on purpose regenerates the files in the same commit and says why.

The HIL lockstep tracking figures (hil_*): velbenchd (--daemon, default: velbenchd next to --cli)
in simulated lockstep time (--clock sim), with the configuration of the HIL test
(tests/integration/hil_test.cpp, Hil.TrackingDuringAManeuverInLockstep) on ports of its own, fed
  hil_lockstep_udp_wltc1: by `velbench ecu-sim --cycle wltc_class1 --duration 60 --clock sim` over
      the UDP CAN bus on loopback, as the HIL test wires them (ecu-sim, UDP transport, lockstep);
  hil_lockstep_log_wltc1: by the candump log tests/golden/hil/ecu_sim_wltc_class1_60s.candump.gz
      (what that ecu-sim run sends, recorded once by tests/golden/hil/record_ecu_sim_log.py) over a
      `log:FILE?fast` bus: no network, no second process.
Only the deterministic fields of the daemon's --json summary are kept: not the wake-up and compute
percentiles, the LCM counts or the warnings (wall clock and host). The UDP run checks that every
frame ecu-sim sent arrived; if one was lost (a loopback socket buffer overflowing on a loaded
machine) or the figures differ, it runs once more at a quarter of the playback speed, and that run
decides. The two runs' figures differ slightly, by design of the code they were taken from
(01e3a57): on a log bus the lockstep input reads frames in batches of 64 and stops once a batch
reaches the step's time, so a frame stamped with the same time as a batch's last frame is applied
one step (100 us) later; on UDP the tick's SIM_Clock frame closes the tick (tests/golden/hil/README.md).
"""
import argparse
import gzip
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GOLDEN = os.path.join(ROOT, "tests", "golden", "summaries")
IGNORED = {"wall_s", "street_wall_s", "version"}

# name -> arguments of `velbench` (each prints one JSON summary on stdout)
RUNS = {
    "replay_vel_l1_example": ["replay", "--bench", "vel", "--level", "1", "--maneuver", "config/maneuvers/example_launch.csv",
                              "--pedal-log", "config/maneuvers/example_pedal.log"],
    "replay_vel_l2_wltc3b": ["replay", "--bench", "vel", "--level", "2", "--cycle", "wltc_class3b"],
    "replay_vel_l3_wltc3b": ["replay", "--bench", "vel", "--level", "3", "--narx", "config/narx/virtual_vcu.narx",
                             "--cycle", "wltc_class3b"],
    "replay_street_backward_wltc3b": ["replay", "--model", "street", "--cycle", "wltc_class3b"],
    "replay_street_forward_wltc3b": ["replay", "--model", "street", "--mode", "forward", "--cycle", "wltc_class3b"],
    "replay_street_backward_nedc": ["replay", "--model", "street", "--cycle", "nedc"],
    "replay_roller_nedc": ["replay", "--bench", "roller", "--cycle", "nedc"],
}
for scenario in ["speed-ramp", "torque-inversion", "torque-inversion-ideal", "disturbance-levels", "noise",
                 "delay-sweep", "param-uncertainty", "two-wheel", "mismatch"]:
    RUNS["scenario_" + scenario] = ["scenario", scenario, "--controller", "LQI*"]

# HIL lockstep runs of velbenchd (module docstring); their summaries keep only deterministic fields.
HIL_LOG = os.path.join(ROOT, "tests", "golden", "hil", "ecu_sim_wltc_class1_60s.candump.gz")
HIL_ECU = ["ecu-sim", "--cycle", "wltc_class1", "--duration", "60", "--clock", "sim"]
HIL_SPEED = 10.0  # ecu-sim --speed: 6 s of wall time; the figures do not depend on it (lockstep)
HIL_DROPPED = {"compute_us", "wakeup_us", "lcm", "warnings"}
HIL_RUNS = ["hil_lockstep_udp_wltc1", "hil_lockstep_log_wltc1"]
# Ports of our own: hil_test.cpp takes 20000-40004, bench/daemon_latency.sh 30000-50004, and the
# kernel hands out 32768-60999 as ephemeral ports.
HIL_PORT = 61000 + (os.getpid() % 900) * 5


def flatten(value, path=""):
    if isinstance(value, dict):
        for key, item in value.items():
            if key not in IGNORED:
                yield from flatten(item, f"{path}.{key}" if path else key)
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from flatten(item, f"{path}[{i}]")
    else:
        yield path, value


def run(cli, args):
    proc = subprocess.run([cli] + args + ["--json", "--quiet"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    if proc.returncode not in (0, 4):  # the mismatch scenario trips by design (exit 4)
        raise RuntimeError(f"velbench {' '.join(args)}: exit {proc.returncode}\n{proc.stderr}")
    return json.loads(proc.stdout)


def hil_config(tmp, name, can_url, port=HIL_PORT, bench=None):
    """The HIL test's daemon configuration (hil_test.cpp, WriteConfig(.., 100.0)) on our ports (LCM on
    port + 4; drive_hil_test.py passes its own ports and bench files)."""
    path = os.path.join(tmp, name + ".yaml")
    with open(path, "w") as f:
        bench = bench or os.path.join(ROOT, "config", "bench", "default.yaml")
        f.write(f"bench: {bench}\nvehicle: a_class_research_ev\n"
                "realtime: {priority: 0, cpu: -1, lock_memory: false}\n"
                f"can: {{url: '{can_url}', dbc: '{os.path.join(ROOT, 'config', 'can', 'vehicle.dbc')}', "
                "input_timeout_s: 0.05}\n"
                f"lcm: {{url: 'udpm://239.255.76.67:{port + 4}?ttl=0', state_rate_hz: 100, stats_rate_hz: 10}}\n")
    return path


def hil_summary(proc_out, what):
    """The daemon's --json summary without its host- and wall-clock-dependent fields."""
    try:
        summary = json.loads(proc_out[proc_out.index("{"):])
    except ValueError as e:
        raise RuntimeError(f"{what}: no JSON summary ({e}):\n{proc_out}") from None
    return {k: v for k, v in summary.items() if k not in HIL_DROPPED}


def udp_bound(port):
    """True once a UDP socket is bound to 127.0.0.1:port (the daemon's CAN bus is open)."""
    try:
        with open("/proc/net/udp") as f:
            return any(line.split()[1] == f"0100007F:{port:04X}" for line in list(f)[1:])
    except OSError:
        return True  # no procfs: the caller has waited a moment already


def hil_udp_once(cli, daemon, tmp, speed, port=HIL_PORT, daemon_args=(), bench=None):
    """One UDP lockstep run (CAN on port, port + 1; LCM on port + 4; `daemon_args` added to velbenchd's,
    e.g. --hardware, and `bench` its bench file: drive_hil_test.py); returns (summary, why it cannot
    count or "")."""
    cfg = hil_config(tmp, "udp", f"udp:listen=127.0.0.1:{port},peer=127.0.0.1:{port + 1}", port, bench)
    out_path = os.path.join(tmp, "daemon_udp.out")
    with open(out_path, "w") as out:
        d = subprocess.Popen([daemon, "--config", cfg, "--clock", "sim", "--auto-start", "--json", *daemon_args],
                             cwd=ROOT, stdout=out, stderr=subprocess.STDOUT)
    try:
        end = time.monotonic() + 20.0
        time.sleep(0.05)
        while not udp_bound(port) and d.poll() is None and time.monotonic() < end:
            time.sleep(0.02)
        if d.poll() is not None:
            raise RuntimeError(f"velbenchd exited {d.returncode} at start:\n{open(out_path).read()}")
        ecu = subprocess.run([cli] + HIL_ECU + ["--speed", f"{speed:g}", "--bus",
                                                f"udp:listen=127.0.0.1:{port + 1},peer=127.0.0.1:{port}"],
                             cwd=ROOT, capture_output=True, text=True, timeout=600)
        if ecu.returncode != 0:
            raise RuntimeError(f"ecu-sim: exit {ecu.returncode}\n{ecu.stdout}{ecu.stderr}")
        rc = d.wait(timeout=120)
    finally:
        if d.poll() is None:
            d.kill()
            d.wait()
    text = open(out_path).read()
    if rc not in (0, 4):  # 4: ended in the safe state (a lost frame can trip the CAN watchdog)
        raise RuntimeError(f"velbenchd (UDP): exit {rc}\n{text}")
    summary = hil_summary(text, "velbenchd (UDP)")
    # "ecu-sim: N frames to URL, T s of CYCLE (...)": N counts the SIM_Clock frame of every 10 ms tick.
    m = re.search(r"ecu-sim: (\d+) frames to \S+ ([0-9.]+) s of", ecu.stdout)
    if m is None:
        raise RuntimeError(f"ecu-sim: unexpected summary line {ecu.stdout!r}")
    expected = int(m.group(1)) - (round(float(m.group(2)) / 0.01) + 1)
    if summary["can"]["frames"] != expected or summary["exit_reason"] != "end of maneuver (SIM_Clock)":
        return summary, (f"{summary['can']['frames']} of the {expected} frames ecu-sim sent arrived, exit reason "
                         f"{summary['exit_reason']!r}")
    return summary, ""


def hil_run(name, cli, daemon, want=None):
    """The summary of one HIL run. `want` (the golden, when comparing) decides whether a UDP run is
    repeated slower: a lost datagram changes the figures, a real change stays at any speed."""
    tmp = tempfile.mkdtemp(prefix="velbench_golden_hil_")
    try:
        if name == "hil_lockstep_log_wltc1":
            log = os.path.join(tmp, "ecu_sim_wltc_class1_60s.candump")
            with gzip.open(HIL_LOG, "rb") as src, open(log, "wb") as dst:
                shutil.copyfileobj(src, dst)
            cfg = hil_config(tmp, "log", f"log:{log}?fast")
            proc = subprocess.run([daemon, "--config", cfg, "--clock", "sim", "--auto-start", "--json"], cwd=ROOT,
                                  capture_output=True, text=True, timeout=300)
            if proc.returncode not in (0, 4):
                raise RuntimeError(f"velbenchd (log): exit {proc.returncode}\n{proc.stdout}{proc.stderr}")
            return hil_summary(proc.stdout, "velbenchd (log)")
        summary, lost = hil_udp_once(cli, daemon, tmp, HIL_SPEED)
        differs = want is not None and any(not same(a, b) for a, b in zip_fields(want, summary))
        if lost or differs:
            print(f"{name}: {lost or 'differs from the golden'} at --speed {HIL_SPEED:g}; once more at "
                  f"--speed {HIL_SPEED / 4:g}")
            summary, lost = hil_udp_once(cli, daemon, tmp, HIL_SPEED / 4)
            if lost:
                raise RuntimeError(f"{name}: again {lost}")
        return summary
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b and type(a) is type(b)


def zip_fields(want, have):
    """(golden, now) for every flattened field of either summary."""
    w, h = dict(flatten(want)), dict(flatten(have))
    return [(w.get(k), h.get(k)) for k in sorted(set(w) | set(h))]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--daemon", help="velbenchd (default: velbenchd in the folder of --cli)")
    parser.add_argument("--update", action="store_true")
    parser.add_argument("--only", default="", help="only the runs whose name contains this")
    o = parser.parse_args()
    daemon = o.daemon or os.path.join(os.path.dirname(os.path.abspath(o.cli)), "velbenchd")
    names = [n for n in list(RUNS) + HIL_RUNS if o.only in n]
    if any(n in HIL_RUNS for n in names) and not os.access(daemon, os.X_OK):
        parser.error(f"no velbenchd at {daemon} (--daemon)")
    failures = 0
    for name in names:
        path = os.path.join(GOLDEN, name + ".json")
        if name in HIL_RUNS:
            want = None
            if not o.update and os.path.exists(path):
                with open(path) as f:
                    want = json.load(f)
            got = hil_run(name, o.cli, daemon, want)
        else:
            got = run(o.cli, RUNS[name])
        if o.update:
            with open(path, "w") as f:
                json.dump(got, f, indent=1, sort_keys=True)
                f.write("\n")
            continue
        with open(path) as f:
            want = dict(flatten(json.load(f)))
        have = dict(flatten(got))
        diffs = [(k, want.get(k, "<missing>"), have.get(k, "<missing>")) for k in sorted(set(want) | set(have))
                 if not same(want.get(k), have.get(k))]
        print(f"{name}: {'identical' if not diffs else f'{len(diffs)} fields differ'} ({len(want)} fields)")
        for k, w, h in diffs[:20]:
            print(f"    {k}: golden {w!r}, now {h!r}")
        failures += bool(diffs)
    if not o.update:
        print(f"{len(names) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
