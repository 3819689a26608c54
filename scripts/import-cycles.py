#!/usr/bin/env python3
"""Finds import circles between sibling modules: under any parent module (the crate root included), child A uses
something of child B and B, directly or through other children of the same parent, uses A.

A module and its own submodules are one unit at the parent's level: a path from anywhere inside child A to
anywhere inside child B is an edge A -> B among the parent's children. A parent that re-exports its children's
items, and children that use their parent's (`super::Item`, `use super::*`), are not a circle: a path into an
ancestor or a descendant of the module that uses it is no edge.

Paths followed, with comments and strings left out:
- `crate::...`, `super::...` (repeated: `super::super::...`) and `self::...`, in `use` trees (braces expanded)
  and anywhere in the code;
- in `use` trees, paths that start with a child module of the module they are in;
- `name::...` where `name` is a module that a glob import (`use super::*`) brings in.
`super::` is taken relative to the innermost module that contains it, inline `mod name { ... }` included.

Usage: scripts/import-cycles.py [CRATES_DIR]   (default: crates). Exit code 1 and the circles printed if any.
       scripts/import-cycles.py --self-test     builds circles through `super::` in a temporary crate and checks
                                                 that they are found (and that parent/child use is not one)."""

import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rust_source import strip_code  # noqa: E402

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
ANCHORED = re.compile(r"(?<![A-Za-z0-9_:])(crate|super|self)((?:\s*::\s*" + IDENT + r")+)")
USE = re.compile(r"(?<![A-Za-z0-9_])use\s+([^;]+);")
INLINE_MOD = re.compile(r"(?<![A-Za-z0-9_])mod\s+(" + IDENT + r")\s*\{")
BARE = re.compile(r"(?<![A-Za-z0-9_:])(" + IDENT + r")\s*::")


def module_of(src: Path, file: Path) -> tuple:
    parts = list(file.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return tuple(parts)


def inline_modules(code: str, here: tuple) -> list:
    """(start, end, module) of every inline `mod name { ... }` in a file's code, nested ones with their full path."""
    found = []
    for m in INLINE_MOD.finditer(code):
        depth, end = 0, len(code)
        for k in range(m.end() - 1, len(code)):
            if code[k] == "{":
                depth += 1
            elif code[k] == "}":
                depth -= 1
                if depth == 0:
                    end = k
                    break
        found.append([m.start(), end, m.group(1)])
    spans = []
    for start, end, name in found:
        outer = [s for s in found if s[0] < start and end <= s[1]]
        path = here + tuple(s[2] for s in sorted(outer)) + (name,)
        spans.append((start, end, path))
    return spans


def module_at(pos: int, here: tuple, spans: list) -> tuple:
    inside = [s for s in spans if s[0] <= pos <= s[1]]
    return max(inside, key=lambda s: len(s[2]))[2] if inside else here


def split_top(text: str) -> list:
    """`a, b::{c, d}, e` split at the commas outside braces."""
    parts, depth, cur = [], 0, ""
    for ch in text:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    return [p for p in parts if p.strip()]


def use_paths(tree: str, prefix: tuple = ()) -> list:
    """The paths a `use` tree names, braces expanded: each a tuple of segments (`*` ends a glob)."""
    tree = re.sub(r"\s+", " ", tree).strip()
    tree = re.sub(r"\s*::\s*", "::", tree)
    if not tree:
        return []
    brace = tree.find("{")
    if brace >= 0 and tree.endswith("}"):
        head = tuple(s for s in tree[:brace].split("::") if s)
        out = []
        for part in split_top(tree[brace + 1:-1]):
            out.extend(use_paths(part, prefix + head))
        return out
    path = tree.split(" as ")[0].strip().lstrip(":")
    segments = tuple(s for s in path.split("::") if s)
    if segments == ("self",):
        return [prefix]
    return [prefix + segments]


def resolve(segments: tuple, here: tuple, modules: set, globbed: dict, in_use: bool):
    """The absolute path (within the crate) that `segments` name from module `here`, or None if it leaves the
    crate or is not a path of it."""
    if not segments:
        return None
    head, rest = segments[0], segments[1:]
    if head == "crate":
        return rest
    if head in ("super", "self"):
        base = here
        while segments and segments[0] in ("super", "self"):
            if segments[0] == "super":
                if not base:
                    return None
                base = base[:-1]
            segments = segments[1:]
        return base + segments
    if here + (head,) in modules:
        return here + segments if in_use else None
    if head in globbed:
        return globbed[head] + segments
    return None


def module_part(path: tuple, modules: set) -> tuple:
    """The longest prefix of `path` that is a module."""
    for k in range(len(path), -1, -1):
        if path[:k] in modules or k == 0:
            return path[:k]
    return ()


def edge(source: tuple, target: tuple):
    """The sibling edge `source` -> `target` make: (parent, child of source, child of target), or None if one
    contains the other."""
    common = 0
    while common < min(len(source), len(target)) and source[common] == target[common]:
        common += 1
    if common == len(source) or common == len(target):
        return None
    parent = source[:common]
    return parent, source[common], target[common]


def edges_in(src: Path) -> dict:
    """Per parent module: child -> set of children it uses."""
    files = sorted(src.rglob("*.rs"))
    codes = {f: strip_code(f.read_text()) for f in files}
    modules = {module_of(src, f) for f in files}
    spans_of = {}
    for f in files:
        spans_of[f] = inline_modules(codes[f], module_of(src, f))
        modules.update(s[2] for s in spans_of[f])
    graph = {}

    def add(source, target):
        if target is None:
            return
        found = edge(source, module_part(target, modules))
        if found:
            parent, a, b = found
            graph.setdefault(parent, {}).setdefault(a, set()).add(b)

    for f in files:
        code, here, spans = codes[f], module_of(src, f), spans_of[f]
        uses = [(m.start(), module_at(m.start(), here, spans), use_paths(m.group(1))) for m in USE.finditer(code)]
        # Modules that glob imports bring into scope, by the module they are in: name -> path.
        globs = {}
        for pos, module, paths in uses:
            for p in paths:
                if p and p[-1] == "*":
                    g = resolve(p[:-1], module, modules, {}, True)
                    if g is not None:
                        for m in modules:
                            if len(m) == len(g) + 1 and m[:len(g)] == g:
                                globs.setdefault(module, {})[m[-1]] = m
        for pos, module, paths in uses:
            for p in paths:
                p = p[:-1] if p and p[-1] == "*" else p
                add(module, resolve(p, module, modules, globs.get(module, {}), True))
        for m in ANCHORED.finditer(code):
            module = module_at(m.start(), here, spans)
            segments = (m.group(1),) + tuple(s for s in re.split(r"\s*::\s*", m.group(2)) if s)
            add(module, resolve(segments, module, modules, {}, False))
        for m in BARE.finditer(code):
            module = module_at(m.start(), here, spans)
            name = m.group(1)
            if name in globs.get(module, {}) and module + (name,) not in modules:
                add(module, globs[module][name])
    return graph


def cycles(edges: dict) -> list:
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


def cycles_in(src: Path) -> list:
    """Every circle, as the parent module and the chain of its children."""
    out = []
    for parent, edges in sorted(edges_in(src).items()):
        for cycle in cycles(edges):
            out.append((parent, cycle))
    return out


def report(root: Path) -> list:
    lines = []
    for src in sorted(root.glob("*/src")):
        for parent, cycle in cycles_in(src):
            where = "::".join(parent) if parent else "crate"
            lines.append(f"{src.parent.name}: in {where}: " + " -> ".join(cycle))
    return lines


SELF_TEST = {
    "lib.rs": "mod a;\nmod b;\nmod outer;\nmod fine;\n",
    # A circle between top-level modules through `super::`.
    "a.rs": "use super::b::B;\npub struct A;\n",
    "b.rs": "pub struct B;\npub fn f() -> super::a::A { super::a::A }\n",
    # A circle between the children of a module, one side through a brace group, the other through a glob.
    "outer.rs": "mod x;\nmod y;\npub use x::X;\n",
    "outer/x.rs": "use super::{y::Y, X as _};\npub struct X;\n",
    "outer/y.rs": "use super::*;\npub struct Y;\nfn g() -> x::X { x::X }\n",
    # Parent and children using each other, and a test module using its parent: no circle.
    "fine.rs": "mod inner;\npub use inner::I;\npub struct F;\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n",
    "fine/inner.rs": "use super::F;\npub struct I(F);\n// use super::super::a::A; in a comment\n",
}


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "demo" / "src"
        for name, text in SELF_TEST.items():
            path = src / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        got = sorted((parent, tuple(cycle)) for parent, cycle in cycles_in(src))
    want = [((), ("a", "b", "a")), (("outer",), ("x", "y", "x"))]
    if got != want:
        print(f"import-cycles self-test failed: found {got}, expected {want}")
        return 1
    print("import-cycles self-test passed")
    return 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "crates")
    lines = report(root)
    for line in lines:
        print(line)
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
