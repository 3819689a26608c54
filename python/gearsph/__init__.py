"""gearsph: SPH simulation of gear meshing impact, from Python.

The same Rust code as the ``gearsph`` command line, with results as numpy arrays and pandas DataFrames::

    import gearsph
    case = gearsph.Case.embedded("paper-240rpm").set("solver.end_time", 5e-6)
    result = gearsph.run(case, out="out/p240")
    result.history["contact_force_n"].max()

Errors: :class:`CaseError` (a ``ValueError``) for input the command line refuses with exit code 2, naming the key;
:class:`SimulationError` (a ``RuntimeError``) for a run that fails (exit code 3). A Ctrl-C stops a run at a step
boundary, writes its outputs and checkpoint, and raises ``KeyboardInterrupt``; :func:`resume` continues it.
"""

from ._native import CaseError, SimulationError, __version__
from ._case import Case, embedded_cases
from ._results import MeshResult, Result
from ._api import gear, mesh, pair, reproduce, resume, run

__all__ = [
    "Case",
    "CaseError",
    "MeshResult",
    "Result",
    "SimulationError",
    "__version__",
    "embedded_cases",
    "gear",
    "mesh",
    "pair",
    "reproduce",
    "resume",
    "run",
]
