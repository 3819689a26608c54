"""Progress of a run: a tqdm bar where tqdm is installed (``tqdm.auto``: terminals and notebooks), a plain one
on stderr otherwise, or the caller's own callable."""

from __future__ import annotations

import sys
from typing import Callable, Optional, Union

#: ``callback(time_s, end_time_s, steps, particle_steps_per_second)``
ProgressCallback = Callable[[float, float, int, float], None]
Progress = Union[bool, ProgressCallback]


class _Bar:
    """A bar over the simulated time in thousandths of the end time."""

    def __init__(self) -> None:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            tqdm = None
        self._tqdm = tqdm(total=1000, unit="", bar_format="{l_bar}{bar}| {postfix}") if tqdm else None
        self._shown = -1

    def __call__(self, time: float, end: float, steps: int, rate: float) -> None:
        done = min(1000, int(time / end * 1000)) if end > 0 else 1000
        message = f"t = {time * 1e6:.2f} us, {rate:.2e} particle-steps/s"
        if self._tqdm is not None:
            self._tqdm.update(done - self._tqdm.n)
            self._tqdm.set_postfix_str(message, refresh=False)
        elif done // 10 != self._shown:
            self._shown = done // 10
            filled = done * 30 // 1000
            sys.stderr.write(f"\r[{'#' * filled}{'-' * (30 - filled)}] {done // 10:3d}% {message}")
            sys.stderr.flush()

    def close(self) -> None:
        if self._tqdm is not None:
            self._tqdm.close()
        elif self._shown >= 0:
            sys.stderr.write("\n")


class watching:
    """The native callback for ``progress`` (True: a bar, False: none, a callable: that), closed after use."""

    def __init__(self, progress: Progress):
        self._bar = _Bar() if progress is True else None
        self.callback: Optional[ProgressCallback] = self._bar or (progress if callable(progress) else None)

    def __enter__(self) -> Optional[ProgressCallback]:
        return self.callback

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.close()
