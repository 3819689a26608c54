#!/usr/bin/env python3
"""Benchmark: the Python package's run against the command line's on the same case, back to back.

    python scripts/python-overhead.py [--bin target/release/gearsph] [--repeats 5] [--case paper-240rpm]
                                      [--set solver.end_time=10e-6]

Run it with the interpreter of an environment where `pip install .` installed gearsph (the release build), and
with the release binary (`cargo build --release`). Each repeat runs the command line, then the package, each in a
fresh process, and times the whole process (start, import, run, outputs; no figures, the same thread count).
Prints each pair and the ratio of the medians; the package's overhead is the ratio minus one.
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PY_RUN = """
import sys, gearsph
case = gearsph.Case.embedded(sys.argv[1])
for s in sys.argv[4:]:
    case = case.set(s)
gearsph.run(case, out=sys.argv[2], threads=int(sys.argv[3]), progress=False, figures=False)
"""


def timed(cmd):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default="target/release/gearsph")
    p.add_argument("--case", default="paper-240rpm")
    p.add_argument("--set", action="append", default=None, dest="sets")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    sets = a.sets or ["solver.end_time=10e-6"]
    cli, py = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.repeats):
            out = Path(tmp)
            cmd = [a.bin, "run", a.case, "--out", out / f"cli{k}", "--threads", str(a.threads), "--no-figures"]
            for s in sets:
                cmd += ["--set", s]
            cli.append(timed(cmd))
            py.append(timed([sys.executable, "-c", PY_RUN, a.case, out / f"py{k}", str(a.threads), *sets]))
            same = (out / f"cli{k}" / "history.csv").read_bytes() == (out / f"py{k}" / "history.csv").read_bytes()
            print(f"repeat {k}: command line {cli[-1]:.3f} s, Python {py[-1]:.3f} s, same history: {same}")
    ratio = statistics.median(py) / statistics.median(cli)
    print(f"median: command line {statistics.median(cli):.3f} s, Python {statistics.median(py):.3f} s, "
          f"ratio {ratio:.4f} (overhead {100 * (ratio - 1):+.2f}%)")


if __name__ == "__main__":
    main()
