"""Shared fixtures: the command-line binary the package is compared with, and small cases."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _binary():
    given = os.environ.get("GEARSPH_BIN")
    if given:
        return pathlib.Path(given)
    for profile in ("release", "debug"):
        candidate = ROOT / "target" / profile / "gearsph"
        if candidate.is_file():
            return candidate
    return None


@pytest.fixture(scope="session")
def cli():
    """``cli(*args)``: the command line's CompletedProcess (text, captured). Skipped where no binary is built,
    unless GEARSPH_REQUIRE_CLI is set (CI), where that is a failure."""
    binary = _binary()
    if binary is None or not binary.is_file():
        if os.environ.get("GEARSPH_REQUIRE_CLI"):
            pytest.fail("no gearsph binary: set GEARSPH_BIN or build it (cargo build -p gearsph)")
        pytest.skip("no gearsph binary to compare with")

    def call(*args, cwd=None):
        return subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True, cwd=cwd)

    return call


@pytest.fixture()
def small_blocks():
    """The embedded block impact at 0.5 mm spacing over 2 us: 1600 particles, about 130 steps."""
    import gearsph

    return (
        gearsph.Case.embedded("block-impact")
        .set("discretization.spacing", 0.5e-3)
        .set("solver.end_time", 2e-6)
        .set("output.snapshot_interval", 0.5e-6)
    )
