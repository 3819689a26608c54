#!/usr/bin/env python3
"""Size limits of the sources in crates/*/src: no file over MAX_FILE lines, no function over MAX_FN lines.

Small modules with one job are easier to read and review; these limits keep them so. A function's length is
counted from the line of its `fn` to the line of its closing brace, found by matching braces outside strings,
chars and comments. Exits 1 and lists every offender; prints the longest of each kind otherwise.
"""
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from rust_source import strip_code  # noqa: E402

MAX_FILE = 700
MAX_FN = 120
FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"[^\"]*\"\s+)?fn\s+(\w+)")


def function_lengths(text):
    """(name, first line, length in lines) of every function with a body."""
    code = strip_code(text)
    lines = code.split("\n")
    offsets, total = [], 0
    for line in lines:
        offsets.append(total)
        total += len(line) + 1
    found = []
    for number, line in enumerate(lines):
        m = FN.match(line)
        if not m:
            continue
        # The body starts at the first `{` after the signature, unless a `;` ends it first (a declaration).
        pos = offsets[number] + m.end()
        depth_paren = 0
        while pos < len(code):
            ch = code[pos]
            if ch in "([<":
                depth_paren += 1
            elif ch in ")]>":
                depth_paren -= 1
            elif ch == ";" and depth_paren <= 0:
                pos = -1
                break
            elif ch == "{" and depth_paren <= 0:
                break
            pos += 1
        if pos < 0 or pos >= len(code):
            continue
        depth = 0
        for end in range(pos, len(code)):
            if code[end] == "{":
                depth += 1
            elif code[end] == "}":
                depth -= 1
                if depth == 0:
                    break
        last = code.count("\n", 0, end)
        found.append((m.group(7), number + 1, last - number + 1))
    return found


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    bad = []
    longest_file, longest_fn = (0, ""), (0, "")
    for path in sorted(root.glob("crates/*/src/**/*.rs")):
        rel = path.relative_to(root)
        text = path.read_text()
        n = text.count("\n") + (0 if text.endswith("\n") else 1)
        longest_file = max(longest_file, (n, str(rel)))
        if n > MAX_FILE:
            bad.append(f"{rel}: {n} lines (at most {MAX_FILE})")
        for name, line, length in function_lengths(text):
            longest_fn = max(longest_fn, (length, f"{rel}:{line} {name}"))
            if length > MAX_FN:
                bad.append(f"{rel}:{line}: fn {name} is {length} lines (at most {MAX_FN})")
    if bad:
        print("size limits exceeded:")
        for b in bad:
            print("  " + b)
        return 1
    print(f"size limits hold: longest file {longest_file[1]} ({longest_file[0]} lines), "
          f"longest function {longest_fn[1]} ({longest_fn[0]} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
