# SPDX-License-Identifier: Apache-2.0
"""velbench.sweep: parameter sweeps on Dask distributed (docs/sweeps.md).

    python -m velbench.sweep config/sweeps/delay_boundary.yaml --out delay.parquet
    python -m velbench.sweep SPEC.yaml --scheduler tcp://10.0.0.5:8786   # an existing cluster

From Python:

    >>> from velbench.sweep import sweep
    >>> code, summary = sweep("config/sweeps/delay_boundary.yaml", out="delay.parquet", workers=2)
    >>> print("\\n".join(summary["lines"]))
"""
from .runner import sweep
from .store import read_results

__all__ = ["sweep", "read_results"]
