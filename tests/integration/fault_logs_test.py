#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 17 item 5, faults of the output logs (docs/exit-codes.md; the flush policy in
io/lcm_log_writer.hpp, io/csv_writer.hpp, rt/lcm_publisher.hpp):

  disk-full-replay-lcm  `velbench replay --bench vel --lcm-log` under a file-size limit (RLIMIT_FSIZE,
                        SIGXFSZ left at its default: the program ignores it itself) hit mid-run: the
                        replay goes on to its end with the same figures as a run without the limit,
                        the log ends exactly at its last complete record (no torn one), the summary
                        (--json and text) names the log, its record count and last time, exit 7.
  disk-full-replay-csv  the same for --csv (written after the run): FILE.partial keeps the header and
                        complete rows only, no FILE, the summary names it, exit 7.
  disk-full-daemon-lcm  velbenchd --auto-start --lcm-log in lockstep (a candump log as the car): the
                        maneuver runs to its end with the figures of a run without the limit, the log
                        ends at its last complete record, the summary names it, exit 7. (velbenchd
                        writes no CSV.)
  kill-replay           SIGKILL of `velbench replay` while its LCM log grows, then while it writes its
                        CSV: lcm.EventLog reads every complete event and stops cleanly; at most one torn
                        record follows; the log grew at least every flush interval (0.1 s) + margin
                        while the run went on; every CSV line but possibly the last parses.
  kill-daemon           SIGKILL of velbenchd (lockstep, a paced candump log) while it logs: every message
                        a live subscriber received more than flush interval + margin before the kill is
                        in the log, which EventLog reads up to its last complete event.
  stall-subscriber      a Python LCM subscriber that stops calling handle() for 2 s during a lockstep
                        run: the daemon's figures, steps, overruns (0) and LCM counts equal those of the
                        run without it, its queue drops nothing (lcm.dropped 0), and the subscriber sees
                        its own losses as sequence gaps: received + gaps = the messages published.

Ports 53000-54999 from the pid (golden 61000+, drive_hil 50100-52999, hil_test 20000-40004).

    python3 tests/integration/fault_logs_test.py --cli build/release/velbench --daemon build/release/velbenchd \
        --only disk-full-replay-lcm
"""
import argparse
import gzip
import json
import os
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import golden_summaries_test as golden  # noqa: E402  (the HIL configuration and its candump log)

try:
    import lcm
    from velbench import (bench_command_ack_t, bench_state_t, bench_status_t, can_inputs_t, controller_status_t,
                          energy_state_t, loop_stats_t, run_summary_t)
except ImportError as e:
    print(f"skipped: python module lcm or the velbench bindings not available ({e})")
    sys.exit(77)

ROOT = golden.ROOT
PORT = 53000 + (os.getpid() % 400) * 5  # the daemon's LCM on PORT + 4 (golden.hil_config)
EXIT_LOG_INCOMPLETE = 7  # core::kExitLogIncomplete
FLUSH_INTERVAL_S = 0.1   # LcmPublisherOptions::log_flush_interval_s, LcmReplayRecorder::kFlushInterval_s
# Scheduling on a loaded 2-CPU machine (ctest -j2): a flush may come this much later than due.
FLUSH_MARGIN_S = 0.25
REPLAY = ["replay", "--bench", "vel", "--cycle", "config/cycles/wltc_class1.csv", "--quiet"]
LIMIT_BYTES = 300000  # hit after a few simulated seconds by the replay's and the daemon's LCM log
TYPES = {"STATE": bench_state_t, "ENERGY": energy_state_t, "STATUS": bench_status_t,
         "CONTROLLER": controller_status_t, "CAN_INPUTS": can_inputs_t, "LOOP_STATS": loop_stats_t,
         "SUMMARY": run_summary_t, "COMMAND_ACK": bench_command_ack_t}
LCM_HEADER = struct.Struct(">IqqII")  # lcm eventlog: magic, event number, timestamp, channel and data lengths
LCM_MAGIC = 0xEDA1DA01


def file_size_limit(limit):
    """preexec_fn: RLIMIT_FSIZE = limit; SIGXFSZ at its default (the program must ignore it itself)."""
    def apply():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL)
    return apply


def raw_records(path):
    """Our own reading of an LCM log: [(eventnum, timestamp, channel, data)], and the bytes after the
    last complete record (a torn tail)."""
    data = open(path, "rb").read()
    records, pos = [], 0
    while pos + LCM_HEADER.size <= len(data):
        magic, num, utime, chlen, dlen = LCM_HEADER.unpack_from(data, pos)
        assert magic == LCM_MAGIC, f"{path}: bad magic at byte {pos}"
        end = pos + LCM_HEADER.size + chlen + dlen
        if end > len(data):
            break
        channel = data[pos + LCM_HEADER.size:pos + LCM_HEADER.size + chlen].decode()
        records.append((num, utime, channel, data[end - dlen:end]))
        pos = end
    return records, len(data) - pos


def event_log(path):
    """What lcm.EventLog reads: [(eventnum, timestamp, channel, seq)]; it must stop cleanly."""
    out = []
    for ev in lcm.EventLog(path, "r"):
        msg = TYPES[ev.channel.split("VELBENCH_", 1)[1]].decode(ev.data)
        out.append((ev.eventnum, ev.timestamp, ev.channel, msg.seq))
    return out


def check_log_prefix(path, records=None, last_t_s=None, torn_allowed=False):
    """The log decodes with EventLog up to its last complete record, event numbers 0, 1, ...,
    per channel seq 0, 1, ...; returns the EventLog events."""
    raw, tail = raw_records(path)
    assert torn_allowed or tail == 0, f"{path}: {tail} bytes of a torn record after {len(raw)} complete ones"
    assert not raw or tail < LCM_HEADER.size + 1000 + max(len(r[3]) for r in raw), f"{path}: more than one torn record"
    events = event_log(path)
    assert [e[:3] for e in events] == [r[:3] for r in raw], f"{path}: EventLog and the raw records differ"
    assert [e[0] for e in events] == list(range(len(events))), f"{path}: event numbers not 0, 1, ..."
    next_seq = {}
    for num, _, channel, seq in events:
        assert seq == next_seq.get(channel, 0), f"{path}: event {num} {channel} seq {seq}"
        next_seq[channel] = seq + 1
    if records is not None:
        assert len(events) == records, f"{path}: {len(events)} events, the summary says {records}"
    if last_t_s is not None:
        assert events and abs(events[-1][1] * 1e-6 - last_t_s) < 1e-9, (events[-1] if events else None, last_t_s)
    return events


def run(args, limit=None, timeout=600):
    return subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=timeout,
                          preexec_fn=file_size_limit(limit) if limit else None)


def json_out(proc):
    return json.loads(proc.stdout[proc.stdout.index("{"):])


def figures(summary, drop):
    """The summary without the fields that describe the logs or the wall clock."""
    return {k: v for k, v in summary.items() if k not in drop}


REPLAY_DROP = {"wall_s", "lcm_log", "csv", "incomplete_logs"}


def disk_full_replay(cli, tmp, kind):
    out = os.path.join(tmp, "replay." + ("lcmlog" if kind == "lcm_log" else "csv"))
    flag = ["--lcm-log" if kind == "lcm_log" else "--csv", out]
    clean = run([cli] + REPLAY + flag + ["--json"])
    assert clean.returncode == 0, (clean.returncode, clean.stderr)
    clean_json = json_out(clean)
    full_size = os.path.getsize(out)
    assert full_size > 2 * LIMIT_BYTES, full_size
    os.remove(out)
    limited = run([cli] + REPLAY + flag + ["--json"], LIMIT_BYTES)
    assert limited.returncode == EXIT_LOG_INCOMPLETE, (limited.returncode, limited.stderr)
    j = json_out(limited)
    assert figures(j, REPLAY_DROP) == figures(clean_json, REPLAY_DROP), "the replay's figures changed"
    [entry] = j["incomplete_logs"]
    assert entry["log"] == kind and "EFBIG" in entry["error"], entry
    assert "LOG INCOMPLETE" in limited.stderr and "EFBIG" in limited.stderr, limited.stderr
    if kind == "lcm_log":
        assert entry["path"] == out and j["lcm_log"]["complete"] is False and j["lcm_log"]["events"] == entry["records"]
        size = os.path.getsize(out)
        events = check_log_prefix(out, entry["records"], entry["last_t_s"])
        print(f"replay, LCM log limited to {LIMIT_BYTES} bytes: exit 7, {len(events)} complete events "
              f"({size} bytes, no torn record), the last at t = {entry['last_t_s']} s of {j['duration_s']} s")
    else:
        assert entry["path"] == out + ".partial" and not os.path.exists(out), entry
        lines = open(entry["path"]).read().split("\n")
        assert lines[-1] == "", "the .partial does not end on a complete line"
        header, rows = lines[0].split(","), [list(map(float, line.split(","))) for line in lines[1:-1]]
        assert all(len(r) == len(header) for r in rows) and len(rows) == entry["records"], (len(rows), entry)
        assert rows[-1][header.index("t_s")] == entry["last_t_s"], (rows[-1][0], entry)
        print(f"replay, CSV limited to {LIMIT_BYTES} bytes: exit 7, {len(rows)} complete rows of "
              f"{os.path.getsize(entry['path'])} bytes, the last at t = {entry['last_t_s']} s")
    text = run([cli] + REPLAY + flag, LIMIT_BYTES)
    assert text.returncode == EXIT_LOG_INCOMPLETE, (text.returncode, text.stderr)
    assert re.search(rf"INCOMPLETE +{kind} {re.escape(entry['path'])}: {entry['records']} complete", text.stdout), \
        text.stdout
    if kind == "csv":  # the street model's CSV (and every other command's) through the same writer
        street = os.path.join(tmp, "street.csv")
        proc = run([cli, "replay", "--model", "street", "--cycle", "config/cycles/wltc_class3b.csv", "--quiet", "--csv",
                    street], LIMIT_BYTES)
        assert proc.returncode == EXIT_LOG_INCOMPLETE and "LOG INCOMPLETE" in proc.stderr, (proc.returncode, proc.stderr)
        kept = open(street + ".partial").read()
        assert kept.endswith("\n") and not os.path.exists(street), "the street CSV is torn or was committed"
        m = re.search(r"it keeps (\d+) complete rows", proc.stderr)
        assert m and int(m.group(1)) == kept.count("\n") - 1, (proc.stderr, kept.count("\n"))
        print(f"replay --model street, CSV limited: exit 7, {m.group(1)} complete rows kept")


def candump_log(tmp):
    path = os.path.join(tmp, "ecu_sim_wltc_class1_60s.candump")
    if not os.path.exists(path):
        with gzip.open(golden.HIL_LOG, "rb") as src, open(path, "wb") as dst:
            shutil.copyfileobj(src, dst)
    return path


def daemon_args(daemon, tmp, can_option, extra=()):
    cfg = golden.hil_config(tmp, "fault_logs", f"log:{candump_log(tmp)}?{can_option}", PORT)
    return [daemon, "--config", cfg, "--clock", "sim", "--auto-start", "--json", *extra]


DAEMON_DROP = {"compute_us", "wakeup_us", "loop_allocations", "warnings", "incomplete_logs", "lcm"}


def disk_full_daemon(daemon, tmp):
    out = os.path.join(tmp, "daemon.lcmlog")
    clean = run(daemon_args(daemon, tmp, "fast", ["--lcm-log", out]))
    assert clean.returncode == 0, (clean.returncode, clean.stderr)
    assert os.path.getsize(out) > 2 * LIMIT_BYTES
    os.remove(out)
    limited = run(daemon_args(daemon, tmp, "fast", ["--lcm-log", out]), LIMIT_BYTES)
    assert limited.returncode == EXIT_LOG_INCOMPLETE, (limited.returncode, limited.stderr)
    c, j = json_out(clean), json_out(limited)
    assert figures(j, DAEMON_DROP) == figures(c, DAEMON_DROP), "the maneuver's figures changed"
    # how many messages the publisher thread dropped depends on its scheduling; what was offered not
    offered = [r["lcm"]["published"] + r["lcm"]["dropped"] for r in (c, j)]
    assert offered[0] == offered[1] and j["lcm"]["errors"] == c["lcm"]["errors"], (c["lcm"], j["lcm"])
    assert j["exit_reason"] == "end of the CAN log" and j["overruns"] == 0, j  # as the clean run ended
    [entry] = j["incomplete_logs"]
    assert entry["path"] == out and "EFBIG" in entry["error"], entry
    events = check_log_prefix(out, entry["records"], entry["last_t_s"])
    assert "LOG INCOMPLETE" in limited.stderr, limited.stderr
    text = run([a for a in daemon_args(daemon, tmp, "fast", ["--lcm-log", out]) if a != "--json"], LIMIT_BYTES)
    assert re.search(rf"LOG INCOMPLETE +{re.escape(out)}: {entry['records']} complete events", text.stdout), text.stdout
    print(f"velbenchd, LCM log limited to {LIMIT_BYTES} bytes: exit 7, the maneuver ran to its end "
          f"({j['steps']} steps, figures as without the limit), {len(events)} complete events, the last at "
          f"t = {entry['last_t_s']} s of {j['duration_s']} s")
    assert text.returncode == EXIT_LOG_INCOMPLETE, text.returncode


class Subscriber:
    """Every VELBENCH_* message on the daemon's LCM: (receive time, channel, seq); `stall` pauses
    handle() for that long once `stall_after` messages have arrived. LCM's receive thread reads the
    socket meanwhile; what overflows the subscription's queue (`queue_capacity`; LCM's default 30)
    is dropped there, unseen by the daemon."""

    def __init__(self, stall_after=None, stall_s=0.0, queue_capacity=100000):
        self.lc = lcm.LCM(f"udpm://239.255.76.67:{PORT + 4}?ttl=0")
        self.received = []
        self.stall_after, self.stall_s, self.stalled_at = stall_after, stall_s, None
        sub = self.lc.subscribe("VELBENCH_.*", self.on_message)
        sub.set_queue_capacity(queue_capacity)
        self.running = True
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def on_message(self, channel, data):
        kind = channel.split("VELBENCH_", 1)[1]
        if kind in TYPES and kind != "COMMAND_ACK":
            self.received.append((time.monotonic(), channel, TYPES[kind].decode(data).seq))

    def loop(self):
        while self.running:
            self.lc.handle_timeout(10)
            if self.stall_after is not None and self.stalled_at is None and len(self.received) >= self.stall_after:
                self.stalled_at = time.monotonic()
                time.sleep(self.stall_s)

    def stop(self):
        time.sleep(0.2)  # the last datagrams
        self.running = False
        self.thread.join(timeout=5)

    def gaps(self):
        """Per channel: (received, missed before the last received, last seq)."""
        out = {}
        for _, channel, seq in self.received:
            n, _, last = out.get(channel, (0, 0, -1))
            out[channel] = (n + 1, 0, max(last, seq))
        return {ch: (n, last + 1 - n, last) for ch, (n, _, last) in out.items()}


def kill_daemon(daemon, tmp):
    out = os.path.join(tmp, "killed.lcmlog")
    sub = Subscriber()
    proc = subprocess.Popen(daemon_args(daemon, tmp, "speed=10", ["--lcm-log", out]), cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    end = time.monotonic() + 20
    while not sub.received and time.monotonic() < end:
        time.sleep(0.01)
    assert sub.received, "no message from velbenchd"
    time.sleep(2.0)
    killed_at = time.monotonic()
    proc.kill()
    proc.wait()
    sub.stop()
    events = check_log_prefix(out, torn_allowed=True)
    logged = {(ch, seq) for _, _, ch, seq in events}
    due = [(ch, seq) for t, ch, seq in sub.received if t < killed_at - FLUSH_INTERVAL_S - FLUSH_MARGIN_S]
    missing = [m for m in due if m not in logged]
    assert due and not missing, f"{len(missing)} of {len(due)} messages received before kill - flush not logged"
    late = sum(1 for t, _, _ in sub.received if t < killed_at) - len(due)
    print(f"velbenchd SIGKILLed after 2 s: the log decodes up to its last complete event ({len(events)} events, "
          f"{raw_records(out)[1]} torn bytes after them); all {len(due)} messages the subscriber had more than "
          f"{FLUSH_INTERVAL_S + FLUSH_MARGIN_S:g} s before the kill are in it ({late} later ones need not be)")


def wait_for(predicate, timeout_s, step_s=0.001):
    end = time.monotonic() + timeout_s
    while not predicate() and time.monotonic() < end:
        time.sleep(step_s)
    return predicate()


def kill_replay_lcm(cli, tmp):
    out = os.path.join(tmp, "killed_replay.lcmlog")
    args = [cli, "replay", "--bench", "vel", "--cycle", "config/cycles/wltc_class3b.csv", "--quiet", "--lcm-log", out]
    proc = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    assert wait_for(lambda: os.path.exists(out) and os.path.getsize(out) > 0, 60, 0.005), "no log"
    growth, size, last = [], os.path.getsize(out), time.monotonic()
    start = last
    while time.monotonic() - start < 1.5 and proc.poll() is None:
        time.sleep(0.005)
        now, s = time.monotonic(), os.path.getsize(out)
        if s != size:
            growth.append(now - last)
            size, last = s, now
    assert proc.poll() is None, "the replay ended before the kill"
    longest = max(growth + [time.monotonic() - last])
    before = raw_records(out)[0]
    proc.kill()
    proc.wait()
    events = check_log_prefix(out, torn_allowed=True)
    assert len(events) >= len(before)
    assert longest <= FLUSH_INTERVAL_S + FLUSH_MARGIN_S, f"the log did not grow for {longest:.3f} s"
    print(f"replay SIGKILLed after 1.5 s of logging: EventLog reads {len(events)} complete events (to "
          f"t = {events[-1][1] * 1e-6:.2f} s), {raw_records(out)[1]} torn bytes after them; the log grew "
          f"{len(growth)} times, at most {longest * 1e3:.0f} ms apart")


def kill_replay_csv(cli, tmp):
    out = os.path.join(tmp, "killed_replay.csv")
    args = [cli, "replay", "--bench", "vel", "--cycle", "config/cycles/wltc_class3b.csv", "--quiet", "--rate", "200",
            "--csv", out]
    proc = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    partial = out + ".partial"
    assert wait_for(lambda: os.path.exists(partial) and os.path.getsize(partial) > 1 << 20, 120), "no CSV written"
    proc.kill()
    proc.wait()
    assert not os.path.exists(out), "a killed replay left a final CSV"
    text = open(partial).read()
    lines = text.split("\n")
    header = lines[0].split(",")
    complete = lines[1:-1]  # the last element: '' after a final newline, else a torn line
    for line in complete:
        cells = list(map(float, line.split(",")))
        assert len(cells) == len(header)
    print(f"replay SIGKILLed while writing its CSV: {partial} ({len(text)} bytes) has {len(complete)} complete rows "
          f"that parse" + (f" and a torn last line of {len(lines[-1])} bytes" if lines[-1] else ", no torn line"))


def stall_subscriber(daemon, tmp):
    base = run(daemon_args(daemon, tmp, "speed=10"), timeout=120)
    assert base.returncode == 0, (base.returncode, base.stderr)
    sub = Subscriber(stall_after=200, stall_s=2.0, queue_capacity=30)
    stalled = run(daemon_args(daemon, tmp, "speed=10"), timeout=120)
    sub.stop()
    assert stalled.returncode == 0, (stalled.returncode, stalled.stderr)
    b, s = json_out(base), json_out(stalled)
    assert sub.stalled_at is not None, "the subscriber never stalled"
    # lcm.published is not compared: a lockstep wait (the paced log ahead of the loop's wall time)
    # sends a status heartbeat every fifth 10 ms wait, so its count follows the wall clock.
    drop = DAEMON_DROP | {"lcm"}
    diff = {k: (b.get(k), s.get(k)) for k in set(b) | set(s) if k not in drop and b.get(k) != s.get(k)}
    assert not diff, f"a stalled subscriber changed the run: {diff}"
    assert s["overruns"] == 0 and s["skipped"] == 0 and s["lcm"]["dropped"] == 0 and s["lcm"]["errors"] == 0, s
    gaps = sub.gaps()
    received = sum(n for n, _, _ in gaps.values())
    missed = sum(m for _, m, _ in gaps.values())
    assert missed > 0, "the 2 s stall lost nothing: it did not overlap the run"
    assert received + missed <= s["lcm"]["published"], (received, missed, s["lcm"])
    # What the subscriber did not count (after its last received message per channel, and channels
    # it never received) is the tail after its stop: at most a heartbeat or two per channel.
    tail = s["lcm"]["published"] - received - missed
    assert 0 <= tail <= 10 * len(TYPES), tail
    print(f"a subscriber stalled 2 s in a {s['duration_s']:g} s lockstep run: the daemon's figures, {s['steps']} "
          f"steps and 0 overruns as without it; {s['lcm']['published']} messages published (without it "
          f"{b['lcm']['published']}), 0 dropped; the "
          f"subscriber received {received} and counted {missed} as sequence gaps ({tail} after its last)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--only", required=True,
                    choices=["disk-full-replay-lcm", "disk-full-replay-csv", "disk-full-daemon-lcm", "kill-replay",
                             "kill-daemon", "stall-subscriber"])
    o = ap.parse_args()
    cli, daemon = os.path.abspath(o.cli), os.path.abspath(o.daemon)
    tmp = tempfile.mkdtemp(prefix="velbench_fault_logs_")
    try:
        if o.only == "disk-full-replay-lcm":
            disk_full_replay(cli, tmp, "lcm_log")
        elif o.only == "disk-full-replay-csv":
            disk_full_replay(cli, tmp, "csv")
        elif o.only == "disk-full-daemon-lcm":
            disk_full_daemon(daemon, tmp)
        elif o.only == "kill-replay":
            kill_replay_lcm(cli, tmp)
            kill_replay_csv(cli, tmp)
        elif o.only == "kill-daemon":
            kill_daemon(daemon, tmp)
        else:
            stall_subscriber(daemon, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
