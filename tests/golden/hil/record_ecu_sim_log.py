#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Records what `velbench ecu-sim --clock sim` sends on the UDP CAN bus as a candump log whose frame
times are the lockstep stamps velbenchd gives them (each 10 ms tick's frames carry the time of the
SIM_Clock frame that ends the tick): the input of the golden HIL run over a `log:FILE?fast` bus
(tests/integration/golden_summaries_test.py). The SIM_Clock frames themselves are left out, so the
log run sees the same frames at the same times as the UDP lockstep run and gives the same figures.
Run once, from the source tree, with the build the golden comes from:

  tests/golden/hil/record_ecu_sim_log.py --cli build/release/velbench \
      --out tests/golden/hil/ecu_sim_wltc_class1_60s.candump.gz

Frame times are written relative to 0 (the first tick), not to an epoch, so that the log bus's
`time - first time` is exact. The output is gzip-compressed when it ends in .gz (deterministic:
no name or time in the gzip header).
"""
import argparse
import gzip
import os
import socket
import struct
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SIM_CLOCK_ID = 2032  # config/can/vehicle.dbc: BO_ 2032 SIM_Clock, SimTimeUs 0|48@1+, EndOfManeuver 48|1@1+
CAN_EFF_FLAG, CAN_RTR_FLAG = 0x80000000, 0x40000000


def frames_of(datagram):
    """The classic frames of one cannelloni v2 DATA datagram (docs/can.md), as (can_id, data)."""
    version, op, _seq, count = struct.unpack_from(">BBBH", datagram, 0)
    if version != 2 or op != 0:
        raise ValueError(f"not a cannelloni v2 DATA datagram: {datagram.hex()}")
    pos, out = 5, []
    for _ in range(count):
        (can_id,) = struct.unpack_from(">I", datagram, pos)
        length = datagram[pos + 4]
        pos += 5
        if length & 0x80:
            raise ValueError("CAN FD frame from ecu-sim")
        data = b"" if can_id & CAN_RTR_FLAG else datagram[pos:pos + length]
        pos += len(data)
        out.append((can_id, data))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cli", required=True, help="velbench")
    parser.add_argument("--out", required=True, help="candump log to write (.gz: compressed)")
    parser.add_argument("--cycle", default="wltc_class1")
    parser.add_argument("--duration", default="60")
    parser.add_argument("--speed", default="5", help="ecu-sim --speed (slow enough that no datagram is lost)")
    parser.add_argument("--port", type=int, default=65500, help="this recorder's UDP port (ecu-sim uses +1)")
    o = parser.parse_args()

    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    sock.bind(("127.0.0.1", o.port))
    sock.settimeout(10.0)
    ecu = subprocess.Popen([o.cli, "ecu-sim", "--cycle", o.cycle, "--duration", o.duration, "--clock", "sim",
                            "--speed", o.speed, "--bus",
                            f"udp:listen=127.0.0.1:{o.port + 1},peer=127.0.0.1:{o.port}"],
                           cwd=ROOT, stdout=subprocess.PIPE, text=True)
    lines, pending, ended, clock_frames = [], [], False, 0
    while not ended:
        for can_id, data in frames_of(sock.recv(65536)):
            if can_id & ~CAN_EFF_FLAG == SIM_CLOCK_ID and not can_id & CAN_EFF_FLAG:
                word = int.from_bytes(data.ljust(8, b"\0"), "little")
                t_us, ended = word & ((1 << 48) - 1), bool(word >> 48 & 1)
                clock_frames += 1
                for line in pending:
                    lines.append(f"({t_us // 1000000}.{t_us % 1000000:06d}) vcan0 {line}\n")
                pending = []
            else:
                ident = f"{can_id & 0x1FFFFFFF:08X}" if can_id & CAN_EFF_FLAG else f"{can_id & 0x7FF:03X}"
                pending.append(f"{ident}#R" if can_id & CAN_RTR_FLAG else f"{ident}#{data.hex().upper()}")
    summary = ecu.communicate(timeout=30)[0].strip()
    if ecu.returncode != 0:
        sys.exit(f"ecu-sim exited {ecu.returncode}")
    sent = int(summary.split()[1])  # "ecu-sim: N frames to ..."
    if sent != len(lines) + clock_frames:
        sys.exit(f"lost datagrams: ecu-sim sent {sent} frames, {len(lines) + clock_frames} arrived")
    text = "".join(lines).encode()
    if o.out.endswith(".gz"):
        with open(o.out, "wb") as f, gzip.GzipFile(filename="", mode="wb", fileobj=f, mtime=0, compresslevel=9) as z:
            z.write(text)
    else:
        with open(o.out, "wb") as f:
            f.write(text)
    print(f"{o.out}: {len(lines)} frames of {summary!r} ({clock_frames} SIM_Clock frames left out)")


if __name__ == "__main__":
    main()
