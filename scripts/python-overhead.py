#!/usr/bin/env python3
"""Benchmark: the Python package's run against the command line's on the same case, back to back.

    python scripts/python-overhead.py [--bin target/release/gearsph] [--repeats 5] [--case paper-240rpm]
                                      [--set solver.end_time=10e-6]

Run it with the interpreter of an environment where `pip install .` installed gearsph (the release build), and
with the release binary (`cargo build --release`). Each repeat runs the command line, then the package, each in a
fresh process (no figures, the same thread count), and compares three times: the whole process (the interpreter's
start and the imports included), the `gearsph.run` call against the command line's process, and each run's own
wall time (summary.json's `wall_time_s`: set-up, steps and outputs, the package's progress hook and signal
polling included); and the CPU seconds of the whole process and of the call (all threads), which other work on
the machine disturbs less than wall times. Prints each pair and the ratio of the medians; the package's overhead is the ratio minus one.
"""

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PY_RUN = """
import sys, time, gearsph
case = gearsph.Case.embedded(sys.argv[1])
for s in sys.argv[4:]:
    case = case.set(s)
t, cpu = time.perf_counter(), time.process_time()
gearsph.run(case, out=sys.argv[2], threads=int(sys.argv[3]), progress=False, figures=False)
print(time.perf_counter() - t, time.process_time() - cpu)
"""


def timed(cmd):
    """Wall and CPU seconds (user and system, all threads) of a child process, and what it printed."""
    t, before = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
    said = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    return time.perf_counter() - t, cpu, said


def wall(out):
    return json.loads((out / "summary.json").read_text())["wall_time_s"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default="target/release/gearsph")
    p.add_argument("--case", default="paper-240rpm")
    p.add_argument("--set", action="append", default=None, dest="sets")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    sets = a.sets or ["solver.end_time=10e-6"]
    times = {name: ([], []) for name in ("process", "call", "run", "process CPU", "call CPU")}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.repeats):
            out = Path(tmp)
            cmd = [a.bin, "run", a.case, "--out", out / f"cli{k}", "--threads", str(a.threads), "--no-figures"]
            for s in sets:
                cmd += ["--set", s]
            cli_process, cli_cpu, _ = timed(cmd)
            py_run = [sys.executable, "-c", PY_RUN, a.case, out / f"py{k}", str(a.threads), *sets]
            py_process, py_cpu, said = timed(py_run)
            call, call_cpu = map(float, said.split()[-2:])
            pairs = {
                "process": (cli_process, py_process),
                "call": (cli_process, call),
                "run": (wall(out / f"cli{k}"), wall(out / f"py{k}")),
                "process CPU": (cli_cpu, py_cpu),
                "call CPU": (cli_cpu, call_cpu),
            }
            for name, (c, p) in pairs.items():
                times[name][0].append(c)
                times[name][1].append(p)
            same = (out / f"cli{k}" / "history.csv").read_bytes() == (out / f"py{k}" / "history.csv").read_bytes()
            print(f"repeat {k}: " + ", ".join(f"{n} {c:.3f} / {p:.3f} s" for n, (c, p) in pairs.items())
                  + f" (command line / Python), same history: {same}")
    for name, (c, p) in times.items():
        ratio = statistics.median(p) / statistics.median(c)
        print(f"median {name}: command line {statistics.median(c):.3f} s, Python {statistics.median(p):.3f} s, "
              f"ratio {ratio:.4f} (overhead {100 * (ratio - 1):+.2f}%)")


if __name__ == "__main__":
    main()
