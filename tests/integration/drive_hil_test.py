#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 16, the drives in another process: velbenchd, `velbench drive-sim` and `velbench ecu-sim` as
three processes on loopback through the UDP drive backend (docs/drive-protocol.md).

  tracking   a WLTC class-1 minute in lockstep (--clock sim), as the golden HIL run is done
             (golden_summaries_test.py: its configuration, its run, its deterministic fields):
             delay_cycles=0 equals the in-process golden hil_lockstep_udp_wltc1 field by field;
             delay_cycles=1 (one fieldbus cycle) has the same car, references and CAN traffic (steps,
             frames, torque commands, distance, end) and differs only in the bench's figures (tracking,
             energy), each by a small, non-zero fraction (< 0.1 %), as one period of dead time does:
             an in-process run with T_m + 100 us (the loop `velbench analyze --extra-delay 100e-6`
             analyses: stable, LQI's phase margin 1.3 degrees less) moves them by the same order. The
             transport also delays the hub moment the moment loop integrates (T_m only the encoder
             speed): its moment figure moves more. Both track (the RMSE bounds below), no trip, no
             missed or stale cycle, every frame answered. The exact one-period-old equivalence is
             drive_test's LockstepDelay1IsTheInProcessLoopWithAOnePeriodOldMeasurement.
  drive-kill drive-sim killed (SIGKILL) during a lockstep maneuver: velbenchd faults ("safe state:
             drive fault", exit 4) at the first period over max_missed (drives.max_consecutive_missed
             == max_missed + 1), after about (max_missed + 1) lockstep timeouts of wall time.
  daemon-kill velbenchd killed (SIGKILL) on the real clock: drive-sim's watchdog line on stderr within
             [watchdog, watchdog + margin] of silence, seen that soon after the kill; its --json counts
             the trip and the machines are torque-free.
Ports 50100-52999 from the pid (golden: 61000+, hil_test 20000-40004, daemon_latency.sh 30000-50004).

    python3 tests/integration/drive_hil_test.py --cli build/release/velbench [--only tracking]
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import golden_summaries_test as golden  # noqa: E402  (its HIL configuration, run and comparison)

ROOT = golden.ROOT
PORT = 50100 + (os.getpid() % 570) * 5  # CAN port, port + 1; drives port + 2, port + 3; LCM port + 4
SPEED = 2.0  # ecu-sim --speed: 30 s of wall time; the daemon over UDP manages ~36k periods/s here
MIN_CAN_FRAMES = 15000  # what ecu-sim sends a minute of WLTC class 1 (the golden's can.frames)
# Tracking bounds of the WLTC class-1 minute (the golden: 0.040 rad/s, 1.02 N*m): both runs track.
SPEED_RMSE_MAX_RAD_S, MOMENT_RMSE_MAX_NM = 0.05, 1.25
# One period of dead time moves a figure by less than this fraction (both the transport's and T_m's).
ONE_PERIOD_REL_MAX = 1e-3
# drive-sim's watchdog is on wall time: a lockstep daemon waiting for ecu-sim sends KeepAlives, but on
# a loaded machine a process can be descheduled for longer than drive-sim's 20 ms (seen: a 1.5 s
# round trip): the lockstep runs keep the watchdog out of the way; daemon-kill tests it.
TRACKING_WATCHDOG_S = 5.0
WATCHDOG_MARGIN_MS = 30.0  # drive-sim's watchdog line: silence within [watchdog, watchdog + this]


def drives_url(delay_cycles, **extra):
    keys = "".join(f",{k}={v}" for k, v in extra.items())
    return f"udp:listen=127.0.0.1:{PORT + 2},peer=127.0.0.1:{PORT + 3},delay_cycles={delay_cycles}{keys}"


class DriveSim:
    """`velbench drive-sim` on the drives' ports; started before velbenchd (its Configure connects)."""

    def __init__(self, cli, watchdog_s):
        self.proc = subprocess.Popen([cli, "drive-sim", "--listen", f"127.0.0.1:{PORT + 3}", "--peer",
                                      f"127.0.0.1:{PORT + 2}", "--watchdog", str(watchdog_s), "--json"],
                                     cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stderr.readline()
        assert line.startswith("drive-sim: drives on"), line

    def stop(self):
        """SIGTERM; returns (its --json summary, the rest of its stderr)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        out, err = self.proc.communicate(timeout=10)
        assert self.proc.returncode == 130, (self.proc.returncode, err)
        return json.loads(out), err

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.communicate(timeout=10)


def tracking_run(cli, daemon, tmp, delay_cycles):
    """A WLTC class-1 minute over drive-sim; once more at half the speed if CAN frames were lost."""
    speed = SPEED
    for attempt in range(2):
        sim = DriveSim(cli, TRACKING_WATCHDOG_S)
        try:
            summary, lost = golden.hil_udp_once(cli, daemon, tmp, speed, PORT,
                                                ["--hardware", drives_url(delay_cycles)])
        finally:
            drives, _ = sim.stop()
        if summary["can"]["frames"] >= MIN_CAN_FRAMES and not lost:
            return summary, drives
        print(f"delay_cycles={delay_cycles}: {lost or summary['can']['frames']} at --speed {speed:g} (drives: "
              f"{summary['drives']['error'] or 'no error'}, drive-sim watchdog trips {drives['trips']})"
              + ("; once more at half the speed" if attempt == 0 else ""))
        speed /= 2
    raise AssertionError(f"delay_cycles={delay_cycles}: CAN frames lost twice")


def in_process_tm_run(cli, daemon, tmp, extra_s):
    """The in-process bench (--hardware sim) with the measurement dead time T_m + extra_s; also T_m."""
    src = os.path.join(ROOT, "config", "bench", "default.yaml")
    text = open(src).read()
    m = re.search(r"^(\s*T_m_s:\s*)([0-9.eE+-]+)", text, re.M)
    assert m, f"{src}: no sensor.T_m_s"
    bench = os.path.join(tmp, "bench_tm.yaml")
    with open(bench, "w") as f:
        f.write(text[:m.start(2)] + repr(float(m.group(2)) + extra_s) + text[m.end(2):])
    for speed in (5 * SPEED, SPEED):  # no drives over UDP: the daemon keeps up with 10x
        summary, lost = golden.hil_udp_once(cli, daemon, tmp, speed, PORT, ["--hardware", "sim"], bench)
        if not lost:
            return summary, float(m.group(2))
        print(f"in-process, T_m + {extra_s:g} s: {lost} at --speed {speed:g}")
    raise AssertionError(f"in-process T_m + {extra_s:g} s: {lost}")


def differing(want, have):
    """(field, golden, now) for each of the golden's deterministic fields that differs."""
    w, h = dict(golden.flatten(want)), dict(golden.flatten(have))
    return [(k, w[k], h.get(k, "<missing>")) for k in sorted(w) if not golden.same(w[k], h.get(k))]


def figures(s):
    return {"speed RMSE FL rad/s": s["tracking"]["speed_rmse_rad_s"][0],
            "speed RMSE FR rad/s": s["tracking"]["speed_rmse_rad_s"][1],
            "moment RMSE N*m": s["tracking"]["drive_moment_rmse_nm"], "energy J": s["energy_j"],
            "distance m": s["distance_m"]}


def check_link(name, s, drives_json, delay_cycles):
    d = s["drives"]
    assert d["missed_cycles"] == 0 and d["stale_cycles"] == 0 and d["malformed"] == 0, (name, d)
    # Every frame arrived and was answered; the replies to the last 1 + delay_cycles frames may not have
    # been read when the run ended (a period's Read waits for the reply it uses, not for later ones).
    assert d["error"] == "" and 0 <= d["frames_sent"] - d["replies_received"] <= 1 + delay_cycles, (name, d)
    assert drives_json["frames"] == d["frames_sent"] and drives_json["send_failures"] == 0, (name, drives_json)
    assert drives_json["malformed"] == 0, (name, drives_json)
    assert drives_json["commands_lost"] == 0 and drives_json["watchdog_trips"] == 0, (name, drives_json)
    assert drives_json["cycles"] == s["steps"], (name, drives_json["cycles"], s["steps"])


def test_tracking(cli, daemon, tmp):
    with open(os.path.join(golden.GOLDEN, "hil_lockstep_udp_wltc1.json")) as f:
        want = json.load(f)
    d0, sim0 = tracking_run(cli, daemon, tmp, 0)
    d1, sim1 = tracking_run(cli, daemon, tmp, 1)
    tm, tm_s = in_process_tm_run(cli, daemon, tmp, 1e-4)
    runs = [("in-process (golden)", want), ("UDP delay_cycles=0", d0), ("UDP delay_cycles=1", d1),
            (f"in-process T_m {(tm_s + 1e-4) * 1e3:.1f} ms", tm)]
    print(f"{'':24}" + "".join(f"{n:>26}" for n, _ in runs))
    for key in figures(want):
        print(f"{key:24}" + "".join(f"{figures(s)[key]:26.12g}" for _, s in runs))
    print(f"{'drives round trip us':24}{'':26}" + "".join(
        f"{'p50 %d, p99 %d, max %d' % tuple(s['drives']['round_trip_us'][q] for q in ('p50', 'p99', 'max')):>26} "
        for s in (d0, d1)))
    margins = analyze_one_period(cli)
    diffs = differing(want, d0)
    assert not diffs, f"delay_cycles=0 differs from the in-process golden: {diffs[:10]}"
    check_link("delay_cycles=0", d0, sim0, 0)
    check_link("delay_cycles=1", d1, sim1, 1)
    # One cycle of transport changes neither the car nor its references: the same steps, CAN traffic,
    # torque commands, distance and end; only the bench's loop (tracking, energy) differs.
    changed = {k for k, _, _ in differing(want, d1)}
    assert changed and changed <= {"tracking.speed_rmse_rad_s[0]", "tracking.speed_rmse_rad_s[1]",
                                   "tracking.drive_moment_rmse_nm", "energy_j"}, changed
    for name, s in (("delay_cycles=1", d1), ("T_m + 100 us", tm)):
        assert s["trip_reason"] == want["trip_reason"] and s["exit_reason"] == want["exit_reason"], (name, s)
        for i in range(2):
            assert s["tracking"]["speed_rmse_rad_s"][i] < SPEED_RMSE_MAX_RAD_S, (name, s["tracking"])
        assert s["tracking"]["drive_moment_rmse_nm"] < MOMENT_RMSE_MAX_NM, (name, s["tracking"])
        # One period (100 us) more dead time, on the transport or in the sensor: a small, non-zero change.
        for key in ("speed RMSE FL rad/s", "moment RMSE N*m", "energy J"):
            rel = abs(figures(s)[key] - figures(want)[key]) / abs(figures(want)[key])
            assert 0 < rel < ONE_PERIOD_REL_MAX, (name, key, rel)
    # T_m delays only the encoder speed; the transport also the hub moment that the moment loop
    # integrates (M*_drive = k_FF M_ref + k_I int(M_ref - M_sum)): its moment figure moves more.
    dm = [abs(s["tracking"]["drive_moment_rmse_nm"] - want["tracking"]["drive_moment_rmse_nm"]) for s in (d1, tm)]
    assert dm[0] > dm[1], dm
    keys = ("speed RMSE FL rad/s", "moment RMSE N*m", "energy J")
    print("delay_cycles=1 vs the golden: " + ", ".join(
        f"{k} {100 * (figures(d1)[k] / figures(want)[k] - 1):+.4f} %" for k in keys) + f"; {margins}")


def analyze_one_period(cli):
    """What `velbench analyze --extra-delay 100e-6` says of one period more dead time (LQI, the loop of
    LQI*): stable, a phase margin within 2 degrees, the stability limit many cycles away."""
    proc = subprocess.run([cli, "analyze", "--extra-delay", "100e-6", "--json"], cwd=ROOT, capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    a = json.loads(proc.stdout)
    now, late = a["controllers"]["LQI"], a["extra_delay"][0]["controllers"]["LQI"]
    assert a["extra_delay"][0]["all_stable"] and late["stable"], a["extra_delay"]
    assert 0 < now["phase_margin_deg"] - late["phase_margin_deg"] < 2.0, (now["phase_margin_deg"], late)
    assert late["Tm_margin_s"] > 20 * 1e-4, late  # > 20 periods of dead time left
    return (f"analyze --extra-delay 100e-6: LQI phase margin {now['phase_margin_deg']:.2f} -> "
            f"{late['phase_margin_deg']:.2f} deg, {late['Tm_margin_s'] * 1e3:.2f} ms of T_m left, stable")


def test_drive_kill(cli, daemon, tmp, max_missed=3, timeout_s=0.05):
    """drive-sim SIGKILLed mid-maneuver: FAULT at the first period over max_missed."""
    cfg = golden.hil_config(tmp, "kill", f"udp:listen=127.0.0.1:{PORT},peer=127.0.0.1:{PORT + 1}", PORT)
    sim = DriveSim(cli, TRACKING_WATCHDOG_S)
    out_path = os.path.join(tmp, "daemon_kill.out")
    with open(out_path, "w") as out:
        d = subprocess.Popen([daemon, "--config", cfg, "--clock", "sim", "--auto-start", "--duration", "60", "--json",
                              "--hardware", drives_url(0, max_missed=max_missed, lockstep_timeout_s=timeout_s)],
                             cwd=ROOT, stdout=out, stderr=subprocess.STDOUT)
    ecu = None
    try:
        time.sleep(0.5)
        assert d.poll() is None, open(out_path).read()
        ecu = subprocess.Popen([cli] + golden.HIL_ECU + ["--speed", "1", "--quiet", "--bus",
                                                         f"udp:listen=127.0.0.1:{PORT + 1},peer=127.0.0.1:{PORT}"],
                               cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.5)  # the maneuver runs, in lockstep with the car
        assert d.poll() is None and ecu.poll() is None, open(out_path).read()
        killed = time.monotonic()
        sim.proc.kill()
        rc = d.wait(timeout=20)
        ended_s = time.monotonic() - killed
    finally:
        for p in (d, ecu):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()
        sim.kill()
    text = open(out_path).read()
    s = golden.hil_summary(text, "velbenchd (drive-sim killed)")
    print(f"drive-sim killed: velbenchd exit {rc} {ended_s:.2f} s later; {s['exit_reason']!r}, "
          f"trip {s['trip_reason']!r}, "
          f"{s['steps']} steps; drives {json.dumps(s['drives'])}")
    dr = s["drives"]
    assert rc == 4, (rc, text)
    assert s["exit_reason"] == "safe state: drive fault" and s["trip_reason"] == "drive fault", s
    assert dr["max_consecutive_missed"] == max_missed + 1, dr
    assert dr["missed_cycles"] == max_missed + 1 and dr["stale_cycles"] == 0, dr  # none before the kill
    assert dr["state"] == "error" and f"more than {max_missed} periods in a row without" in dr["error"], dr
    # (max_missed + 1) lockstep waits of timeout_s each, then the ramp-down and the summary.
    assert (max_missed + 1) * timeout_s <= ended_s < 5.0, ended_s


def test_daemon_kill(cli, daemon, tmp, watchdog_s=0.05):
    """velbenchd SIGKILLed on the real clock (10 kHz frames until then): drive-sim's watchdog trips."""
    cfg = golden.hil_config(tmp, "real", f"udp:listen=127.0.0.1:{PORT},peer=127.0.0.1:{PORT + 1}", PORT)
    sim = DriveSim(cli, watchdog_s)
    try:
        # Live, on a loaded machine without real-time priority, an overrun's catch-up periods can miss
        # more than 5 replies in a row (a drive fault ends a batch run): the link's limit is not this test's.
        url = drives_url(1, max_missed=1000000)
        d = subprocess.Popen([daemon, "--config", cfg, "--auto-start", "--duration", "30", "--hardware", url],
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        time.sleep(1.0)  # the car is absent: the daemon holds standstill, frames at 10 kHz
        assert d.poll() is None, d.communicate()[0]
        d.kill()
        killed = time.monotonic()
        d.communicate(timeout=10)
        line = sim.proc.stderr.readline()  # blocks until the watchdog trips
        seen_s = time.monotonic() - killed
        summary, _ = sim.stop()
    finally:
        if d.poll() is None:
            d.kill()
        sim.kill()
    m = re.fullmatch(r"drive-sim: watchdog: no command for ([0-9.]+) ms, machines torque-free\n", line)
    assert m, line
    silence_ms = float(m.group(1))
    print(f"velbenchd killed: {line.strip()!r} {seen_s * 1e3:.1f} ms after the kill "
          f"(watchdog {watchdog_s * 1e3:g} ms); "
          f"drive-sim: {summary['cycles']} cycles, trips {summary['trips']}, torque_free {summary['torque_free']}")
    assert watchdog_s * 1e3 <= silence_ms <= watchdog_s * 1e3 + WATCHDOG_MARGIN_MS, silence_ms
    assert seen_s * 1e3 <= watchdog_s * 1e3 + WATCHDOG_MARGIN_MS, seen_s
    assert summary["cycles"] > 5000, summary  # it was cycling at 10 kHz (1 s)
    assert summary["watchdog_trips"] == 1 and summary["torque_free"] and summary["watchdog_latched"], summary
    assert abs(summary["trips"][0]["silence_s"] * 1e3 - silence_ms) < 0.1, summary


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--daemon", help="velbenchd (default: velbenchd in the folder of --cli)")
    ap.add_argument("--only", default="", help="only the tests whose name contains this")
    o = ap.parse_args()
    daemon = o.daemon or os.path.join(os.path.dirname(os.path.abspath(o.cli)), "velbenchd")
    tests = {"tracking": test_tracking, "drive-kill": test_drive_kill, "daemon-kill": test_daemon_kill}
    for name, test in tests.items():
        if o.only not in name:
            continue
        start = time.monotonic()
        with tempfile.TemporaryDirectory(prefix="velbench_drive_hil_") as tmp:
            test(o.cli, daemon, tmp)
        print(f"{name}: passed in {time.monotonic() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
