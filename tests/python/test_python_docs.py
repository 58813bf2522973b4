# SPDX-License-Identifier: Apache-2.0
"""Every ```python block of docs/python.md runs as written (from the repository root, as the page
says), so the page cannot drift from the package."""
import os
import re

import pytest

ROOT = os.environ.get("VELBENCH_SOURCE_DIR",
                      os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PAGE = os.path.join(ROOT, "docs", "python.md")
BLOCKS = re.findall(r"^```python\n(.*?)^```", open(PAGE).read(), flags=re.S | re.M)


def test_the_page_has_examples():
    assert len(BLOCKS) >= 6


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_example_runs(index, monkeypatch):
    monkeypatch.chdir(ROOT)
    code = compile(BLOCKS[index], f"{PAGE} python block {index + 1}", "exec")
    exec(code, {"__name__": f"docs_python_{index + 1}"})
