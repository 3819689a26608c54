#!/usr/bin/env python3
"""One name per concept: no `pub` struct, enum, trait or type name may be defined in two places in crates/*/src.

Two public types of one name, in different modules or crates, make every reader (and every `use`) ask which one
is meant. A definition is a line `pub struct Name`, `pub enum Name`, `pub trait Name` or `pub type Name`,
`pub(crate)` and the like included; re-exports (`pub use`) are not definitions. Comments are left out.

Usage: scripts/check-names.py [ROOT]   (default: the repository). Exit code 1 and every duplicate listed with the
       places it is defined.
       scripts/check-names.py --self-test   checks that a name defined twice in a temporary tree is found, and
                                            that re-exports and names in comments are not counted.
"""
import re
import sys
import tempfile
from pathlib import Path

DEFINITION = re.compile(r"^\s*pub(\([a-z]+\))? (struct|enum|trait|type) ([A-Z][A-Za-z0-9]*)", re.M)
COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


def definitions(root: Path) -> dict:
    """Name -> list of `path:line` where a public type of that name is defined."""
    found = {}
    for path in sorted(root.glob("crates/*/src/**/*.rs")):
        text = COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), path.read_text())
        for m in DEFINITION.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            found.setdefault(m.group(3), []).append(f"{path.relative_to(root)}:{line}")
    return found


def duplicates(root: Path) -> dict:
    return {name: places for name, places in sorted(definitions(root).items()) if len(places) > 1}


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        files = {
            "crates/a/src/lib.rs": "pub mod x;\npub struct Solver;\npub use x::Settings;\n",
            "crates/a/src/x.rs": "// the solver\npub(crate) enum Solver { A }\npub struct Settings;\n// pub struct Settings;\n",
            "crates/b/src/lib.rs": "pub type Point = [f64; 3];\n/* pub trait Point {} */\n",
        }
        for name, text in files.items():
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(text)
        got = {name: len(places) for name, places in duplicates(root).items()}
    if got != {"Solver": 2}:
        print(f"check-names self-test failed: found {got}, expected {{'Solver': 2}}")
        return 1
    print("check-names self-test passed")
    return 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent
    dups = duplicates(root)
    if dups:
        print("public type names defined more than once:")
        for name, places in dups.items():
            print(f"  {name}: " + ", ".join(places))
        return 1
    print(f"one name per concept: {len(definitions(root))} public type names, each defined once")
    return 0


if __name__ == "__main__":
    sys.exit(main())
