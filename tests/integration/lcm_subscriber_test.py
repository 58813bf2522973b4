#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Runs scripts/lcm_subscriber_example.py against lcm_publish_sample (RtLoop + LcmPublisher,
2 s of bench states at 1 kHz) and checks that the subscriber saw every state and 0 seq gaps.

  lcm_subscriber_test.py --tool build/.../lcm_publish_sample --script scripts/lcm_subscriber_example.py

A multicast port unique to this process keeps concurrent runs apart. Exits 77 (ctest: skipped)
when the `lcm` module is missing. No timing asserts; generous timeouts.
"""
import argparse
import os
import re
import subprocess
import sys

try:
    import lcm  # noqa: F401  (only to skip cleanly)
except ImportError as e:
    print(f"skipped: python module lcm not available ({e})")
    sys.exit(77)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--script", required=True)
    ap.add_argument("--seconds", type=float, default=2.0)
    args = ap.parse_args()

    port = 40000 + os.getpid() % 20000
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    prefix = f"SUBTEST{os.getpid()}_"
    sub = subprocess.Popen([sys.executable, "-u", args.script, "--url", url, "--prefix", prefix,
                            "--until-summary", "--duration", "120", "--print-hz", "4"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = []
    for line in sub.stdout:  # wait until it has subscribed
        lines.append(line)
        if line.startswith("subscribed"):
            break
    else:
        print("".join(lines))
        print("FAIL: the subscriber ended before subscribing")
        return 1
    pub = subprocess.run([args.tool, "--url", url, "--prefix", prefix, "--seconds", str(args.seconds)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    print(pub.stdout, end="")
    try:
        rest, _ = sub.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        sub.kill()
        rest, _ = sub.communicate()
    out = "".join(lines) + rest
    print(out, end="")
    if pub.returncode != 0:
        print(f"FAIL: publisher exit {pub.returncode}")
        return 1
    published = re.search(r"published (\d+) states", pub.stdout)
    received = re.search(rf"{prefix}VELBENCH_STATE: (\d+) messages, seq 0\.\.(\d+), (\d+) gaps", out)
    if not published or not received:
        print("FAIL: could not find the publisher's or the subscriber's state count")
        return 1
    n_pub = int(published.group(1))
    n_sub, last_seq, gaps = (int(g) for g in received.groups())
    if "total gaps: 0" not in out or gaps != 0 or n_sub != n_pub or last_seq != n_pub - 1:
        print(f"FAIL: published {n_pub} states, received {n_sub} (last seq {last_seq}, {gaps} gaps)")
        return 1
    if "summary: 'finished'" not in out:
        print("FAIL: no run summary received")
        return 1
    print(f"OK: {n_sub} states, 0 gaps")
    return 0


if __name__ == "__main__":
    sys.exit(main())
