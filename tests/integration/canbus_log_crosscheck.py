#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Peer check of the log: CAN transport against python-can's candump writer.

Writes random frames (11- and 29-bit ids, 0..8 data bytes, remote requests, one error frame in
the middle) with can.CanutilsLogWriter, replays the file with `canbus_tool replay
log:FILE?fast` and checks that every frame arrives intact and in order: the same id, id width,
remote flag and data, and the time relative to the first frame (to the microsecond candump
logs hold), compared both with what was written and with python-can's own reader of the file.
The error frame must be counted as malformed, not replayed.

python-can writes a remote request as "R" without its DLC, so the remote frames here request 0
bytes (a DLC would be lost by the writer, not by the replay).

Exit 0: all agree; 1: a mismatch (listed); 77: python-can is not installed (ctest: skipped).

Usage: canbus_log_crosscheck.py --tool build/.../canbus_tool --log out.log
"""
import argparse
import random
import re
import subprocess
import sys

try:
    import can
except ImportError:
    print("python-can not installed: skipped", file=sys.stderr)
    sys.exit(77)

FRAMES = 500
LINE = re.compile(r"^\((\d+\.\d{6})\) bus ([0-9A-F]{3}|[0-9A-F]{8})#(R\d?|[0-9A-F]*)$")


def random_messages(rng):
    messages, t = [], 1700000000.0 + rng.randint(0, 10 ** 6)
    for i in range(FRAMES):
        t += rng.randint(1, 20000) * 1e-6
        extended = rng.random() < 0.5
        ident = rng.getrandbits(29) if extended else rng.getrandbits(11)
        if i == FRAMES // 2:
            messages.append(can.Message(timestamp=t, is_error_frame=True, channel="can0"))
            continue
        if rng.random() < 0.1:
            messages.append(can.Message(timestamp=t, arbitration_id=ident, is_extended_id=extended,
                                        is_remote_frame=True, dlc=0, channel="can0"))
            continue
        data = bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 8)))
        messages.append(can.Message(timestamp=t, arbitration_id=ident, is_extended_id=extended, data=data,
                                    channel="can0", is_rx=rng.random() < 0.5))
    return messages


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--seed", type=int, default=20240607)
    args = ap.parse_args()

    written = random_messages(random.Random(args.seed))
    with can.CanutilsLogWriter(args.log, channel="can0") as writer:
        for m in written:
            writer.on_message_received(m)
    frames = [m for m in written if not m.is_error_frame]
    read_back = [m for m in can.CanutilsLogReader(args.log) if not m.is_error_frame]

    out = subprocess.run([args.tool, "replay", f"log:{args.log}?fast"], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"canbus_tool replay failed ({out.returncode}): {out.stderr}", file=sys.stderr)
        return 1
    rows = out.stdout.splitlines()
    errors = []
    footer = f"# frames {len(frames)} malformed 1"
    if not rows or rows[-1] != footer:
        errors.append(f"footer '{rows[-1] if rows else ''}', expected '{footer}' (the error frame counted)")
    rows = rows[:-1]
    if len(rows) != len(frames) or len(read_back) != len(frames):
        errors.append(f"{len(rows)} frames replayed, {len(read_back)} read by python-can, {len(frames)} written")
    t0_written, t0_read = frames[0].timestamp, read_back[0].timestamp
    for i, (w, r, row) in enumerate(zip(frames, read_back, rows)):
        m = LINE.match(row)
        if not m:
            errors.append(f"frame {i}: '{row}' is not a replayed candump line")
            continue
        t, ident, payload = float(m.group(1)), m.group(2), m.group(3)
        want_ident = f"{w.arbitration_id:08X}" if w.is_extended_id else f"{w.arbitration_id:03X}"
        want_payload = "R" if w.is_remote_frame else w.data.hex().upper()
        if ident != want_ident or payload != want_payload:
            errors.append(f"frame {i}: replayed {ident}#{payload}, written {want_ident}#{want_payload}")
        if (r.arbitration_id, r.is_extended_id, r.is_remote_frame, bytes(r.data)) != \
                (w.arbitration_id, w.is_extended_id, w.is_remote_frame, bytes(w.data)):
            errors.append(f"frame {i}: python-can reads back {r}, wrote {w}")
        # The file holds microseconds; both references are rounded the same way.
        for name, ref in (("written", w.timestamp - t0_written), ("python-can read", r.timestamp - t0_read)):
            if abs(t - ref) > 2e-6:
                errors.append(f"frame {i}: time {t:.6f}, {name} {ref:.6f}")
    for e in errors[:30]:
        print(e, file=sys.stderr)
    if errors:
        print(f"{len(errors)} mismatches", file=sys.stderr)
        return 1
    print(f"{len(frames)} frames written by python-can {can.__version__} replayed intact by the log: transport, "
          f"the error frame counted as malformed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
