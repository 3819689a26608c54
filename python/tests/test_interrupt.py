"""Ctrl-C during a run: KeyboardInterrupt once the run has stopped and written its checkpoint; resume then
completes it bit for bit. Also the progress callback, and the cost of importing the package."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import gearsph

# 6400 particles, 0.25 mm spacing, about 330 steps: long enough to be interrupted midway.
LONGER = ["discretization.spacing=0.25e-3", "solver.end_time=5e-6", "output.snapshot_interval=0.25e-6"]

CHILD = textwrap.dedent(
    """
    import signal, sys, time, gearsph
    # Python keeps SIGINT ignored when it starts with it ignored (a shell's background job): handle it as usual.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    case = gearsph.Case.embedded("block-impact")
    for s in sys.argv[2:]:
        case = case.set(s)
    def told(t, end, steps, rate):
        if steps == 40:
            print("running", flush=True)
            # The run waits here while the signal arrives and is handled, so that a loaded machine cannot let it
            # finish first.
            time.sleep(1.0)
    try:
        gearsph.run(case, out=sys.argv[1], threads=1, progress=told, figures=False)
        print("completed", flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
    """
)


def test_sigint_raises_keyboard_interrupt_and_resume_completes_bit_for_bit(tmp_path, cli):
    out = tmp_path / "stopped"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(out), *LONGER], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "running"
    child.send_signal(signal.SIGINT)
    said, _ = child.communicate(timeout=120)
    assert said.strip() == "interrupted" and child.returncode == 0
    assert (out / "checkpoint.bin").is_file()
    stopped = gearsph.Result(out).summary
    assert stopped["interrupted"] and 0 < stopped["simulated_time_s"] < 5e-6
    resumed = gearsph.resume(out, progress=False, figures=False)
    assert resumed.summary["status"] == "completed"
    args = ["run", "block-impact", "--out", tmp_path / "whole", "--no-figures"]
    for s in LONGER:
        args += ["--set", s]
    proc = cli(*args)
    assert proc.returncode == 0, proc.stderr
    for name in ("history.csv", "probes.csv"):
        assert (out / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name


def test_the_progress_callback_sees_the_simulated_time_grow_to_the_end(tmp_path, small_blocks):
    seen = []
    gearsph.run(small_blocks, out=tmp_path / "r", progress=lambda t, end, steps, rate: seen.append((t, end, steps)),
                figures=False)
    assert seen and all(end == 2e-6 for _, end, _ in seen)
    assert [s for _, _, s in seen] == list(range(20, 20 * len(seen) + 1, 20))
    assert all(a[0] < b[0] for a, b in zip(seen, seen[1:]))
    assert seen[-1][0] <= 2e-6


def test_an_exception_in_the_callback_stops_the_run_and_is_raised(tmp_path, small_blocks):
    def fail(t, end, steps, rate):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        gearsph.run(small_blocks, out=tmp_path / "r", progress=fail, figures=False)
    assert (tmp_path / "r" / "checkpoint.bin").is_file()


def test_import_takes_under_a_second():
    """The import itself, measured in a fresh interpreter (without the interpreter's own start)."""
    code = "import time; t = time.perf_counter(); import gearsph; print(time.perf_counter() - t)"
    took = min(float(subprocess.check_output([sys.executable, "-c", code], text=True)) for _ in range(3))
    assert took < 1.0


def _run_in_child(out, overrides):
    case = gearsph.Case.embedded("block-impact")
    for s in overrides:
        case = case.set(s)
    return gearsph.run(case, out=out, progress=False, figures=False).summary["steps"]


def test_a_forked_child_runs_with_its_own_threads(tmp_path, small_blocks):
    """docs/python.md: after a run in the parent, a child forked from it runs as the parent does (its own pool)."""
    import multiprocessing

    parent = gearsph.run(small_blocks, out=tmp_path / "parent", progress=False, figures=False)
    with multiprocessing.get_context("fork").Pool(1) as pool:
        steps = pool.apply_async(_run_in_child, (str(tmp_path / "child"), small_blocks.overrides)).get(timeout=120)
    assert steps == parent.summary["steps"]
    assert (tmp_path / "child" / "history.csv").read_bytes() == (tmp_path / "parent" / "history.csv").read_bytes()
