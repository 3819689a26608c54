"""Cases: an embedded case, a case file or a dictionary, with ``--set`` overrides."""

from __future__ import annotations

import json
import os
from typing import Any, Mapping

from . import _native


def embedded_cases() -> dict[str, str]:
    """The embedded cases, name to description (``gearsph cases``)."""
    return dict(_native.embedded_names())


class Case:
    """A case: its TOML text, where it came from, and the overrides applied to it (``--set KEY=VALUE``).

    A case is immutable: :meth:`set` returns a new case. Every case is validated when made, so a bad key or
    value raises :class:`gearsph.CaseError` at once, naming it.
    """

    __slots__ = ("_text", "_origin", "_stem", "_overrides")

    def __init__(self, text: str, origin: str = "case", stem: str = "case", overrides: tuple[str, ...] = ()):
        self._text = text
        self._origin = origin
        self._stem = stem
        self._overrides = tuple(overrides)
        _native.validate(self._text, self._origin, list(self._overrides))

    @classmethod
    def embedded(cls, name: str) -> "Case":
        """The embedded case ``name`` (see :func:`gearsph.embedded_cases`)."""
        return cls(*_native.embedded_source(name))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> "Case":
        """The case file at ``path``, or the embedded case of that name, as ``gearsph run PATH`` finds it."""
        return cls(*_native.case_source(os.fspath(path)))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], name: str = "dict") -> "Case":
        """A case from a dictionary of tables and keys, as the TOML case file would hold them."""
        return cls(_native.toml_document(json.dumps(d)), f"case {name}", name)

    def set(self, key: str, value: Any = None) -> "Case":
        """A new case with ``key`` set to ``value`` (a Python number, string, bool, list or dict), or, with
        ``value`` omitted, ``key`` being a whole ``KEY=VALUE`` text as ``--set`` takes it (the value in TOML)."""
        if value is None:
            if "=" not in key:
                raise _case_error(f"--set {key}: expected KEY=VALUE (the value in TOML)")
            text = key
        else:
            text = f"{key}={_native.toml_value(json.dumps(value))}"
        return Case(self._text, self._origin, self._stem, self._overrides + (text,))

    @property
    def overrides(self) -> tuple[str, ...]:
        """The ``--set`` texts applied, in order."""
        return self._overrides

    @property
    def origin(self) -> str:
        """Where the case came from: its path, or ``embedded case NAME``."""
        return self._origin

    @property
    def name(self) -> str:
        """The file stem or the embedded name, which names the default output directory."""
        return self._stem

    def check(self) -> dict[str, Any]:
        """The model and the run's cost without running it (``gearsph check --json``): particles per body, hubs,
        gear-pair data, probes, particles, dt, steps, particle-steps and warnings."""
        return json.loads(_native.check(self._text, self._origin, list(self._overrides)))

    def to_toml(self) -> str:
        """The case as TOML with every default filled in (what a run writes to ``case.toml``)."""
        return _native.resolved_toml(self._text, self._origin, list(self._overrides))

    def default_out(self) -> str:
        """The output directory ``gearsph run`` would choose: ``output.dir``, or ``out/<name>``."""
        return os.fspath(_native.output_dir(self._text, self._origin, list(self._overrides), self._stem))

    def _parts(self) -> tuple[str, str, list[str]]:
        return self._text, self._origin, list(self._overrides)

    def __repr__(self) -> str:
        sets = "".join(f".set({o!r})" for o in self._overrides)
        return f"Case({self._origin!r}){sets}"


def _case_error(message: str) -> Exception:
    """A :class:`gearsph.CaseError` with ``message`` and no case key."""
    err = _native.CaseError(message)
    err.keys = []
    return err
