#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Peer check of the C++ DBC decoding (velbench::io::DbcSignal) against cantools.

For every message of the DBC, encodes frames of random values for every signal with cantools
(values uniform over the signal's [min|max], or its raw range where min == max), writes them as
a candump log, runs dbc_decode_tool on it and checks, per signal:
  - the C++ value is within half a raw LSB (|factor| / 2) of the random value cantools encoded,
  - the C++ value equals cantools' own decode of the same bytes (to 1e-9 relative),
and per frame that the C++ re-encoding of its decoded values gives cantools' bytes exactly.
The random values include each signal's raw extremes, so sign bits and the top bit are hit.

Exit 0: all agree; 1: a mismatch (listed); 77: cantools is not installed (ctest: skipped).

Usage: dbc_crosscheck.py --tool build/.../dbc_decode_tool --dbc config/can/velbench.dbc --log out.log
"""
import argparse
import random
import subprocess
import sys

try:
    import cantools
except ImportError:
    print("cantools not installed: skipped", file=sys.stderr)
    sys.exit(77)

FRAMES_PER_MESSAGE = 200


def raw_range(sig):
    if sig.is_signed:
        return -(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1
    return 0, (1 << sig.length) - 1


def physical(sig, raw):
    return raw * sig.scale + sig.offset


def random_value(rng, sig, k):
    lo_raw, hi_raw = raw_range(sig)
    lo, hi = sorted((physical(sig, lo_raw), physical(sig, hi_raw)))
    if sig.minimum is not None and sig.maximum is not None and sig.minimum < sig.maximum:
        lo, hi = max(lo, sig.minimum), min(hi, sig.maximum)
    if k == 0:
        return physical(sig, lo_raw)  # raw extremes: the sign bit alone, all bits set
    if k == 1:
        return physical(sig, hi_raw)
    # Off the raw grid on purpose (then the half-LSB check means something), but not so close
    # to a half step that cantools' and the grid's rounding could differ.
    raw = rng.randint(*sorted((round((lo - sig.offset) / sig.scale), round((hi - sig.offset) / sig.scale))))
    raw = min(max(raw, lo_raw), hi_raw)
    jitter = rng.uniform(-0.4, 0.4) if lo_raw < raw < hi_raw else 0.0
    return physical(sig, raw + jitter)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--seed", type=int, default=20240501)
    args = ap.parse_args()

    rng = random.Random(args.seed)
    db = cantools.database.load_file(args.dbc)
    expected = []  # per frame: (message, data bytes, {signal: random value})
    lines = []
    t_us = 0
    for msg in db.messages:
        for k in range(FRAMES_PER_MESSAGE):
            values = {s.name: random_value(rng, s, k) for s in msg.signals}
            data = msg.encode(values, scaling=True, strict=False)
            ident = f"{msg.frame_id:08X}" if msg.is_extended_frame else f"{msg.frame_id:03X}"
            lines.append(f"({1700000000 + t_us // 1000000}.{t_us % 1000000:06d}) can0 {ident}#{data.hex().upper()}")
            expected.append((msg, bytes(data), values))
            t_us += 1000
    # A frame the DBC does not know, to check it is reported, not mis-decoded.
    lines.append(f"({1700000000 + t_us // 1000000}.{t_us % 1000000:06d}) can0 7FF#00")
    with open(args.log, "w") as f:
        f.write("\n".join(lines) + "\n")

    out = subprocess.run([args.tool, args.dbc, args.log], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"dbc_decode_tool failed ({out.returncode}): {out.stderr}", file=sys.stderr)
        return 1
    rows = out.stdout.splitlines()
    errors = []
    if rows[0] != f"# frames {len(lines)} malformed 0":
        errors.append(f"header '{rows[0]}', expected {len(lines)} frames, none malformed")
    rows = rows[1:]
    if len(rows) != len(lines):
        errors.append(f"{len(rows)} decoded frames, {len(lines)} written")
    if rows and rows[-1] != f"{len(lines) - 1} -":
        errors.append(f"unknown id: '{rows[-1]}'")
    checked = 0
    for i, ((msg, data, values), row) in enumerate(zip(expected, rows)):
        parts = row.split()
        if parts[0] != str(i) or parts[1] != msg.name:
            errors.append(f"frame {i}: '{row}', expected {msg.name}")
            continue
        if parts[2] != data.hex().upper():
            errors.append(f"frame {i} {msg.name}: C++ re-encodes {parts[2]}, cantools wrote {data.hex().upper()}")
        got = {p.split("=")[0]: float(p.split("=")[1]) for p in parts[3:]}
        ref = msg.decode(data, decode_choices=False, scaling=True)
        for sig in msg.signals:
            v = got.get(sig.name)
            if v is None:
                errors.append(f"frame {i} {msg.name}.{sig.name}: missing")
                continue
            half_lsb = abs(sig.scale) / 2
            if abs(v - values[sig.name]) > half_lsb * (1 + 1e-9) + 1e-12:
                errors.append(f"frame {i} {msg.name}.{sig.name}: C++ {v!r}, encoded {values[sig.name]!r} "
                              f"(more than half an LSB, {half_lsb})")
            if abs(v - ref[sig.name]) > 1e-9 * max(1.0, abs(v)):
                errors.append(f"frame {i} {msg.name}.{sig.name}: C++ {v!r}, cantools decodes {ref[sig.name]!r}")
            checked += 1
    for e in errors[:30]:
        print(e, file=sys.stderr)
    if errors:
        print(f"{len(errors)} mismatches", file=sys.stderr)
        return 1
    print(f"{checked} signal values in {len(expected)} frames of {len(db.messages)} messages agree with cantools")
    return 0


if __name__ == "__main__":
    sys.exit(main())
