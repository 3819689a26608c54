"""Runs, resumes, the loaded mesh analysis, the paper's study, and gear data: the command line's subcommands as
functions."""

from __future__ import annotations

import json
import os
from typing import Any, Iterable, Optional, Sequence, Union

from . import _native
from ._case import Case
from ._progress import Progress, watching
from ._results import MeshResult, Result

PathLike = Union[str, "os.PathLike[str]"]


def _case(case: Union[Case, str, "os.PathLike[str]"]) -> Case:
    return case if isinstance(case, Case) else Case.load(case)


def run(
    case: Union[Case, PathLike],
    out: Optional[PathLike] = None,
    threads: Optional[int] = None,
    progress: Progress = True,
    force: bool = False,
    figures: bool = True,
) -> Result:
    """Runs ``case`` (a :class:`Case`, a case file or an embedded name) as ``gearsph run`` does and returns its
    outputs. ``out`` defaults to the command line's choice (``output.dir``, or ``out/<name>``); ``force``
    overwrites it; ``threads`` is this call's worker thread count (default: all cores; the results do not depend
    on it); ``progress`` is True (a bar), False, or ``callback(time_s, end_time_s, steps, rate)``. The GIL is
    released while the solver runs."""
    case = _case(case)
    out = os.fspath(out) if out is not None else case.default_out()
    with watching(progress) as callback:
        summary = _native.run(*case._parts(), out, threads, force, figures, callback, "gearsph.run (Python)")
    return Result(out, json.loads(summary))


def resume(out: PathLike, threads: Optional[int] = None, progress: Progress = True, figures: bool = True) -> Result:
    """Continues the run in ``out`` from its checkpoint (after a Ctrl-C or a crash), as ``gearsph resume`` does:
    the outputs are those of the uninterrupted run, bit for bit."""
    out = os.fspath(out)
    with watching(progress) as callback:
        summary = _native.resume(out, threads, figures, callback, "gearsph.resume (Python)")
    return Result(out, json.loads(summary))


def _flags(**options: Any) -> list[str]:
    """Command-line flags from keyword arguments: ``profile_shift=(0.1, 0)`` is ``--profile-shift 0.1 0``; True
    is a bare flag; None and False are left out."""
    args: list[str] = []
    for name, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + name.replace("_", "-")
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            args += [flag, *map(str, value)]
        else:
            args += [flag, str(value)]
    return args


def gear(
    module: Union[float, str],
    teeth: int,
    pressure_angle_deg: Optional[float] = None,
    profile_shift: Optional[float] = None,
    addendum: Optional[float] = None,
    dedendum: Optional[float] = None,
    root_radius: Optional[float] = None,
    export: Optional[PathLike] = None,
    spacing: Optional[Union[float, str]] = None,
    teeth_modelled: Optional[Union[int, str]] = None,
    rim: Optional[float] = None,
) -> dict[str, Any]:
    """A gear's ISO 21771 data, equal to ``gearsph gear ... --json`` (SI units). ``module`` in metres or with a
    unit (``"4mm"``); ``export`` also writes the outline (.svg, .csv) or the particles (.pdb, .vtu)."""
    options = dict(locals())
    options["export"] = os.fspath(export) if export is not None else None
    args = _flags(**options)
    return json.loads(_native.gear(args))


def pair(
    module: Union[float, str],
    teeth: Sequence[int],
    profile_shift: Optional[Sequence[float]] = None,
    pressure_angle_deg: Optional[float] = None,
    addendum: Optional[float] = None,
    dedendum: Optional[float] = None,
    root_radius: Optional[float] = None,
    center_distance: Optional[Union[float, str]] = None,
    backlash: Optional[Union[float, str]] = None,
    line_load: Optional[Union[float, str]] = None,
    youngs_modulus: Optional[float] = None,
    poisson_ratio: Optional[float] = None,
) -> dict[str, Any]:
    """The data of a gear pair, equal to ``gearsph pair ... --json``; with ``line_load`` (N/m, or ``"200N/mm"``)
    its ISO 6336 numbers under ``iso``."""
    options = dict(locals())
    options["teeth"] = tuple(teeth)
    options["profile_shift"] = tuple(profile_shift) if profile_shift is not None else None
    args = _flags(**options)
    return json.loads(_native.pair(args))


def mesh(
    case: Union[Case, PathLike],
    line_load: Optional[Union[float, str]] = None,
    torque: Optional[float] = None,
    positions: Optional[int] = None,
    out: Optional[PathLike] = None,
    force: bool = False,
    threads: Optional[int] = None,
    max_iterations: Optional[int] = None,
    full_tangent: bool = False,
) -> MeshResult:
    """The loaded mesh analysis of ``gearsph mesh``: ``line_load`` (N/m, or ``"200N/mm"``) or the pinion
    ``torque`` (N m), over ``positions`` roll positions (default 24). Returns the table of mesh.csv and the
    summary (``table, summary = gearsph.mesh(...)``)."""
    case = _case(case)
    out = os.fspath(out) if out is not None else os.path.join("out", f"{case.name}-mesh")
    args = _flags(
        line_load=line_load,
        torque=torque,
        positions=positions,
        force=force,
        max_iterations=max_iterations,
        full_tangent=full_tangent,
    )
    out_dir, summary = _native.mesh(*case._parts(), args, out, threads)
    return MeshResult(out_dir, json.loads(summary))


def reproduce(
    out: PathLike = "out/paper",
    scheme: str = "both",
    fine: bool = False,
    three_d: bool = False,
    field_scale: Optional[str] = None,
    set: Iterable[str] = (),
    force: bool = False,
    threads: Optional[int] = None,
) -> str:
    """The paper's study (``gearsph reproduce``): runs, figures and report.md under ``out``; returns the path of
    report.md. ``set`` holds ``KEY=VALUE`` overrides for every run's case."""
    args = _flags(out=os.fspath(out), scheme=scheme, fine=fine, field_scale=field_scale, force=force)
    if three_d:
        args.append("--3d")
    for s in set:
        args += ["--set", s]
    return os.fspath(_native.reproduce(args, threads))
