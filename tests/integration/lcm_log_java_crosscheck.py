#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Java (the lcm-spy side) and Python decode the same velbench LCM log to the same values.

Writes a replay log with the CLI (level 1, the example maneuver), dumps it with LcmLogDump.java,
which resolves types exactly as lcm-spy does (lcm.spy.LCMTypeDatabase over the class path with
velbench_lcmtypes.jar), decodes it again with Python's lcm.EventLog and the lcm-gen Python
bindings, and compares event by event, field by field (doubles bit for bit). Also checks that
lcm-spy's type database knows every velbench type. Exits 77 (ctest: skipped) without java or
the python lcm module.

  lcm_log_java_crosscheck.py --cli build/release/velbench --java java \
      --classpath /usr/share/java/lcm.jar:build/release/lcmtypes/velbench_lcmtypes.jar \
      --maneuver config/maneuvers/example_launch.csv --log /tmp/x.lcmlog
"""
import argparse
import os
import shutil
import subprocess
import sys

try:
    import lcm
except ImportError as e:
    print(f"skipped: python module lcm not available ({e})")
    sys.exit(77)

import velbench

HERE = os.path.dirname(os.path.abspath(__file__))


def python_types():
    types = {}
    for name in dir(velbench):
        cls = getattr(velbench, name)
        if isinstance(cls, type) and hasattr(cls, "_get_packed_fingerprint"):
            types[cls._get_packed_fingerprint()] = cls
    return types


def parse_value(text):
    if text.startswith("["):
        inner = text[1:-1]
        return [parse_value(t) for t in inner.split(",")] if inner else []
    if text.startswith('"'):
        return text[1:-1].replace("\\s", " ").replace("\\\\", "\\")
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        return float(text)  # %.17g round-trips every double


def same(a, b):
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return float(a) == float(b) or (a != a and b != b)
    return a == b


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--java", default="java")
    ap.add_argument("--classpath", required=True)
    ap.add_argument("--maneuver", required=True)
    ap.add_argument("--log", required=True)
    args = ap.parse_args()
    if shutil.which(args.java) is None:
        print(f"skipped: no java ({args.java})")
        return 77

    subprocess.run([args.cli, "replay", "--bench", "vel", "--level", "1", "--maneuver", args.maneuver,
                    "--lcm-log", args.log, "--quiet"], check=True, stdout=subprocess.DEVNULL)
    types = python_types()
    class_names = sorted(f"velbench.{c.__name__}" for c in types.values())
    dump = subprocess.run([args.java, "-cp", args.classpath, os.path.join(HERE, "LcmLogDump.java"), args.log]
                          + class_names, capture_output=True, text=True)
    sys.stderr.write(dump.stderr)
    if dump.returncode != 0:
        print(f"FAIL: LcmLogDump exited {dump.returncode}")
        return 1
    java_events = []
    java_types = set()
    for line in dump.stdout.splitlines():
        tok = line.split(" ")
        if tok[0] == "type":
            java_types.add(tok[1])
        elif tok[0] == "event":
            fields = dict(t.split("=", 1) for t in tok[5:])
            java_events.append((int(tok[1]), tok[2], int(tok[3]), tok[4], fields))
    if java_types != set(class_names):
        print(f"FAIL: lcm-spy's database checked {sorted(java_types)}, want {class_names}")
        return 1

    n = 0
    for ev in lcm.EventLog(args.log, "r"):
        if n >= len(java_events):
            print(f"FAIL: Java decoded {len(java_events)} events, Python more")
            return 1
        num, channel, utime, cls_name, fields = java_events[n]
        cls = types.get(ev.data[:8])
        if cls is None:
            print(f"FAIL: event {ev.eventnum}: unknown fingerprint for Python")
            return 1
        msg = cls.decode(ev.data)
        if (num, channel, utime, cls_name) != (ev.eventnum, ev.channel, ev.timestamp, f"velbench.{cls.__name__}"):
            print(f"FAIL: event {n}: Java {(num, channel, utime, cls_name)}, "
                  f"Python {(ev.eventnum, ev.channel, ev.timestamp, cls.__name__)}")
            return 1
        if set(fields) != set(cls.__slots__):
            print(f"FAIL: event {n}: Java fields {sorted(fields)}, Python {sorted(cls.__slots__)}")
            return 1
        for name in cls.__slots__:
            if not same(getattr(msg, name), parse_value(fields[name])):
                print(f"FAIL: event {n} {channel}.{name}: Python {getattr(msg, name)!r}, Java {fields[name]}")
                return 1
        n += 1
    if n != len(java_events) or n == 0:
        print(f"FAIL: Python decoded {n} events, Java {len(java_events)}")
        return 1
    per_channel = {}
    for _, channel, *_ in java_events:
        per_channel[channel] = per_channel.get(channel, 0) + 1
    print(f"OK: {n} events decode identically in Java (lcm-spy's type database, {len(class_names)} types) "
          f"and Python: " + ", ".join(f"{c} {k}" for c, k in sorted(per_channel.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
