"""Vectorised projection adaptation for many parameter blocks (seed 002 eq. 13-14, 21; Remark 4.2).

Seed 002 adapts 13 parameters per link and 4 per joint (Remark 4.2:
``13 × 6 + 4 × 6 = 102``) plus the object's 13 (eq. 13) and its environment
parameters (eq. 14), each element by its own projection function ``P``
(seed 001 eq. 8).  :class:`vdc.adaptation.ProjectionAdapter` does one
element at a time in Python; this module keeps the same law for numpy
blocks: a :class:`ParameterBlock` per subsystem (nominal, bounds, gains, one
name per element), a :class:`BlockAdapter` that steps them all with
:func:`projection_step_array` (the explicit Euler step of eq. 8 clipped into
``[lower, upper]``, elementwise identical to :func:`vdc.adaptation.projection_step`)
and the bookkeeping a run reports (how many estimates are outside their
bounds, by name).

:func:`inertial_bounds` and :func:`joint_bounds` give the bounds that seed 002
left to the experimenter ("chosen manually", Remark 4.2): a relative band
about the prior plus an absolute floor, so a zero prior (an off-diagonal
product of inertia, the joint bias ``d``) still has room.

No MuJoCo import; numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["BlockAdapter", "ParameterBlock", "inertial_bounds", "joint_bounds", "projection_step_array"]


def projection_step_array(p: NDArray[np.float64], s: NDArray[np.float64], k: NDArray[np.float64],
                          lower: NDArray[np.float64], upper: NDArray[np.float64], dt_s: float) -> NDArray[np.float64]:
    """Elementwise seed 001 eq. 8: ``clip(p + T k s κ, lower, upper)``, κ = 0 where the bound is active.

    A NaN drive holds its element (a bad sample must not poison an estimate).
    """
    frozen = ((p <= lower) & (s <= 0.0)) | ((p >= upper) & (s >= 0.0)) | np.isnan(s)
    step = np.where(frozen, 0.0, dt_s * (k * np.nan_to_num(s)))
    return np.minimum(np.maximum(p + step, lower), upper)


@dataclass(frozen=True)
class ParameterBlock:
    """The adapted parameters of one subsystem.

    Attributes
    ----------
    name : str
        The subsystem (``"link3"``), unique in a :class:`BlockAdapter`.
    element_names : tuple of str
        One name per element (e.g. the 13 of :func:`vdc.subsystems.rigid_body.theta_from_inertia`).
    nominal, lower, upper, gain : tuple of float
        Prior, bounds (``lower ≤ nominal ≤ upper``) and update gains (> 0) of eq. 8, per element.
    """

    name: str
    element_names: tuple
    nominal: tuple
    lower: tuple
    upper: tuple
    gain: tuple

    def __post_init__(self) -> None:
        n = len(self.element_names)
        arrays = {}
        for attr in ("nominal", "lower", "upper", "gain"):
            a = np.asarray(getattr(self, attr), dtype=float).ravel()
            if a.shape != (n,):
                raise ValueError(f"{self.name}: {attr} must have {n} entries, got {a.shape[0]}")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{self.name}: {attr} must be finite, got {a.tolist()!r}")
            arrays[attr] = a
            object.__setattr__(self, attr, tuple(a.tolist()))
        bad = np.flatnonzero(~((arrays["lower"] <= arrays["nominal"]) & (arrays["nominal"] <= arrays["upper"])))
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"{self.name}.{self.element_names[i]}: bounds must satisfy lower <= nominal <= upper, "
                             f"got {arrays['lower'][i]!r} <= {arrays['nominal'][i]!r} <= {arrays['upper'][i]!r}")
        bad = np.flatnonzero(~(arrays["gain"] > 0.0))
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"{self.name}.{self.element_names[i]}: gain must be > 0, got {arrays['gain'][i]!r}")


def inertial_bounds(theta: ArrayLike, relative: float, floor: ArrayLike) -> tuple[NDArray, NDArray]:
    """``θ ∓ (relative |θ| + floor)`` elementwise (bounds of eq. 13 for a 13-vector prior).

    Parameters
    ----------
    theta : array_like, shape (n,)
        The prior θ (units of :func:`vdc.subsystems.rigid_body.theta_from_inertia`).
    relative : float
        Relative half-width (≥ 0).
    floor : array_like, shape (n,) or scalar
        Absolute half-width added (≥ 0, units of θ).
    """
    t = np.asarray(theta, dtype=float)
    if not (math.isfinite(relative) and relative >= 0.0):
        raise ValueError(f"relative must be a finite number >= 0, got {relative!r}")
    f = np.broadcast_to(np.asarray(floor, dtype=float), t.shape)
    if np.any(~np.isfinite(f)) or np.any(f < 0.0):
        raise ValueError(f"floor must be finite and >= 0, got {np.asarray(floor).tolist()!r}")
    half = relative * np.abs(t) + f
    return t - half, t + half


def joint_bounds(theta_j: ArrayLike, relative: float, bias_n_m: float) -> tuple[NDArray, NDArray]:
    """Bounds of eq. 21 for ``θᴶ = [I*, k_c, k_v, d]``: ``[I*, k_c, k_v]`` within ``(1 ∓ relative)`` (≥ 0),
    ``d`` within ``± bias_n_m`` (N m)."""
    t = np.asarray(theta_j, dtype=float)
    if t.shape != (4,):
        raise ValueError(f"theta_j must have shape (4,), got {t.shape}")
    if not (math.isfinite(relative) and 0.0 <= relative <= 1.0):
        raise ValueError(f"relative must be in [0, 1], got {relative!r}")
    if not (math.isfinite(bias_n_m) and bias_n_m >= 0.0):
        raise ValueError(f"bias_n_m must be a finite number >= 0, got {bias_n_m!r}")
    lo = np.concatenate([t[:3] * (1.0 - relative), [t[3] - bias_n_m]])
    hi = np.concatenate([t[:3] * (1.0 + relative), [t[3] + bias_n_m]])
    return lo, hi


class BlockAdapter:
    """All adapted blocks of a controller, stepped together by eq. 8.

    Parameters
    ----------
    blocks : sequence of ParameterBlock
    sample_time_s : float, keyword-only
        Update period T (s).
    enabled : bool, keyword-only
        False: the estimates stay at their priors (the fixed controller).
    """

    def __init__(self, blocks, *, sample_time_s: float, enabled: bool = True) -> None:
        blocks = tuple(blocks)
        if not blocks:
            raise ValueError("blocks must not be empty")
        names = [b.name for b in blocks]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate block names: {sorted({n for n in names if names.count(n) > 1})}")
        dt = float(sample_time_s)
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
        self.blocks = blocks
        self.sample_time_s = dt
        self.enabled = bool(enabled)
        sizes = [len(b.element_names) for b in blocks]
        ends = np.cumsum(sizes)
        self._slices = {b.name: slice(int(e - n), int(e)) for b, n, e in zip(blocks, sizes, ends)}
        self.names = tuple(f"{b.name}.{e}" for b in blocks for e in b.element_names)
        self._nominal = np.concatenate([b.nominal for b in blocks])
        self._lo = np.concatenate([b.lower for b in blocks])
        self._hi = np.concatenate([b.upper for b in blocks])
        self._k = np.concatenate([b.gain for b in blocks])
        self._p = self._nominal.copy()
        self._s = np.zeros_like(self._p)

    def __len__(self) -> int:
        return self._p.shape[0]

    def reset(self) -> None:
        """Back to the priors."""
        self._p = self._nominal.copy()
        self._s[:] = 0.0

    @property
    def values(self) -> NDArray[np.float64]:
        """All estimates (a copy), in the order of :attr:`names`."""
        return self._p.copy()

    @property
    def lower(self) -> NDArray[np.float64]:
        return self._lo.copy()

    @property
    def upper(self) -> NDArray[np.float64]:
        return self._hi.copy()

    def block(self, name: str) -> NDArray[np.float64]:
        """The present estimates of block ``name`` (a view: read only)."""
        try:
            return self._p[self._slices[name]]
        except KeyError:
            raise KeyError(f"unknown block {name!r}; known: {', '.join(self._slices)}") from None

    def set_drive(self, name: str, s: ArrayLike) -> None:
        """The drive ``s`` of block ``name`` for the next :meth:`update` (e.g. ``Yᵀ (V_r − V)``)."""
        self._s[self._slices[name]] = s

    def update(self) -> None:
        """One sample of eq. 8 for every element, from the drives set since the last update."""
        if self.enabled:
            self._p = projection_step_array(self._p, self._s, self._k, self._lo, self._hi, self.sample_time_s)
        self._s[:] = 0.0

    def outside_bounds(self) -> int:
        """How many estimates lie outside their bounds (0 while the projection works)."""
        return int(np.count_nonzero((self._p < self._lo) | (self._p > self._hi)))

    def at_bounds(self) -> int:
        """How many estimates sit on a bound (the projection active)."""
        return int(np.count_nonzero((self._p <= self._lo) | (self._p >= self._hi)))
