#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Independent cross-check of the C++ controller design with python-control.

Reads the JSON of `velbench analyze --json` (the plant matrices A, B1, C and the weights), designs
LQ and LQI with control.lqr and places the observers with control.place (KNV/Tits-Yang, scipy),
and prints a golden JSON that tests/unit/design_crosscheck_test.cpp compares the C++ design
against (to 1e-6 relative, on the very same matrices).

Regenerate the committed golden file with:
    build/release/velbench analyze --json | python3 scripts/crosscheck_design.py \
        > tests/golden/design_python_control.json
"""
import json
import sys

import control
import numpy as np


def precompensator(A, B, C, K):
    return float(1.0 / (C @ np.linalg.solve(-A + B @ K, B))[0, 0])


def main() -> int:
    data = json.load(sys.stdin)
    plant = data["plant"]
    A = np.array(plant["A"], dtype=float)
    B = np.array(plant["B1"], dtype=float).reshape(5, 1)
    C = np.array(plant["C"], dtype=float).reshape(1, 5)

    lq_w = data["weights"]["LQ"]
    K_lq, _, _ = control.lqr(A, B, np.diag(lq_w["Q_diag"]), lq_w["R"])
    lq_poles = np.linalg.eigvals(A - B @ K_lq)
    L_lq = control.place(A.T, C.T, lq_poles).T

    lqi_w = data["weights"]["LQI"]
    Aa = np.block([[A, np.zeros((5, 1))], [C, np.zeros((1, 1))]])
    Ba = np.vstack([B, [[0.0]]])
    K_lqi, _, _ = control.lqr(Aa, Ba, np.diag(lqi_w["Q_diag"]), lqi_w["R"])
    K_x = K_lqi[:, :5]
    lqi_poles = np.linalg.eigvals(A - B @ K_x)
    L_lqi = control.place(A.T, C.T, lqi_poles).T

    def poles(p):
        p = sorted(p, key=lambda z: (-z.real, z.imag))
        return [[float(z.real), float(z.imag)] for z in p]

    out = {
        "generated_by": "scripts/crosscheck_design.py, python-control " + control.__version__,
        "A": A.tolist(),
        "B1": B.ravel().tolist(),
        "C": C.ravel().tolist(),
        "weights": data["weights"],
        "LQ": {"K": K_lq.ravel().tolist(), "L": L_lq.ravel().tolist(),
               "F": precompensator(A, B, C, K_lq), "state_feedback_poles": poles(lq_poles)},
        "LQI": {"K": K_lqi.ravel().tolist(), "L": L_lqi.ravel().tolist(),
                "F": precompensator(A, B, C, K_x), "state_feedback_poles": poles(lqi_poles)},
    }
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
