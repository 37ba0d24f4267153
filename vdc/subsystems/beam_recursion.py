"""Backward spatial recursion of the flexible link's required shape (thesis Sec. 5.2.3, eq. 5.13-5.21).

:func:`recursion_solve` is one sample of the algorithm, a plain function
(numba-compilable, :mod:`vdc.jit`) over a vector of
constants ``rp`` (:data:`REC_P_SLOTS`: N, Δx (m), 1/ΔT (1/s), EI (N m²),
ρ (kg/m), k_v, section rates by eq. 6.2 (0/1), 1/(35 ΔT) (1/s)) and a state
vector ``rs`` (:func:`rec_offsets`: primed (0/1), ``y_r'(0)`` of the last
sample, the sections' last ``y_r`` and ``ẏ_r`` (N + 1 each), their eq. 6.2
filters (:data:`vdc.filters.DERIVATIVE_SLOTS` slots each: N + 1 for ``y_r``,
N + 1 for ``ẏ_r``, one for ``y_r'(0)``) and, for inspection only, the shape
of the last sample: ``y_r``, its three x-derivatives, ``ẏ_r``, ``ÿ_r``
(N + 1 each)).  :class:`BeamRecursion` is that function on vectors of its
own; the flexible link (:mod:`systems.boom.controllers.vdc.flexible_link`)
keeps them inside its own.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

from vdc.filters import DERIVATIVE_SLOTS, derivative_unprime, derivative_update

__all__ = ["REC_P_SLOTS", "BeamRecursion", "RecursionResult", "rec_offsets", "rec_reset", "recursion_solve"]

#: Length of the constants vector ``rp`` (module docstring).
REC_P_SLOTS = 8
R_N, R_DX, R_INV_DT, R_EI, R_RHO, R_K_V, R_DERIV, R_INV = range(REC_P_SLOTS)
#: ``rs`` slots of the primed flag and of ``y_r'(0)`` of the last sample.
S_PRIMED, S_DY0_PREV = 0, 1


def rec_offsets(n):
    """Offsets in ``rs`` of the last ``y_r``, the last ``ẏ_r``, the filters of ``y_r``, of ``ẏ_r`` and of
    ``y_r'(0)``, of the shape (``y_r`` first, the next quantity every N + 1 slots), and the length of
    ``rs``, for N = ``n`` sections."""
    n1 = n + 1
    o_yp = 2
    o_vp = o_yp + n1
    o_fy = o_vp + n1
    o_fv = o_fy + DERIVATIVE_SLOTS * n1
    o_fdy0 = o_fv + DERIVATIVE_SLOTS * n1
    o_y = o_fdy0 + DERIVATIVE_SLOTS
    return o_yp, o_vp, o_fy, o_fv, o_fdy0, o_y, o_y + 6 * n1


def rec_reset(rp, rs):
    """Forget the time history (the next sample primes it); the shape of the last sample is kept."""
    n = int(rp[R_N])
    o_yp, o_vp, o_fy, o_fv, o_fdy0, _, _ = rec_offsets(n)
    rs[S_PRIMED] = 0.0
    rs[S_DY0_PREV] = 0.0
    for j in range(n + 1):
        rs[o_yp + j] = 0.0
        rs[o_vp + j] = 0.0
        derivative_unprime(rs, o_fy + DERIVATIVE_SLOTS * j)
        derivative_unprime(rs, o_fv + DERIVATIVE_SLOTS * j)
    derivative_unprime(rs, o_fdy0)


def recursion_solve(rp, rs, y_l, dy_l, d2y_l, d3y_l, ydot_l, yddot_l, load_accel, ydot_actual):
    """One sample of Sec. 5.2.3 from the tip values (steps 1-4); advances ``rs``.

    Parameters
    ----------
    rp, rs : float64 arrays
        Constants and state (module docstring).
    y_l, dy_l, d2y_l, d3y_l : float
        ``y_r(l), y_r'(l), y_r''(l) = -m_Tr/EI, y_r'''(l) = f_Tr/EI`` (5.11-5.12).
    ydot_l, yddot_l : float
        ``ẏ_r(l, k)``, ``ÿ_r(l, k)`` (m/s, m/s²).
    load_accel : float
        Uniform transverse acceleration of the distributed load (``g cos θ``
        for the beam weight; 0 for the printed eq. 5.8), m/s².
    ydot_actual : float64 array
        ``ẏ(x(j))``, j = 0..N (m/s), for the k_v term; read only if
        ``k_v > 0`` (then it needs N + 1 entries).

    Returns
    -------
    tuple of 9 floats
        The fields of :class:`RecursionResult`.
    """
    n = int(rp[R_N])
    dx = rp[R_DX]
    inv_dt = rp[R_INV_DT]
    ei = rp[R_EI]
    inv_ei = 1.0 / ei
    rho = rp[R_RHO]
    k_v = rp[R_K_V]
    rinv = rp[R_INV]
    if k_v > 0.0 and ydot_actual.shape[0] < n + 1:
        raise ValueError("k_v > 0 needs the section velocities ydot_actual")
    deriv = rp[R_DERIV] != 0.0
    primed = rs[S_PRIMED] != 0.0
    n1 = n + 1
    o_yp, o_vp, o_fy, o_fv, o_fdy0, o_y, _ = rec_offsets(n)
    o_dy = o_y + n1
    o_d2y = o_dy + n1
    o_d3y = o_d2y + n1
    o_yd = o_d3y + n1
    o_ydd = o_yd + n1
    rs[o_y + n] = y_l
    rs[o_dy + n] = dy_l
    rs[o_d2y + n] = d2y_l
    rs[o_d3y + n] = d3y_l
    rs[o_yd + n] = ydot_l
    rs[o_ydd + n] = yddot_l
    a = y_l
    b = dy_l
    c = d2y_l
    d = d3y_l
    v = ydot_l
    acc = yddot_l
    for j in range(n, 0, -1):
        if k_v > 0.0:
            y4 = -(rho * (acc + load_accel) + k_v * (v - ydot_actual[j])) * inv_ei  # 5.15
        else:
            y4 = -rho * (acc + load_accel) * inv_ei  # 5.15, k_v = 0
        a, b, c, d = a - dx * b, b - dx * c, c - dx * d, d - dx * y4  # 5.19, 5.18, 5.17, 5.16
        i = j - 1
        if deriv:  # eq. 6.2 in place of 5.20-5.21
            v = derivative_update(rs, o_fy + DERIVATIVE_SLOTS * i, rinv, a)
            acc = derivative_update(rs, o_fv + DERIVATIVE_SLOTS * i, rinv, v)
        elif primed:
            v_new = (a - rs[o_yp + i]) * inv_dt  # 5.20
            acc = (v_new - rs[o_vp + i]) * inv_dt  # 5.21
            v = v_new
        else:
            v = 0.0
            acc = 0.0
        rs[o_yp + i] = a
        rs[o_vp + i] = v
        rs[o_y + i] = a
        rs[o_dy + i] = b
        rs[o_d2y + i] = c
        rs[o_d3y + i] = d
        rs[o_yd + i] = v
        rs[o_ydd + i] = acc
    if deriv:
        dy0dot = derivative_update(rs, o_fdy0, rinv, b)
    else:
        dy0dot = (b - rs[S_DY0_PREV]) * inv_dt if primed else 0.0
    rs[S_DY0_PREV] = b
    rs[S_PRIMED] = 1.0
    return ei * d, -ei * c, a, b, c, d, v, dy0dot, acc  # 5.9-5.10


class RecursionResult(NamedTuple):
    """Root values of one backward recursion (eq. 5.9-5.10, 5.20).

    Attributes
    ----------
    f_br, m_br : float
        ``EI y_r'''(0)`` (N) and ``-EI y_r''(0)`` (N m).
    y0, dy0, d2y0, d3y0 : float
        ``y_r(0), y_r'(0), y_r''(0), y_r'''(0)`` (m, rad, 1/m, 1/m²).
    ydot0 : float
        ``ẏ_r(0, k)`` by eq. 5.20 (m/s).
    dydot0 : float
        ``ẏ'_r(0, k)``, the same backward difference of ``y_r'(0)`` (rad/s).
    yddot0 : float
        ``ÿ_r(0, k)`` by eq. 5.21 (m/s²).
    """

    f_br: float
    m_br: float
    y0: float
    dy0: float
    d2y0: float
    d3y0: float
    ydot0: float
    dydot0: float
    yddot0: float


class BeamRecursion:
    """The algorithm of Sec. 5.2.3 (steps 1-4, eq. 5.13-5.21) with its time history.

    The span is cut into N sections, ``x(j) = j Δx``, ``Δx = l/N``,
    ``j = 0..N``.  At every sample k, from the tip values
    ``(y_r, y_r', y_r'', y_r''')(x(N), k)``, ``ẏ_r(x(N), k)`` and
    ``ÿ_r(x(N), k)``, for j = N..1:

    * step 1 (5.15): ``y_r''''(x(j)) = -[ρ (ÿ_r(x(j)) + w) + k_v (ẏ_r(x(j)) - ẏ(x(j)))] / EI``
      (``w`` = transverse gravity, 0 for the printed 5.8);
    * step 2 (5.16-5.19): explicit backward Euler of the four derivatives,
      ``y_r^{(n)}(x(j-1)) = y_r^{(n)}(x(j)) - Δx y_r^{(n+1)}(x(j))``;
    * step 3 (5.20-5.21): ``ẏ_r(x(j-1), k) = [y_r(x(j-1), k) - y_r(x(j-1), k-1)]/ΔT``
      and ``ÿ_r(x(j-1), k) = [ẏ_r(x(j-1), k) - ẏ_r(x(j-1), k-1)]/ΔT``
      (the per-section history is kept here);
    * step 4: repeat to x(0); ``f_Br = EI y_r'''(0)``, ``m_Br = -EI y_r''(0)`` (5.9-5.10).

    The first call after :meth:`reset` has no history: it takes the previous
    positions equal to the current ones (zero section velocities and
    accelerations).  ``section_rates="derivative"`` replaces the backward
    differences of step 3 by the eq. 6.2 estimator (each section's ``y_r``
    and ``ẏ_r`` streams through its own estimator; 2.5 samples of delay),
    which divides the noise gain from f_Tr to f_Br by ~30 (see
    :class:`systems.boom.controllers.vdc.gains.SignalConditioning`).  ``ẏ'_r(0)`` (needed by 5.28) is the same backward
    difference of ``y_r'(0)``.

    Parameters
    ----------
    length_m, ei_n_m2, rho_kg_m : float
        l, EI, ρ (mass per length) of the flexible span.
    n_sections : int
        N > 0.
    sample_time_s : float
        ΔT (s).
    k_v : float
        Velocity gain of eq. 5.8 (>= 0; 0 in the thesis).
    section_rates : {"backward", "derivative"}
        Step 3 as printed (5.20-5.21) or with eq. 6.2.
    """

    __slots__ = ("n", "length", "dx", "dt", "inv_dt", "ei", "rho", "k_v", "section_rates", "rp", "rs")

    def __init__(
        self,
        length_m: float,
        ei_n_m2: float,
        rho_kg_m: float,
        n_sections: int,
        sample_time_s: float,
        *,
        k_v: float = 0.0,
        section_rates: str = "backward",
    ) -> None:
        if section_rates not in ("backward", "derivative"):
            raise ValueError(f"section_rates must be 'backward' or 'derivative', got {section_rates!r}")
        for name, v in (("length_m", length_m), ("ei_n_m2", ei_n_m2), ("sample_time_s", sample_time_s)):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if not (math.isfinite(rho_kg_m) and rho_kg_m >= 0.0) or not (math.isfinite(k_v) and k_v >= 0.0):
            raise ValueError("rho_kg_m and k_v must be finite and >= 0")
        if isinstance(n_sections, bool) or not isinstance(n_sections, int) or n_sections < 1:
            raise ValueError(f"n_sections must be an integer >= 1, got {n_sections!r}")
        self.n = n_sections
        self.length = float(length_m)
        self.dx = self.length / n_sections
        self.dt = float(sample_time_s)
        self.inv_dt = 1.0 / self.dt
        self.ei = float(ei_n_m2)
        self.rho = float(rho_kg_m)
        self.k_v = float(k_v)
        self.section_rates = section_rates
        #: The constants and the state of :func:`recursion_solve` (module docstring).
        self.rp = np.array([float(n_sections), self.dx, self.inv_dt, self.ei, self.rho, self.k_v,
                            1.0 if section_rates == "derivative" else 0.0, 1.0 / (35.0 * self.dt)])
        self.rs = np.zeros(rec_offsets(n_sections)[-1])
        self.reset()

    def _shape(self, k: int) -> list[float]:
        n1 = self.n + 1
        o = rec_offsets(self.n)[5] + k * n1
        return self.rs[o:o + n1].tolist()

    y = property(lambda self: self._shape(0), doc="``y_r(x(j))`` of the last sample, j = 0..N (m).")
    dy = property(lambda self: self._shape(1), doc="``y_r'(x(j))`` of the last sample (rad).")
    d2y = property(lambda self: self._shape(2), doc="``y_r''(x(j))`` of the last sample (1/m).")
    d3y = property(lambda self: self._shape(3), doc="``y_r'''(x(j))`` of the last sample (1/m²).")
    ydot = property(lambda self: self._shape(4), doc="``ẏ_r(x(j))`` of the last sample (m/s).")
    yddot = property(lambda self: self._shape(5), doc="``ÿ_r(x(j))`` of the last sample (m/s²).")

    def reset(self) -> None:
        """Forget the time history (the next call primes it)."""
        rec_reset(self.rp, self.rs)

    def solve(
        self,
        y_l: float,
        dy_l: float,
        d2y_l: float,
        d3y_l: float,
        ydot_l: float,
        yddot_l: float,
        *,
        load_accel: float = 0.0,
        ydot_actual: Sequence[float] | None = None,
    ) -> RecursionResult:
        """One sample of the recursion (:func:`recursion_solve`); returns the root values.

        Parameters
        ----------
        y_l, dy_l, d2y_l, d3y_l : float
            ``y_r(l), y_r'(l), y_r''(l) = -m_Tr/EI, y_r'''(l) = f_Tr/EI``.
        ydot_l, yddot_l : float
            ``ẏ_r(l, k)``, ``ÿ_r(l, k)`` (m/s, m/s²).
        load_accel : float, keyword-only
            Uniform transverse acceleration of the distributed load
            (``g cos θ`` for the beam weight; 0 for the printed eq. 5.8).
        ydot_actual : sequence of N+1 floats or None, keyword-only
            ``ẏ(x(j))`` for the k_v term; required only if ``k_v > 0``.
        """
        ya = _EMPTY if ydot_actual is None else np.asarray(ydot_actual, dtype=np.float64)
        return RecursionResult(*recursion_solve(self.rp, self.rs, y_l, dy_l, d2y_l, d3y_l, ydot_l, yddot_l,
                                                load_accel, ya))


_EMPTY = np.zeros(0)
