#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The layering of src/ folders: every #include "velbench/<folder>/..." between two folders of
src/ and include/velbench/ must follow an edge of the table in docs/design-notes.md ("Layers"),
and neither the table nor the includes may form a cycle. Fails naming the file and line of an
include outside the table, or the cycle.

    python3 tests/integration/layering_test.py [--root REPO]
"""
import argparse
import collections
import os
import re
import sys

INCLUDE = re.compile(r'\s*#\s*include\s+"velbench/([a-z_]+)/')
ROW = re.compile(r'^\|\s*`([a-z_]+)/`\s*\|\s*(.*?)\s*\|\s*$')


def read_table(path):
    """{folder: set of folders it may include} from the Layers table."""
    allowed, in_layers = {}, False
    for line in open(path, encoding="utf-8"):
        if line.startswith("## "):
            in_layers = line.strip() == "## Layers"
            continue
        m = ROW.match(line) if in_layers else None
        if m:
            allowed[m.group(1)] = set(re.findall(r"`([a-z_]+)`", m.group(2)))
    return allowed


def read_includes(root):
    """[(folder, included folder, file, line number)] for includes between folders."""
    out = []
    for top in ("src", "include/velbench"):
        base = os.path.join(root, top)
        for d, _, files in os.walk(base):
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(d, f)
                rel = os.path.relpath(path, base)
                if os.sep not in rel:
                    continue  # top-level generated or umbrella headers
                folder = rel.split(os.sep)[0]
                for n, line in enumerate(open(path, encoding="utf-8"), 1):
                    m = INCLUDE.match(line)
                    if m and m.group(1) != folder:
                        out.append((folder, m.group(1), os.path.relpath(path, root), n))
    return out


def find_cycle(graph):
    """One cycle of the graph as a list of nodes, or None."""
    state, stack = {}, []

    def visit(a):
        state[a] = 1
        stack.append(a)
        for b in sorted(graph.get(a, ())):
            if state.get(b) == 1:
                return stack[stack.index(b):] + [b]
            if b not in state:
                c = visit(b)
                if c:
                    return c
        stack.pop()
        state[a] = 2
        return None

    for a in sorted(graph):
        if a not in state:
            c = visit(a)
            if c:
                return c
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    root = os.path.abspath(ap.parse_args().root)
    table = read_table(os.path.join(root, "docs", "design-notes.md"))
    if not table:
        print("layering: no '## Layers' table in docs/design-notes.md", file=sys.stderr)
        return 1
    failures = []
    cycle = find_cycle(table)
    if cycle:
        failures.append("the Layers table has a cycle: " + " -> ".join(cycle))
    graph = collections.defaultdict(set)
    for folder, dep, path, line in read_includes(root):
        graph[folder].add(dep)
        if folder not in table:
            failures.append(f"{path}:{line}: folder '{folder}/' is not in the Layers table of docs/design-notes.md")
        elif dep not in table[folder]:
            failures.append(f"{path}:{line}: '{folder}/' includes '{dep}/', not an edge of the Layers table "
                            f"(allowed: {', '.join(sorted(table[folder])) or 'nothing'})")
    cycle = find_cycle(graph)
    if cycle:
        failures.append("include cycle between src/ folders: " + " -> ".join(cycle))
    for f in sorted(set(failures)):
        print("layering: " + f, file=sys.stderr)
    if failures:
        return 1
    print(f"layering: {len(graph)} folders, {sum(len(v) for v in graph.values())} edges, "
          "all in the Layers table, no cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())
