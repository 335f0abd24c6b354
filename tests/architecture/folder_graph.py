#!/usr/bin/env python3
"""The folders of the DEM library and the includes between them form a graph without cycles.

A file belongs to the folder it lives in: dem/src/<folder>/ or dem/include/fibredem/<folder>/
(dem/include/fibredem/types.hpp belongs to none and includes no folder). An include names a
folder as "fibredem/<folder>/...", "<folder>/..." (from dem/src) or "../<folder>/...". Prints the
graph, and every include of a cycle it finds; exits 1 on a cycle or an include of a missing file.
"""
import collections
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SRC, INCLUDE = ROOT / "dem" / "src", ROOT / "dem" / "include" / "fibredem"
FOLDERS = sorted(p.name for p in SRC.iterdir() if p.is_dir())


def folder_of(path):
    rel = path.relative_to(SRC if SRC in path.parents else INCLUDE)
    return rel.parts[0] if len(rel.parts) > 1 else None


def included_folder(path, name):
    parts = name.split("/")
    if parts[0] == "fibredem":
        target = INCLUDE.joinpath(*parts[1:])
        parts = parts[1:]
    elif parts[0] == "..":
        target = (path.parent / name).resolve()
        parts = parts[1:]
    elif parts[0] in FOLDERS:
        target = SRC / name
    else:
        return None, None  # a file next to the includer, or another library's
    return (parts[0] if len(parts) > 1 else None), target


def main():
    edges = collections.defaultdict(list)  # (from, to) -> [(file, include)]
    missing = []
    files = [p for p in list(SRC.rglob("*")) + list(INCLUDE.rglob("*")) if p.suffix in (".cpp", ".hpp")]
    for path in files:
        here = folder_of(path)
        for name in re.findall(r'^#include "([^"]+)"', path.read_text(), re.M):
            there, target = included_folder(path, name)
            if target is not None and not target.exists():
                missing.append(f"{path.relative_to(ROOT)}: {name} does not exist")
            if there is not None and there != here:
                if here is None:
                    missing.append(f"{path.relative_to(ROOT)} is in no folder but includes {name}")
                else:
                    edges[(here, there)].append((path.relative_to(ROOT), name))
    graph = collections.defaultdict(set)
    for a, b in edges:
        graph[a].add(b)
    for a in sorted(graph):
        print(f"{a} -> {', '.join(sorted(graph[a]))}")
    # Depth-first search for a back edge.
    state, cycles = {}, []

    def visit(node, stack):
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])
    for cycle in cycles:
        print("cycle: " + " -> ".join(cycle), file=sys.stderr)
        for a, b in zip(cycle, cycle[1:]):
            for f, name in edges[(a, b)]:
                print(f"  {f}: #include \"{name}\"", file=sys.stderr)
    for m in missing:
        print(m, file=sys.stderr)
    return 1 if cycles or missing else 0


if __name__ == "__main__":
    sys.exit(main())
