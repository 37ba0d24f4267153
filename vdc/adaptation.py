"""Parameter adaptation with the projection function of VDC (seed 001 eq. 8-9, seed 002 eq. 13-14, 21).

The projection function ``P(s, k, a, b, t)`` of Zhu's VDC (seed 001,
Definition 1, eq. 8) is a scalar whose time derivative is

    Ṗ = k s κ,   κ = 0 if (P ≤ a and s ≤ 0) or (P ≥ b and s ≥ 0), else 1,

so an estimate never leaves ``[a, b]``.  Its property (eq. 9) is what makes a
parameter error a non-negative term ``(θ − θ̂)² / (2k)`` of an accompanying
function (seed 001 eq. 42, 131; seed 002 eq. 13-14):

    (P_c − P) (s − Ṗ / k) ≤ 0   for every constant a ≤ P_c ≤ b.

Discrete time (this module).  The controller runs at a fixed sample time T;
the update is the explicit Euler step of eq. 8 followed by a clip into
``[a, b]``: ``P⁺ = clip(P + T k s κ, a, b)``, for which the discrete form of
eq. 9 holds exactly (:func:`projection_identity` evaluates it and the tests
check it on runs; why it holds: docs/components.md (vdc/adaptation.py, "The discrete form of eq.
9")).

What a system adapts is a table of :class:`AdaptedParameter` (name, unit,
nominal value, bounds, update gain and the reason for them);
:class:`ProjectionAdapter` runs one vector of them.  The regressor and the
scalar ``s`` of every element belong to the control law (e.g. seed 001 eq.
102, 121-123: ``s_A = Y_Aᵀ (V_r − V)``, ``s_f = (ẋ_r − ẋ) Y_fᵀ``,
``s_d = (f_pr − f_p) Y_dᵀ``); this module only integrates them.

No MuJoCo import: pure Python/numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

__all__ = [
    "AdaptedParameter",
    "ProjectionAdapter",
    "projection_identity",
    "projection_rate",
    "projection_step",
]


def projection_rate(p: float, s: float, k: float, lower: float, upper: float) -> float:
    """Ṗ of the projection function, eq. 8 of seed 001 (units of p per second).

    Parameters
    ----------
    p : float
        Present value of the estimate.
    s : float
        The scalar driving it (e.g. one element of ``Yᵀ (V_r − V)``).
    k : float
        Update gain (> 0), units of p / (s · units of s).
    lower, upper : float
        Bounds a ≤ b.
    """
    if (p <= lower and s <= 0.0) or (p >= upper and s >= 0.0):
        return 0.0
    return k * s


def projection_step(p: float, s: float, k: float, lower: float, upper: float, dt_s: float) -> float:
    """One sample of eq. 8: the Euler step of :func:`projection_rate`, clipped into [lower, upper]."""
    q = p + dt_s * projection_rate(p, s, k, lower, upper)
    if q > upper:
        return upper
    if q < lower:
        return lower
    return q


def projection_identity(p_const, p_before, p_after, s, k, dt_s):
    """Left side of the discrete eq. 9, ``(P_c − P⁺)(s − (P⁺ − P)/(T k))``; ≤ 0 for bounded P_c.

    Works elementwise on floats or numpy arrays.
    """
    p_const = np.asarray(p_const, dtype=float)
    p_after = np.asarray(p_after, dtype=float)
    rate = (p_after - np.asarray(p_before, dtype=float)) / dt_s
    return (p_const - p_after) * (np.asarray(s, dtype=float) - rate / np.asarray(k, dtype=float))


@dataclass(frozen=True)
class AdaptedParameter:
    """One adapted parameter: value, bounds and update gain, with their reasons.

    Attributes
    ----------
    name : str
        Identifier (``"tip_mass_kg"``), unique within a table.
    unit : str
        Unit of the value (SI), for tables and plots.
    nominal : float
        The controller's prior value (where adaptation starts).
    lower, upper : float
        Bounds of eq. 8 (lower ≤ nominal ≤ upper).
    gain : float
        Update gain ρ > 0 of eq. 8 (unit: unit² / (s · unit of ν)); see the
        table that defines it for how it was chosen.
    reason : str
        Why these bounds and this gain (one line, shown in the docs).
    group : str
        The subsystem it belongs to (``"piston"``, ``"tip load"``, ...).
    """

    name: str
    unit: str
    nominal: float
    lower: float
    upper: float
    gain: float
    reason: str = ""
    group: str = ""

    def __post_init__(self) -> None:
        for attr in ("nominal", "lower", "upper", "gain"):
            v = getattr(self, attr)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{self.name}: {attr} must be a finite number, got {v!r}")
        if not self.lower <= self.nominal <= self.upper:
            raise ValueError(
                f"{self.name}: bounds must satisfy lower <= nominal <= upper, got "
                f"{self.lower!r} <= {self.nominal!r} <= {self.upper!r}"
            )
        if not self.gain > 0.0:
            raise ValueError(f"{self.name}: gain must be > 0, got {self.gain!r}")


class ProjectionAdapter:
    """A vector of estimates, each updated by the projection function (eq. 8).

    Parameters
    ----------
    parameters : sequence of AdaptedParameter
        The table (order = the order of ``s`` in :meth:`update`).
    sample_time_s : float, keyword-only
        Update period T (s).
    enabled : bool, keyword-only
        If False the estimates stay at their nominal values (the fixed
        controller); :meth:`update` then only records ``s``.
    """

    __slots__ = ("parameters", "names", "sample_time_s", "enabled", "_lo", "_hi", "_k", "_p", "_prev", "_s", "_index")

    def __init__(self, parameters: Sequence[AdaptedParameter], *, sample_time_s: float, enabled: bool = True) -> None:
        params = tuple(parameters)
        if not params:
            raise ValueError("parameters must not be empty")
        names = [p.name for p in params]
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"duplicate parameter names: {dup}")
        dt = float(sample_time_s)
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
        self.parameters = params
        self.names = tuple(names)
        self.sample_time_s = dt
        self.enabled = bool(enabled)
        self._lo = [p.lower for p in params]
        self._hi = [p.upper for p in params]
        self._k = [p.gain for p in params]
        self._index = {n: i for i, n in enumerate(names)}
        self._p = [p.nominal for p in params]
        self._prev = list(self._p)
        self._s = [0.0] * len(params)

    def __len__(self) -> int:
        return len(self.parameters)

    def index(self, name: str) -> int:
        """Position of ``name`` in the vector."""
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"unknown adapted parameter {name!r}; known: {', '.join(self.names)}") from None

    def reset(self, values: Iterable[float] | None = None) -> None:
        """Back to the nominal values (or ``values``, each inside its bounds)."""
        if values is None:
            p = [q.nominal for q in self.parameters]
        else:
            p = [float(v) for v in values]
            if len(p) != len(self.parameters):
                raise ValueError(f"expected {len(self.parameters)} values, got {len(p)}")
            for q, v in zip(self.parameters, p):
                if not q.lower <= v <= q.upper:
                    raise ValueError(f"{q.name}: {v!r} is outside [{q.lower!r}, {q.upper!r}]")
        self._p = p
        self._prev = list(p)
        self._s = [0.0] * len(p)

    @property
    def values(self) -> tuple[float, ...]:
        """Present estimates θ̂ (order: :attr:`names`)."""
        return tuple(self._p)

    @property
    def previous(self) -> tuple[float, ...]:
        """Estimates before the last :meth:`update`."""
        return tuple(self._prev)

    @property
    def drive(self) -> tuple[float, ...]:
        """The ``s`` of the last :meth:`update`."""
        return tuple(self._s)

    def value(self, name: str) -> float:
        return self._p[self.index(name)]

    def update(self, s: Sequence[float]) -> tuple[float, ...]:
        """One sample of eq. 8 for every element; returns the new estimates."""
        n = len(self._p)
        if len(s) != n:
            raise ValueError(f"expected {n} drive values s, got {len(s)}")
        self._prev = self._p
        self._s = [float(v) for v in s]
        if not self.enabled:
            self._p = list(self._p)
            return tuple(self._p)
        dt = self.sample_time_s
        new = []
        for p, si, k, lo, hi in zip(self._p, self._s, self._k, self._lo, self._hi):
            if si != si:  # NaN drive: hold (a bad sample must not poison an estimate)
                new.append(p)
                continue
            new.append(projection_step(p, si, k, lo, hi, dt))
        self._p = new
        return tuple(new)

    def accompanying(self, true_values: Sequence[float]) -> float:
        """Σ (θ_i − θ̂_i)² / (2 ρ_i): the parameter-error part of the accompanying function (seed 001 eq. 42, 131)."""
        t = np.asarray(true_values, dtype=float)
        p = np.asarray(self._p, dtype=float)
        return float(np.sum((t - p) ** 2 / (2.0 * np.asarray(self._k))))

    def inside_bounds(self) -> bool:
        return all(lo <= p <= hi for p, lo, hi in zip(self._p, self._lo, self._hi))
