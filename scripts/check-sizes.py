#!/usr/bin/env python3
"""Size limits of the sources in crates/*/src: no file over MAX_FILE lines, no function over MAX_FN lines.

Small modules with one job are easier to read and review; these limits keep them so. A function's length is
counted from the line of its `fn` to the line of its closing brace, found by matching braces outside strings,
chars and comments. Exits 1 and lists every offender; prints the longest of each kind otherwise.
"""
import pathlib
import re
import sys

MAX_FILE = 700
MAX_FN = 120
FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"[^\"]*\"\s+)?fn\s+(\w+)")


def strip_code(text):
    """The text with comments, strings and char literals blanked (newlines kept), so that braces can be counted."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:i + 10]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            hashes = re.match(r'r(#*)"', text[i:]).group(1)
            end = text.find('"' + hashes, i + len(hashes) + 2)
            end = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i:j + 1]))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\.|\\u\{[0-9a-fA-F]+\}|\\x[0-9a-fA-F]{2}|[^\\'])'", text[i:i + 12])
            if m:
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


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
