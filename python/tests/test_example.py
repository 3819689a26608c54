"""examples/speed_sweep.py runs, at a reduced size, and finds the contact force linear in the speed."""

import csv
import pathlib
import subprocess
import sys

import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "speed_sweep.py"


def test_the_speed_sweep_writes_its_table_and_figure(tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    subprocess.run([sys.executable, EXAMPLE, "--end-time", "3e-6", "--spacing", "0.5e-3", "--out", tmp_path],
                   check=True, capture_output=True)
    rows = list(csv.DictReader((tmp_path / "sweep.csv").open()))
    assert len(rows) == 6 and (tmp_path / "sweep.png").stat().st_size > 10_000
    for module in {r["module_m"] for r in rows}:
        force = {float(r["speed_rpm"]): float(r["peak_contact_force_n_per_m"]) for r in rows if r["module_m"] == module}
        # The recommended scheme's contact force is linear in the impact speed (docs/validation.md: within 2% row
        # by row); the peaks of 240 and 60 rpm are then 4 apart.
        assert force[240.0] / force[60.0] == pytest.approx(4.0, rel=0.02)
