#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""`velbench drive-sim` as a process, driven by a controller written here from
docs/drive-protocol.md alone (struct layouts below): the handshake, enable, cyclic frames with a
moment reference, a malformed datagram, then silence: the watchdog line on stderr at the moment
it trips (its silence >= the watchdog), the latched torque-free status, a fault reset, and the
--json summary's counts. Loopback, kernel-chosen ports, bounded time. Exit 77 (skipped) when the
velbench given has no drive-sim command yet.

    python3 tests/integration/drive_sim_cli_test.py --cli build/release/velbench
"""
import argparse
import json
import re
import socket
import struct
import subprocess
import sys
import time

MAGIC, VERSION, COMMAND, STATUS = 0x49504256, 1, 1, 2
ENABLE, FAULT_RESET, CONNECT = 1, 2, 4
READY, ENABLED, FAULT, WATCHDOG = 1, 2, 4, 8
# header: magic u32, version u16, type u16, length u16, reserved u16, seq u32
COMMAND_FMT = "<IHHHHI q H H I dddd"  # + t_us, control, reserved, reserved, refs L/R, M*_drive, brake
STATUS_FMT = "<IHHHHI I I q H H I 6d 6d"  # + command seq, reserved, t_us, status L/R, reserved, sides


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Controller:
    def __init__(self, listen_port, drive_port):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", listen_port))
        self.sock.settimeout(2.0)
        self.drive = ("127.0.0.1", drive_port)
        self.seq = 1000

    def exchange(self, control, moment_nm):
        self.seq += 1
        frame = struct.pack(COMMAND_FMT, MAGIC, VERSION, COMMAND, 64, 0, self.seq,
                            int(time.monotonic() * 1e6), control, 0, 0, moment_nm, moment_nm, 30.0, 0.0)
        assert len(frame) == 64
        self.sock.sendto(frame, self.drive)
        data, _ = self.sock.recvfrom(1024)
        f = struct.unpack(STATUS_FMT, data)
        assert len(data) == 136 and f[0] == MAGIC and f[2] == STATUS and f[3] == 136, f[:4]
        assert f[6] == self.seq, f"answers {f[6]}, sent {self.seq}"
        return {"status": (f[9], f[10]), "left": f[12:18], "right": f[18:24]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    args = ap.parse_args()
    probe = subprocess.run([args.cli, "drive-sim", "--help"], capture_output=True, text=True)
    if probe.returncode != 0:
        print("skipped: this velbench has no drive-sim command", file=sys.stderr)
        return 77
    ctl_port, drive_port = free_port(), free_port()
    watchdog_s = 0.02
    proc = subprocess.Popen([args.cli, "drive-sim", "--listen", f"127.0.0.1:{drive_port}", "--peer",
                             f"127.0.0.1:{ctl_port}", "--watchdog", str(watchdog_s), "--duration", "3", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert "drive-sim: drives on" in proc.stderr.readline()
        c = Controller(ctl_port, drive_port)
        st = c.exchange(CONNECT | FAULT_RESET, 0.0)
        assert st["status"] == (READY, READY), st
        assert st["left"] == (0.0,) * 6, st  # the bench at rest, not stepped by a connect
        st = c.exchange(CONNECT | ENABLE, 0.0)
        assert st["status"] == (READY | ENABLED,) * 2, st
        cycles = 500
        for _ in range(cycles):
            st = c.exchange(ENABLE, 200.0)
        assert st["status"] == (READY | ENABLED,) * 2, st
        assert st["left"][5] > 50.0, f"machine moment {st['left'][5]} after 50 ms at 200 N*m"
        c.sock.sendto(b"not a frame, only text", c.drive)  # malformed (bad magic): counted
        silent_from = time.monotonic()
        line = proc.stderr.readline()  # blocks until the watchdog trips
        seen_after = time.monotonic() - silent_from
        m = re.fullmatch(r"drive-sim: watchdog: no command for ([0-9.]+) ms, machines torque-free\n", line)
        assert m, line
        assert watchdog_s * 1e3 <= float(m.group(1)) < watchdog_s * 1e3 + 30.0, line
        assert seen_after < 1.0, seen_after
        st = c.exchange(ENABLE, 200.0)
        assert st["status"] == (FAULT | WATCHDOG,) * 2, st
        moment_after = st["left"][5]
        st = c.exchange(ENABLE | FAULT_RESET, 200.0)
        assert st["status"] == (READY | ENABLED,) * 2, st
        assert proc.stderr.readline() == "drive-sim: fault reset: watchdog cleared\n"
        out, err = proc.communicate(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, (proc.returncode, err)
    s = json.loads(out)
    assert s["command"] == "drive-sim", s
    assert s["cycles"] == cycles + 2, s  # + the frame while tripped and the fault reset
    assert s["connects"] == 2 and s["commands_lost"] == 0, s
    assert s["malformed"] == 1 and s["malformed_by_reason"]["bad_magic"] == 1, s
    assert s["watchdog_trips"] >= 2, s  # the one above, and the silence before --duration ends
    assert s["trips"][0]["silence_s"] >= watchdog_s, s
    assert s["torque_free"] and s["watchdog_latched"], s
    assert abs(s["simulated_s"] - s["cycles"] * 1e-4) < 1e-12, s
    print(f"drive-sim: watchdog seen {seen_after * 1e3:.1f} ms after the last frame ({m.group(1)} ms reported); "
          f"machine moment {moment_after:.1f} N*m one period after (drive lag and T_d still to pass)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
