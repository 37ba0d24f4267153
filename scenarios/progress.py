"""Progress bars on stderr (:mod:`tqdm`), quiet when stderr is not a terminal.

:func:`bar` is a counting bar (a sweep's variants, a tune's generations);
:class:`FractionBar` the callback a run's loop reports its fraction done
to (:func:`scenarios.runner.run`'s ``progress``).  Both draw nothing when
``enabled`` is false or stderr is not a TTY (a log file, CI, a pipe); tqdm
is imported only for a bar that is drawn.
"""

from __future__ import annotations

import sys


def shown(enabled: bool = True) -> bool:
    """Whether a bar would be drawn: ``enabled`` and stderr a terminal."""
    return bool(enabled) and sys.stderr.isatty()


class _Quiet:
    """A bar that draws nothing (the part of tqdm's interface used here)."""

    n = 0

    def update(self, n: int = 1) -> None:
        self.n += n

    def set_postfix_str(self, text: str, refresh: bool = True) -> None:
        pass

    def close(self) -> None:
        pass


def bar(total: int, desc: str, *, unit: str = "it", enabled: bool = True):
    """A tqdm bar of ``total`` steps on stderr, or a quiet stand-in (see the module docstring)."""
    if not shown(enabled):
        return _Quiet()
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True, leave=True)


class FractionBar:
    """``bar(fraction)`` for ``fraction`` in [0, 1] (a run's loop), drawn in per-mille steps by tqdm.

    Parameters
    ----------
    label : str
        The bar's description (the scenario's name).
    enabled : bool
        False, or stderr not a terminal: nothing is drawn.
    """

    STEPS = 1000

    def __init__(self, label: str, enabled: bool = True) -> None:
        self._bar = bar(self.STEPS, label, unit="‰", enabled=enabled)
        self._done = 0
        self.open = not isinstance(self._bar, _Quiet)

    def __call__(self, fraction: float) -> None:
        k = min(self.STEPS, max(0, int(self.STEPS * float(fraction))))
        if k > self._done:
            self._bar.update(k - self._done)
            self._done = k
        if fraction >= 1.0:
            self.end_line()

    def end_line(self) -> None:
        """Close the bar (its line ends); idempotent."""
        if self.open:
            self._bar.close()
            self.open = False
