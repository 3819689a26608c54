#!/usr/bin/env python3
"""Finds import circles between the modules of each crate: module A uses (`use crate::...`) something of module B
and B, directly or through others, uses A (through `use crate::...` or a path `crate::...` in the code). A module and its own submodules are one unit here (a parent that
re-exports its children's items, and children that use their parent's, are not a circle).

Usage: scripts/import-cycles.py [CRATES_DIR]   (default: crates). Exit code 1 and the circles printed if any."""

import re
import sys
from pathlib import Path

PATH = re.compile(r"\bcrate::([A-Za-z0-9_:]+)")
COMMENT = re.compile(r"//.*$", re.M)


def module_of(src: Path, file: Path) -> tuple:
    parts = list(file.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return tuple(parts)


def unit(path: tuple, modules: set) -> tuple:
    """The top-level module a path into the crate belongs to."""
    return path[:1] if path and path[:1] in modules else ()


def cycles_in(src: Path) -> list:
    files = sorted(src.rglob("*.rs"))
    tops = {module_of(src, f)[:1] for f in files if module_of(src, f)}
    edges = {}
    for f in files:
        here = unit(module_of(src, f), tops)
        if not here:
            continue
        for target in PATH.findall(COMMENT.sub("", f.read_text())):
            there = unit(tuple(target.split("::")), tops)
            if there and there != here:
                edges.setdefault(here, set()).add(there)
    found, state = [], {}

    def visit(node, stack):
        state[node] = "open"
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == "open":
                found.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = "done"

    for node in sorted(edges):
        if node not in state:
            visit(node, [node])
    return found


def main() -> int:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "crates")
    bad = 0
    for src in sorted(root.glob("*/src")):
        for cycle in cycles_in(src):
            bad += 1
            print(f"{src.parent.name}: " + " -> ".join("::".join(m) for m in cycle))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
