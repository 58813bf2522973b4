# SPDX-License-Identifier: Apache-2.0
"""The examples of docs/sweeps.md, run in document order in a scratch directory: the YAML blocks
headed `# docs/sweeps.md example: NAME` are written to NAME, the `$ ` lines of the console
blocks run in a shell (`velbench`: $VELBENCH_CLI's, as ctest sets it, else PATH's), the Python blocks headed
`# docs/sweeps.md example` run in one namespace."""
import os
import re
import subprocess
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "sweeps.md"
HEADER = "# docs/sweeps.md example"


def examples():
    """[(kind, text)] of the marked blocks, in document order."""
    out = []
    for lang, body in re.findall(r"```(\w+)\n(.*?)```", DOC.read_text(), flags=re.S):
        if lang == "console":
            out += [("shell", line[2:]) for line in body.splitlines() if line.startswith("$ ")]
        elif lang in ("yaml", "python") and body.startswith(HEADER):
            out.append((lang, body))
    return out


def test_the_page_has_examples_of_each_kind():
    kinds = {kind for kind, _ in examples()}
    assert kinds == {"yaml", "shell", "python"}


def test_examples_of_docs_sweeps_md_run(tmp_path, monkeypatch):
    env = dict(os.environ)
    if env.get("VELBENCH_CLI"):
        env["PATH"] = os.path.dirname(env["VELBENCH_CLI"]) + os.pathsep + env["PATH"]
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for kind, text in examples():
        if kind == "yaml":
            name = text.splitlines()[0].split(":", 1)[1].strip()
            (tmp_path / name).write_text(text)
        elif kind == "shell":
            done = subprocess.run(text, shell=True, env=env, capture_output=True, text=True, timeout=300)
            assert done.returncode == 0, f"{text}\n{done.stdout}\n{done.stderr}"
        else:
            exec(compile(text, f"{DOC}:python example", "exec"), namespace)  # noqa: S102
    assert (tmp_path / "quick_grid.png").exists()
    assert (tmp_path / "quick_mc.png").exists()


if __name__ == "__main__":
    raise SystemExit(pytest.main([__file__, "-v"]))
