#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes a 10 s candump log of VCU_Pedal frames (100 Hz, pedal 0 -> 40 % -> 0) with python-can's
can.CanutilsLogWriter, the frames encoded by cantools from config/can/vehicle.dbc: the input of
the HIL test that replays a python-can log through velbenchd. Exit 77 when a module is missing."""
import os
import sys

try:
    import can
    import cantools
except ImportError as e:  # pragma: no cover
    print(f"skipped: {e}", file=sys.stderr)
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
db = cantools.database.load_file(os.path.join(here, "..", "..", "config", "can", "vehicle.dbc"))
pedal = db.get_message_by_name("VCU_Pedal")
out = sys.argv[1]
t0 = 1700000000.0
with can.CanutilsLogWriter(out, channel="vcan0") as writer:
    for k in range(1001):
        t = k * 0.01
        pct = 40.0 * min(1.0, t / 2.0, max(0.0, (10.0 - t) / 2.0))
        data = pedal.encode({"AccelPedalPos": round(pct, 1), "BrakePressure": 0.0}, strict=False)
        writer.on_message_received(can.Message(timestamp=t0 + t, arbitration_id=pedal.frame_id,
                                               is_extended_id=False, data=data))
print(f"{out}: 1001 frames")
