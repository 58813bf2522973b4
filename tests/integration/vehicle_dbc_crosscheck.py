#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Peer check of config/can/vehicle.dbc, decoded and encoded by velbench, against cantools.

Both directions, for every signal of every message:
  cantools -> C++   cantools encodes random physical values, the frames go into a candump
                    log, `canbus_tool decode` replays it through the log: transport into a
                    SignalMailbox of every signal; each C++ value must be within one
                    resolution step (|scale|) of the value cantools encoded, equal to cantools'
                    own decode of the same bytes, valid (in range, so not clamped), with no
                    frame malformed.
  C++ -> cantools   `canbus_tool encode` turns random physical values into candump lines;
                    cantools decodes their bytes to within one resolution step of the value,
                    and its own encoding of the same values gives the same bytes.
Values are uniform over each signal's [min|max] plus the limits themselves, off the raw grid
(but away from half steps, where the two roundings could legitimately differ).

Exit 0: all agree; 1: a mismatch (listed); 77: cantools is not installed (ctest: skipped).

Usage: vehicle_dbc_crosscheck.py --tool build/.../canbus_tool --dbc config/can/vehicle.dbc --log out.log
"""
import argparse
import random
import re
import subprocess
import sys

try:
    import cantools
except ImportError:
    print("cantools not installed: skipped", file=sys.stderr)
    sys.exit(77)

FRAMES_PER_MESSAGE = 200
CANDUMP_LINE = re.compile(r"^\((\d+\.\d{6})\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*)$")


def random_value(rng, sig, k):
    """Physical value in [min|max]; k = 0 and 1 give the limits."""
    lo, hi = sig.minimum, sig.maximum
    if k == 0:
        return lo
    if k == 1:
        return hi
    lo_raw = round((lo - sig.offset) / sig.scale)
    hi_raw = round((hi - sig.offset) / sig.scale)
    lo_raw, hi_raw = min(lo_raw, hi_raw), max(lo_raw, hi_raw)
    raw = rng.randint(lo_raw, hi_raw)
    jitter = rng.uniform(-0.4, 0.4) if lo_raw < raw < hi_raw else 0.0
    return (raw + jitter) * sig.scale + sig.offset


def stamp(k):
    t_us = k * 1000
    return f"({1700000000 + t_us // 1000000}.{t_us % 1000000:06d})"


def cantools_to_cpp(args, db, rng, errors):
    expected, lines = [], []
    for msg in db.messages:
        for k in range(FRAMES_PER_MESSAGE):
            values = {s.name: random_value(rng, s, k) for s in msg.signals}
            data = msg.encode(values, scaling=True, strict=True)
            ident = f"{msg.frame_id:08X}" if msg.is_extended_frame else f"{msg.frame_id:03X}"
            lines.append(f"{stamp(len(lines))} can0 {ident}#{data.hex().upper()}")
            expected.append((msg, bytes(data), values))
    with open(args.log, "w") as f:
        f.write("\n".join(lines) + "\n")

    out = subprocess.run([args.tool, "decode", args.dbc, args.log], capture_output=True, text=True)
    if out.returncode != 0:
        errors.append(f"canbus_tool decode failed ({out.returncode}): {out.stderr}")
        return 0
    rows = out.stdout.splitlines()
    footer = f"# frames {len(lines)} malformed 0 out_of_range 0 nan 0"
    if not rows or rows[-1] != footer:
        errors.append(f"decode footer '{rows[-1] if rows else ''}', expected '{footer}'")
    rows = rows[:-1]
    if len(rows) != len(expected):
        errors.append(f"decode: {len(rows)} frames, {len(expected)} written")
    checked = 0
    for i, ((msg, data, values), row) in enumerate(zip(expected, rows)):
        parts = row.split()
        if parts[:2] != [str(i), msg.name]:
            errors.append(f"frame {i}: '{row}', expected {msg.name}")
            continue
        got = {p.split("=")[0]: float(p.split("=")[1]) for p in parts[2:]}
        ref = msg.decode(data, decode_choices=False, scaling=True)
        for sig in msg.signals:
            v = got.get(sig.name)
            if v is None:
                errors.append(f"frame {i} {msg.name}.{sig.name}: not decoded")
                continue
            if abs(v - values[sig.name]) > abs(sig.scale) * (1 + 1e-9):
                errors.append(f"frame {i} {msg.name}.{sig.name}: C++ {v!r}, cantools encoded {values[sig.name]!r} "
                              f"(more than one step, {sig.scale})")
            if abs(v - ref[sig.name]) > 1e-9 * max(1.0, abs(v)):
                errors.append(f"frame {i} {msg.name}.{sig.name}: C++ {v!r}, cantools decodes {ref[sig.name]!r}")
            checked += 1
    return checked


def cpp_to_cantools(args, db, rng, errors):
    requests = []
    for msg in db.messages:
        for k in range(FRAMES_PER_MESSAGE):
            requests.append((msg, {s.name: random_value(rng, s, k) for s in msg.signals}))
    stdin = "".join(f"{m.name} " + " ".join(f"{n}={v!r}" for n, v in vals.items()) + "\n" for m, vals in requests)
    out = subprocess.run([args.tool, "encode", args.dbc, "-"], input=stdin, capture_output=True, text=True)
    if out.returncode != 0:
        errors.append(f"canbus_tool encode failed ({out.returncode}): {out.stderr}")
        return 0
    rows = out.stdout.splitlines()
    if len(rows) != len(requests):
        errors.append(f"encode: {len(rows)} lines for {len(requests)} requests")
    checked = 0
    for i, ((msg, values), row) in enumerate(zip(requests, rows)):
        m = CANDUMP_LINE.match(row)
        if not m:
            errors.append(f"encode {i}: '{row}' is not a candump line")
            continue
        ident, data = int(m.group(3), 16), bytes.fromhex(m.group(4))
        if ident != msg.frame_id or (len(m.group(3)) == 8) != msg.is_extended_frame or len(data) != msg.length:
            errors.append(f"encode {i}: '{row}' is not a frame of {msg.name}")
            continue
        ref_bytes = bytes(msg.encode(values, scaling=True, strict=True))
        if data != ref_bytes:
            errors.append(f"encode {i} {msg.name}: C++ {data.hex().upper()}, cantools {ref_bytes.hex().upper()}")
        decoded = msg.decode(data, decode_choices=False, scaling=True)
        for sig in msg.signals:
            if abs(decoded[sig.name] - values[sig.name]) > abs(sig.scale) * (1 + 1e-9):
                errors.append(f"encode {i} {msg.name}.{sig.name}: cantools decodes {decoded[sig.name]!r}, "
                              f"C++ was given {values[sig.name]!r}")
            checked += 1
    return checked


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--seed", type=int, default=20240606)
    args = ap.parse_args()

    rng = random.Random(args.seed)
    db = cantools.database.load_file(args.dbc)
    errors = []
    decoded = cantools_to_cpp(args, db, rng, errors)
    encoded = cpp_to_cantools(args, db, rng, errors)
    for e in errors[:30]:
        print(e, file=sys.stderr)
    if errors:
        print(f"{len(errors)} mismatches", file=sys.stderr)
        return 1
    signals = sum(len(m.signals) for m in db.messages)
    print(f"{signals} signals of {len(db.messages)} messages: {decoded} values cantools -> C++ and "
          f"{encoded} values C++ -> cantools agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
