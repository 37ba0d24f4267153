"""Open-loop command schedules (a :class:`scenarios.protocols.Controller`)."""

from __future__ import annotations

from collections.abc import Sequence

from systems.boom.params.constants import SAMPLE_TIME_S


class CommandSchedule:
    """Piecewise-constant command vector: each ``(start_s, values)`` holds until the next start.

    Parameters
    ----------
    schedule : sequence of (float, sequence of float)
        Start times (s) and command vectors (the actuators' units, e.g. V).
    names : sequence of str
        One name per command entry; the record carries ``<name>_cmd``.
    sample_time_s : float, keyword-only
        Control period (s).
    """

    def __init__(self, schedule: Sequence[tuple[float, Sequence[float]]], names: Sequence[str], *,
                 sample_time_s: float = SAMPLE_TIME_S) -> None:
        self.names = tuple(names)
        self.schedule = sorted((float(t), tuple(float(v) for v in values)) for t, values in schedule)
        for t, values in self.schedule:
            if len(values) != len(self.names):
                raise ValueError(f"schedule entry at t={t} s has {len(values)} values for commands {self.names}")
        self.sample_time_s = float(sample_time_s)
        self._zero = tuple(0.0 for _ in self.names)
        self._u = self._zero
        self._keys = tuple(f"{n}_cmd" for n in self.names)

    def reset(self, meas) -> None:
        self._u = self._zero

    def step(self, t_s: float, meas) -> tuple[float, ...]:
        u = self._zero
        for start, values in self.schedule:
            if t_s + 1e-12 >= start:
                u = values
        self._u = u
        return u

    @property
    def record(self) -> dict[str, float]:
        return dict(zip(self._keys, self._u))
