"""The outputs of a run or a mesh analysis as Python objects: CSV files as pandas DataFrames (dictionaries of
numpy arrays without pandas), summary.json as a dictionary, snapshots as numpy arrays."""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from . import _native

# pandas is optional (without it, tables are dictionaries of numpy arrays) and imported when a table is first read:
# it takes longer to import than the rest of the package.
_pd: Any = ...


def _pandas() -> Any:
    """pandas, or None where it is not installed."""
    global _pd
    if _pd is ...:
        try:
            import pandas
        except ImportError:  # pragma: no cover - exercised where pandas is missing
            pandas = None
        _pd = pandas
    return _pd


def _exact_floats(pd: Any) -> dict[str, str]:
    """pandas before 3 parses floats to within an ulp unless asked for the round trip; pandas 3 parses them
    exactly by default (and deprecates the argument)."""
    return {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}


def read_table(path: str | os.PathLike[str]) -> Any:
    """A CSV file of gearsph as a DataFrame, or a dictionary of numpy arrays without pandas. Numbers are read
    as the file writes them (shortest round-trip), so every value is the run's ``f64`` exactly."""
    pd = _pandas()
    if pd is not None:
        return pd.read_csv(path, **_exact_floats(pd))
    with open(path, newline="") as f:
        header = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    columns = list(zip(*rows)) if rows else [[] for _ in header]
    table = {}
    for name, values in zip(header, columns):
        try:
            table[name] = np.array([float(v) for v in values])
        except ValueError:
            table[name] = np.array(values, dtype=object)
    return table


def _concat_profiles(tables: list[tuple[float, Any]]) -> Any:
    pd = _pandas()
    if pd is not None:
        frames = [t.assign(time_s=time)[["time_s", *t.columns]] for time, t in tables]
        return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    out: dict[str, np.ndarray] = {}
    for time, t in tables:
        n = len(next(iter(t.values()))) if t else 0
        for name, values in [("time_s", np.full(n, time)), *t.items()]:
            out[name] = np.concatenate([out[name], values]) if name in out else values
    return out


class Result:
    """The outputs of a run in its directory ``out``: read when first asked for."""

    def __init__(self, out: str | os.PathLike[str], summary: dict[str, Any] | None = None):
        self.out = Path(out)
        self._summary = summary

    @property
    def summary(self) -> dict[str, Any]:
        """summary.json: scheme, particles, steps, peaks, gear-pair data, the tooth profiles' maxima."""
        if self._summary is None:
            self._summary = json.loads((self.out / "summary.json").read_text())
        return self._summary

    @property
    def history(self) -> Any:
        """history.csv: maxima of stress, energies, contact force and root stresses against time."""
        return read_table(self.out / "history.csv")

    @property
    def probes(self) -> Any:
        """probes.csv: stress, velocity and position of each probe against time (column ``probe``)."""
        return read_table(self.out / "probes.csv")

    @property
    def profiles(self) -> Any:
        """Every ``profile_<t>us.csv`` in one table, with the profile's time first (``time_s``)."""
        entries = self.summary.get("profiles") or []
        return _concat_profiles([(p["time_s"], read_table(self.out / p["file"])) for p in entries])

    @property
    def face_loads(self) -> Any:
        """3D gear runs: every ``face_load_<t>us.csv`` (the contact load along the face width: ``z_m``,
        ``line_load_n_per_m``, ``contact_radius_driven_m``) in one table, with the profile's time first
        (``time_s``); empty where the run wrote none (2D)."""
        entries = [p for p in self.summary.get("profiles") or [] if p.get("face_load_file")]
        return _concat_profiles([(p["time_s"], read_table(self.out / p["face_load_file"])) for p in entries])

    def snapshot_times(self) -> list[float]:
        """The times of the snapshots in snapshots.pvd, s."""
        return [t for t, _ in self._snapshots()]

    def snapshot(self, time: float) -> dict[str, Any]:
        """The particle fields of the snapshot nearest to ``time`` (s): ``time`` (the snapshot's, s), ``points``
        (n, 3), and each field by name (``velocity`` (n, 3), ``stress`` (n, 9) row-major, ``von_mises``,
        ``density``, ``body``, ``fixed``, ...)."""
        snaps = self._snapshots()
        if not snaps:
            raise FileNotFoundError(f"{self.out}: the run wrote no snapshots")
        t, file = min(snaps, key=lambda s: abs(s[0] - time))
        fields = _native.read_snapshot(os.fspath(self.out / file))
        return {"time": t, **fields}

    def _snapshots(self) -> list[tuple[float, str]]:
        pvd = self.out / "snapshots.pvd"
        if not pvd.is_file():
            return []
        root = ET.parse(pvd).getroot()
        return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]

    def __repr__(self) -> str:
        return f"Result({os.fspath(self.out)!r})"


class MeshResult:
    """The outputs of a loaded mesh analysis: ``table`` (mesh.csv), ``summary`` (summary.json), ``out``.
    Unpacks as ``table, summary = gearsph.mesh(...)``."""

    def __init__(self, out: str | os.PathLike[str], summary: dict[str, Any]):
        self.out = Path(out)
        self.summary = summary

    @property
    def table(self) -> Any:
        """mesh.csv: per roll position the transmission error, mesh stiffness, load share and root stresses."""
        return read_table(self.out / "mesh.csv")

    def __iter__(self):
        yield self.table
        yield self.summary

    def __repr__(self) -> str:
        return f"MeshResult({os.fspath(self.out)!r})"
