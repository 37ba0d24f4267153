"""Flexible link of the VDC (thesis Sec. 5.2, eq. 5.1-5.31, 5.160-5.166).

Coordinates (the coherent reading used throughout)
--------------------------------------------------
``y(x, t)`` is the transverse position of the beam's neutral axis in the
pivot frame, in the plane of motion, positive in the lifting direction
(+y of {B3} = counter-clockwise), along the flexible span ``x ∈ [0, l]``
measured from the clamped section {B3} (``l`` = flexible length,
``l0`` = pivot-to-clamp distance, ``L = l0 + l`` = boom length from the
pivot, eq. 5.22).  Small rotations: the rigid part of the motion is
``(l0 + x) θ``.  Hence

* at the root (the clamp, driven cutting point {B3}):
  ``y(0, t) = l0 θ`` and ``y'(0, t) = θ`` (clamped), so ``ẏ(0) = l0 θ̇``,
  ``ẏ'(0) = θ̇`` come from the closed-chain encoder;
* at the tip (driving cutting point T): ``y(l, t) = L θ + y_t = p``, the arc
  approximation of eq. 5.22, and ``y'(l, t) = θ + φ_t``, with ``y_t``,
  ``φ_t`` the tip deflection and slope relative to the rigid line (from the
  observer, thesis App. B, Sec. 6.1).

``y''`` and ``y'''`` are unaffected by the rigid part (it is linear in x).

Boundary forces and their directions (eq. 5.4-5.7, 5.9-5.12)
-------------------------------------------------------------
From the power balance of eq. 5.159-5.161 (power in at B: ``ẏ(0) f_B +
ẏ'(0) m_B``, power out at T: ``ẏ(l) f_T + ẏ'(l) m_T``):

* ``f_B = EI y'''(0)``, ``m_B = -EI y''(0)``: the shear force (+y of {B3})
  and moment (+z) that the **closed chain exerts on the link** at {B3}
  — exactly the VDC reference direction of the cutting point {B3}/{Tcc},
  driving for the chain, driven for the link (Definition 3.1), so
  ``^B3 F = [0, f_B, m_B]`` (eq. 5.29) needs no sign change;
* ``f_T = EI y'''(l)``, ``m_T = -EI y''(l)``: the force and moment the
  **link exerts on the tip load** (its driving cutting point).

Static check: a cantilever with tip force/moment has ``y'''`` constant and
``y''`` linear, so ``f_B = f_T`` and ``m_B = m_T + f_T l``; the recursion
below reproduces that exactly for any N (a test).

Control law (what :class:`FlexibleLinkController` computes per sample)
----------------------------------------------------------------------
1. Desired tip (Sec. 5.2.4): ``y_d(l) = L θ_d + y_t,static(θ_d)`` and
   ``y'_d(l) = θ_d + φ_t,static(θ_d)``, the static gravity deflection of the
   controller's FE model (:func:`fem.static_deflection`, tabulated at
   construction, :class:`StaticDeflectionTable`).  Without it the tip
   objective would fight the boom-angle objective by the static sag
   (~0.19 m cos θ for the nominal boom).
2. Required tip rates (5.23-5.24): ``ẏ_r(l) = ẏ_d(l) + λ_f (y_d(l) - y(l))``,
   ``ẏ'_r(l) = ẏ'_d(l) + λ_m (y'_d(l) - y'(l))``.  The printed
   ``λ_f [y_r(l) - y(l)]`` is read as the desired-minus-actual error (with
   ``y_r`` the integral of ``ẏ_r`` it would be a first-order lag of the
   desired velocity whose position error is never fed back).
3. Tip forces (5.25-5.26): PI of the velocity errors with k_fv, k_fI, k_mv,
   k_mI, plus (option ``tip_load_feedforward``) the known load terms of the
   "f_T measurable" design 5.162-5.163: ``f_T ≈ m_tip (ÿ_r(l) + g cos y'(l))``
   and ``m_T ≈ I_t ÿ'_r(l)`` (the load, centred at the free end, is the
   body the link drives; "the load mass ... is incorporated into f_T and
   m_T", Sec. 5.2).  ``y'(l)`` being the absolute tip angle,
   ``ÿ'_r(l)`` is the absolute angular acceleration ``θ̈ + φ̈_t`` required.
4. Backward spatial recursion, Sec. 5.2.3 (:class:`BeamRecursion`), from
   ``y_r(l)`` (integral of ``ẏ_r(l)``, kept as state), ``y'_r(l)`` (integral
   of ``ẏ'_r(l)``), ``y''_r(l) = -m_Tr/EI`` and ``y'''_r(l) = f_Tr/EI``
   (5.11-5.12) to ``f_Br = EI y'''_r(0)``, ``m_Br = -EI y''_r(0)`` (5.9-5.10)
   and the root rates ``ẏ_r(0)``, ``ẏ'_r(0)`` (backward differences in time,
   5.20).  With option ``beam_gravity`` eq. 5.8/5.15 carry the beam's own
   transverse weight: ``ρ(ÿ_r + g cos θ) + EI y_r'''' + k_v(ẏ_r - ẏ) = 0``.
5. Root forces (5.27-5.28): ``f_B = f_Br + k_fB (ẏ_r(0) - ẏ(0))``,
   ``m_B = m_Br + k_mB (ẏ'_r(0) - ẏ'(0))`` (5.165 prints ``f_Br`` in the
   moment equation, a typo for ``m_Br``).  These are the forces the closed
   chain is to exert on the link: ``^B3 F_r^chain = [0, f_B, 0, 0, 0, m_B]``
   (5.29 left), carried to {Tcc} by the constant ``^Tcc U_B3`` (5.30-5.31)
   — that is the closed chain's required force at its driving cutting
   point.  (Using the ``f_Br, m_Br`` of 5.29 right instead would leave k_fB,
   k_mB without any effect on the cylinder.)
6. Optional root-force low-pass (``SignalConditioning.root_filter_hz``; not
   in the thesis): ``f_B, m_B`` through :class:`SecondOrderLowPass` before
   5.29.  How the loop damps the first bending mode, and why the second
   mode then needs this filter: ``ẏ'_r(0)`` of step 4 is the rate of
   ``y'_r(l) + l m_Tr/EI + (l²/2EI)(1 - 1/N) f_Tr``, and the tip-load term
   ``f_Tr ∋ m_tip λ_f (ẏ_d(l) - ẏ(l))`` makes it hold ``-κ λ_f ÿ(l)``
   (κ = 0.8 l² m_tip/(2EI)).  For the first mode ``-ÿ(l) ≈ ω₁² y_t``, so
   ``k_mB (ẏ'_r(0) - θ̇)`` turns the boom towards its deflected tip, which
   damps the mode (:data:`systems.boom.controllers.vdc.gains.TUNED_GAINS`); the same term weighs the
   second mode (17.7 Hz) by ω², ~260× more, and closes an unstable loop
   there unless it is low-passed.

Numerics of the recursion (what to expect)
------------------------------------------
* Eq. 5.16-5.19 are explicit Euler steps from the tip: exact for a tip
  force/moment (``y'''`` constant), first order in Δx otherwise.  A uniform
  load q (the beam weight) gives ``f_B = f_T + q l`` exactly but
  ``m_B = m_T + f_T l + q l² (N-1)/(2N)``: 80 % of the beam-weight moment
  for N = 5; rigid-body inertia likewise converges as 1/N (tests).
* Marching the beam equation from the tip to the root is ill-posed: a
  component of frequency ω grows like ``exp(l (ρω²/EI)^¼)`` over the span,
  and step 3 (5.20-5.21) differences, twice in time, positions that contain
  ``Δx³ f_Tr/EI``.  With N = 5 and ΔT = 2 ms, white noise on f_Tr reaches
  f_Br amplified ~90× (backward differences) or ~3× (eq. 6.2 in step 3,
  ``SignalConditioning.section_rates = "derivative"``); the 0.009° encoder
  steps, through λ_f = 180 1/s and the backward difference of ``ẏ_r(l)``,
  alone give f_B, m_B of 10⁴-10⁵ N, N m rms.  The ``"regularised"``
  conditioning set (:mod:`systems.boom.controllers.vdc.gains`) forms these derivatives with far less
  noise gain; the printed form stays available (the ``"thesis"`` default).

"Actual" forces (for the virtual power flows only)
--------------------------------------------------
f_B, f_T, m_B, m_T are not measured on the bench.  Their estimates
(:func:`shape_loads`) are the boundary loads of the cubic elastic shape
through the clamp (``y = y' = 0`` relative to the rigid line) and the
observed tip deflection and slope: ``y_e(x) = a x² + b x³`` with
``a = (3 y_t - φ_t l)/l²``, ``b = (φ_t l - 2 y_t)/l³``, so
``f_B = f_T = 6 EI b``, ``m_B = -2 EI a``, ``m_T = -EI (2a + 6 b l)``
(exact for a quasi-static tip-loaded beam).
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

from systems.boom.params.beam import BoomParams
from fem.constants import GRAVITY_M_S2
from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.params.geometry import ClosedChainGeometry
from vdc.filters import DerivativeFilter
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions

__all__ = [
    "BeamRecursion",
    "FlexibleLinkController",
    "FlexibleLinkOutput",
    "RecursionResult",
    "SecondOrderLowPass",
    "StaticDeflectionTable",
    "shape_loads",
]

G = GRAVITY_M_S2


# ---------------------------------------------------------------------------
# Static deflection of the controller's FE model
# ---------------------------------------------------------------------------
class StaticDeflectionTable:
    """Static tip deflection/slope under gravity vs boom angle, linear interpolation.

    Built once from ``fem.static_deflection(fem.assemble(fem.BeamFE.from_boom(
    boom, geometry), n_elements), θ)`` on a uniform grid of angles; clamped
    outside the grid.  (The linear FE static solution is exactly proportional
    to cos θ; the table does not rely on that.)

    With ``axial_gravity`` the axial weight ``g sin θ`` (tip load plus beam,
    compressing the lifted span) softens the beam: the table solves
    ``(K_qq − g sin θ K_G) q = F_q − G_q`` with the geometric stiffness
    ``K_G`` of :func:`systems.boom.controllers.vdc.observer.geometric_stiffness` — the same P-δ model
    the tip observer uses.  It adds 2 % (22.68°) to 4 % (50°) to the sag,
    3.7-5.2 mm at the tip.  Without it the desired tip ``y_d(l)`` (this
    table) and the measured tip ``y(l) = Lθ + ŷ_t`` (the observer, with P-δ)
    disagree by those millimetres at rest, and the tip objective of
    eq. 5.23 and its integral (5.25) pull the boom angle off its target by
    ~5.2 mm / 4.5 m ≈ 0.07° (measured on the plant: a final boom-angle error
    of -0.04° to -0.06°, growing with k_fI).

    Parameters
    ----------
    boom, geometry
        The controller's model of the boom (its tip load included).
    theta_min_rad, theta_max_rad : float
        Grid range (rad).
    step_rad : float
        Grid step (rad).
    n_elements : int
        Hermite elements of the FE model.
    axial_gravity : bool
        Include the P-δ softening by the axial weight (see above).
    """

    __slots__ = ("theta0", "step", "inv_step", "n", "y", "phi", "dy", "dphi")

    def __init__(
        self,
        boom: BoomParams,
        geometry: ClosedChainGeometry,
        *,
        theta_min_rad: float,
        theta_max_rad: float,
        step_rad: float = math.radians(0.5),
        n_elements: int = 20,
        axial_gravity: bool = False,
    ) -> None:
        import fem  # numpy/scipy only; construction time

        if not theta_max_rad > theta_min_rad or not step_rad > 0.0:
            raise ValueError("need theta_max_rad > theta_min_rad and step_rad > 0")
        model = fem.assemble(fem.BeamFE.from_boom(boom, geometry), n_elements)
        n = int(math.ceil((theta_max_rad - theta_min_rad) / step_rad)) + 1
        thetas = theta_min_rad + step_rad * np.arange(n)
        ys, ps = [], []
        if axial_gravity:
            import scipy.linalg

            from fem.loads import DEFAULT_GRAVITY_M_S2, gravity_load
            from systems.boom.controllers.vdc.observer import geometric_stiffness

            k_g = geometric_stiffness(model)
            g = DEFAULT_GRAVITY_M_S2
        for th in thetas:
            if axial_gravity:
                rhs = -gravity_load(model, float(th), gravity_m_s2=g)[1:]
                q = scipy.linalg.solve(model.k_qq - g * math.sin(float(th)) * k_g, rhs)
                ys.append(float(q[model.tip_deflection_index]))
                ps.append(float(q[model.tip_slope_index]))
                continue
            s = fem.static_deflection(model, float(th))
            ys.append(s.tip_deflection_m)
            ps.append(s.tip_slope_rad)
        self.theta0 = float(theta_min_rad)
        self.step = float(step_rad)
        self.inv_step = 1.0 / self.step
        self.n = n
        self.y = [float(v) for v in ys]
        self.phi = [float(v) for v in ps]
        self.dy = [(self.y[i + 1] - self.y[i]) * self.inv_step for i in range(n - 1)] + [0.0]
        self.dphi = [(self.phi[i + 1] - self.phi[i]) * self.inv_step for i in range(n - 1)] + [0.0]

    def lookup(self, theta: float) -> tuple[float, float, float, float]:
        """``(y_t, φ_t, dy_t/dθ, dφ_t/dθ)`` of the static deflection at θ (m, rad, m/rad, -)."""
        s = (theta - self.theta0) * self.inv_step
        if s < 0.0:
            return self.y[0], self.phi[0], 0.0, 0.0
        i = int(s)
        if i >= self.n - 1:
            return self.y[-1], self.phi[-1], 0.0, 0.0
        f = s - i
        dy, dp = self.dy[i], self.dphi[i]
        h = f * self.step
        return self.y[i] + h * dy, self.phi[i] + h * dp, dy, dp


def shape_loads(y_t: float, phi_t: float, length: float, ei: float) -> tuple[float, float, float, float]:
    """Boundary loads ``(f_B, m_B, f_T, m_T)`` of the cubic clamped shape through (y_t, φ_t).

    See the module docstring; signs as eq. 5.4-5.7 (N, N m, N, N m).
    """
    l = length
    a = (3.0 * y_t - phi_t * l) / (l * l)
    b = (phi_t * l - 2.0 * y_t) / (l * l * l)
    f = 6.0 * ei * b
    return f, -2.0 * ei * a, f, -ei * (2.0 * a + 6.0 * b * l)


# ---------------------------------------------------------------------------
# Low-pass of the root forces (SignalConditioning.root_filter_hz)
# ---------------------------------------------------------------------------
class SecondOrderLowPass:
    """Streaming 2nd-order low-pass with unit DC gain (Tustin, pre-warped corner).

    ``H(s) = ω_c² / (s² + 2ζ ω_c s + ω_c²)`` discretised by the bilinear
    transform with the corner pre-warped (``ω_c → (2/h) tan(ω_c h/2)``), so
    the discrete filter has exactly ``|H| = 1/(2ζ)`` at the corner.  Like the
    filters of :mod:`vdc.filters` it is *unprimed* after construction or
    :meth:`reset`: the first :meth:`update` sets the whole state to that
    sample (output = input, no start-up transient).  Plain floats, no numpy.

    Parameters
    ----------
    corner_hz : float
        Corner frequency f_c > 0, below the Nyquist frequency 1/(2h).
    damping_ratio : float
        ζ > 0 (1/√2: Butterworth, maximally flat).
    sample_time_s : float
        h (s).
    """

    __slots__ = ("b0", "b1", "b2", "a1", "a2", "_x1", "_x2", "_y1", "_y2", "_primed")

    def __init__(self, corner_hz: float, damping_ratio: float, sample_time_s: float) -> None:
        h = float(sample_time_s)
        fc = float(corner_hz)
        z = float(damping_ratio)
        if not (math.isfinite(h) and h > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
        if not (math.isfinite(fc) and 0.0 < fc < 0.5 / h):
            raise ValueError(f"corner_hz must be in (0, {0.5 / h:g}) Hz, got {corner_hz!r}")
        if not (math.isfinite(z) and z > 0.0):
            raise ValueError(f"damping_ratio must be a finite number > 0, got {damping_ratio!r}")
        k = 2.0 / h
        w = k * math.tan(math.pi * fc * h)  # pre-warped ω_c
        a0 = k * k + 2.0 * z * w * k + w * w
        self.b0 = w * w / a0
        self.b1 = 2.0 * self.b0
        self.b2 = self.b0
        self.a1 = (2.0 * w * w - 2.0 * k * k) / a0
        self.a2 = (k * k - 2.0 * z * w * k + w * w) / a0
        self.reset()

    def reset(self) -> None:
        """Unprime: the next :meth:`update` starts the filter at rest on its sample."""
        self._x1 = self._x2 = self._y1 = self._y2 = 0.0
        self._primed = False

    def update(self, x: float) -> float:
        """Filter one sample; returns the output."""
        if not self._primed:
            self._x1 = self._x2 = self._y1 = self._y2 = x
            self._primed = True
            return x
        y = self.b0 * x + self.b1 * self._x1 + self.b2 * self._x2 - self.a1 * self._y1 - self.a2 * self._y2
        self._x2 = self._x1
        self._x1 = x
        self._y2 = self._y1
        self._y1 = y
        return y


# ---------------------------------------------------------------------------
# Backward spatial recursion (Sec. 5.2.3)
# ---------------------------------------------------------------------------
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

    __slots__ = ("n", "length", "dx", "dt", "inv_dt", "ei", "rho", "k_v", "section_rates",
                 "_y_prev", "_v_prev", "_dy0_prev", "_primed", "_fy", "_fv", "_fdy0", "_deriv",
                 "y", "dy", "d2y", "d3y", "ydot", "yddot")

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
        self._deriv = section_rates == "derivative"
        n1 = n_sections + 1
        self._fy = [DerivativeFilter(self.dt) for _ in range(n1)]
        self._fv = [DerivativeFilter(self.dt) for _ in range(n1)]
        self._fdy0 = DerivativeFilter(self.dt)
        self.y = [0.0] * n1
        self.dy = [0.0] * n1
        self.d2y = [0.0] * n1
        self.d3y = [0.0] * n1
        self.ydot = [0.0] * n1
        self.yddot = [0.0] * n1
        self.reset()

    def reset(self) -> None:
        """Forget the time history (the next call primes it)."""
        n1 = self.n + 1
        self._y_prev = [0.0] * n1
        self._v_prev = [0.0] * n1
        self._dy0_prev = 0.0
        self._primed = False
        for f in self._fy + self._fv + [self._fdy0]:
            f.reset(None)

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
        """One sample of the recursion; returns the root values.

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
        n, dx, inv_dt = self.n, self.dx, self.inv_dt
        inv_ei = 1.0 / self.ei
        rho, k_v = self.rho, self.k_v
        if k_v > 0.0 and ydot_actual is None:
            raise ValueError("k_v > 0 needs the section velocities ydot_actual")
        y, dy, d2y, d3y, yd, ydd = self.y, self.dy, self.d2y, self.d3y, self.ydot, self.yddot
        yp, vp = self._y_prev, self._v_prev
        primed = self._primed
        deriv, fy, fv = self._deriv, self._fy, self._fv
        y[n], dy[n], d2y[n], d3y[n], yd[n], ydd[n] = y_l, dy_l, d2y_l, d3y_l, ydot_l, yddot_l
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
                v = fy[i].update(a)
                acc = fv[i].update(v)
            elif primed:
                v_new = (a - yp[i]) * inv_dt  # 5.20
                acc = (v_new - vp[i]) * inv_dt  # 5.21
                v = v_new
            else:
                v = 0.0
                acc = 0.0
            yp[i] = a
            vp[i] = v
            y[i], dy[i], d2y[i], d3y[i], yd[i], ydd[i] = a, b, c, d, v, acc
        if deriv:
            dy0dot = self._fdy0.update(b)
        else:
            dy0dot = (b - self._dy0_prev) * inv_dt if primed else 0.0
        self._dy0_prev = b
        self._primed = True
        ei = self.ei
        return tuple.__new__(RecursionResult, (ei * d, -ei * c, a, b, c, d, v, dy0dot, acc))


# ---------------------------------------------------------------------------
# The flexible-link controller
# ---------------------------------------------------------------------------
class FlexibleLinkOutput(NamedTuple):
    """Everything :meth:`FlexibleLinkController.step` computes (SI units).

    Tip (x = l): ``tip_ref`` = y_d(l) (p_d), ``tip_est`` = y(l) = Lθ + ŷ_t,
    ``slope_ref`` = y'_d(l), ``slope_est`` = y'(l); their rates
    (``*_rate_*``); ``tip_rate_req`` = ẏ_r(l) (5.23), ``slope_rate_req`` =
    ẏ'_r(l) (5.24); ``tip_accel_req`` = ÿ_r(l), ``slope_accel_req`` =
    ÿ'_r(l); ``f_tr``, ``m_tr`` (5.25-5.26, feed-forward included) and
    ``f_tff``, ``m_tff`` (the feed-forward part alone).
    Root (x = 0): ``f_br``, ``m_br`` (5.9-5.10), ``root_rate_req`` = ẏ_r(0),
    ``root_slope_rate_req`` = ẏ'_r(0), ``root_rate`` = l0 θ̇,
    ``root_slope_rate`` = θ̇, ``f_b``, ``m_b`` (5.27-5.28).
    Estimates: ``f_b_est``, ``m_b_est``, ``f_t_est``, ``m_t_est``
    (:func:`shape_loads`).  VPFs: ``p_b`` (5.160), ``p_t`` (5.161), both with
    the estimated actual forces.
    """

    tip_ref: float
    tip_est: float
    slope_ref: float
    slope_est: float
    tip_rate_ref: float
    tip_rate_est: float
    slope_rate_ref: float
    slope_rate_est: float
    tip_rate_req: float
    slope_rate_req: float
    tip_accel_req: float
    slope_accel_req: float
    f_tr: float
    m_tr: float
    f_tff: float
    m_tff: float
    f_br: float
    m_br: float
    root_rate_req: float
    root_slope_rate_req: float
    root_rate: float
    root_slope_rate: float
    f_b: float
    m_b: float
    f_b_est: float
    m_b_est: float
    f_t_est: float
    m_t_est: float
    p_b: float
    p_t: float


class FlexibleLinkController:
    """Sec. 5.2 control of the flexible link (see the module docstring for the law).

    Parameters
    ----------
    boom : params.BoomParams
        The controller's model of the boom: EI, ρ, length, tip load (which
        may differ from the plant's).
    geometry : params.ClosedChainGeometry
        Fixes the clamp offset l0 and hence the flexible length l.
    gains : VDCGains
        k_fv, k_fI, k_mv, k_mI, k_fB, k_mB, λ_f, λ_m, k_v, N.
    sample_time_s : float
        ΔT (s).
    conditioning : SignalConditioning
        ``tip_rates``, ``desired_tip_rates`` (Table 2).
    options : VDCOptions
        ``tip_load_feedforward``, ``beam_gravity``,
        static table settings.
    theta_range_rad : (float, float)
        Range of the static-deflection table.
    """

    __slots__ = (
        "boom", "gains", "conditioning", "options", "dt", "length", "l0", "boom_length", "ei", "rho",
        "m_tip", "i_tip", "table", "recursion", "_d_pd", "_d_sd", "_d_p", "_d_s", "_d_vr", "_d_wr",
        "_int_v", "_int_w", "_y_l", "_dy_l", "_vr_prev", "_wr_prev", "_primed",
        "_deriv_desired", "_deriv_tip", "_ff", "_grav", "_acc_mode", "_lp_f", "_lp_m",
        "m_tip0", "table_dm",
    )

    def __init__(
        self,
        boom: BoomParams,
        geometry: ClosedChainGeometry,
        gains: VDCGains,
        *,
        sample_time_s: float = SAMPLE_TIME_S,
        conditioning: SignalConditioning | None = None,
        options: VDCOptions | None = None,
        theta_range_rad: tuple[float, float] = (math.radians(0.0), math.radians(90.0)),
    ) -> None:
        self.boom = boom
        self.gains = gains
        self.conditioning = conditioning or SignalConditioning()
        self.options = options or VDCOptions()
        self.dt = float(sample_time_s)
        self.l0 = boom.clamp_offset_m(geometry)
        self.length = boom.flexible_length_m(geometry)
        self.boom_length = boom.total_length_m  # L of eq. 5.22
        self.ei = boom.bending_stiffness_n_m2
        self.rho = boom.mass_per_length_kg_m
        self.m_tip = boom.tip.mass_kg
        self.i_tip = boom.tip.rotary_inertia_kg_m2
        self.m_tip0 = self.m_tip
        self.table_dm = None
        self.table = StaticDeflectionTable(
            boom, geometry, theta_min_rad=theta_range_rad[0], theta_max_rad=theta_range_rad[1],
            step_rad=math.radians(self.options.static_table_step_deg), n_elements=self.options.fe_elements,
            axial_gravity=self.options.static_axial_gravity,
        )
        self.recursion = BeamRecursion(self.length, self.ei, self.rho, gains.n_sections, self.dt, k_v=gains.k_v,
                                       section_rates=self.conditioning.section_rates)
        h = self.dt
        self._d_pd = DerivativeFilter(h)
        self._d_sd = DerivativeFilter(h)
        self._d_p = DerivativeFilter(h)
        self._d_s = DerivativeFilter(h)
        self._d_vr = DerivativeFilter(h)
        self._d_wr = DerivativeFilter(h)
        self._deriv_desired = self.conditioning.desired_tip_rates == "derivative"
        self._deriv_tip = self.conditioning.tip_rates == "derivative"
        self._ff = self.options.tip_load_feedforward
        self._grav = self.options.beam_gravity
        self._acc_mode = self.conditioning.tip_accel
        fc = self.conditioning.root_filter_hz
        if fc > 0.0:
            zeta = self.conditioning.root_filter_zeta
            self._lp_f = SecondOrderLowPass(fc, zeta, h)
            self._lp_m = SecondOrderLowPass(fc, zeta, h)
        else:
            self._lp_f = self._lp_m = None
        self.reset()

    def reset(self, theta: float | None = None, y_t: float = 0.0, phi_t: float = 0.0) -> None:
        """Clear all state; ``y_r(l)``, ``y'_r(l)`` start at the measured tip (if θ is given)."""
        for f in (self._d_pd, self._d_sd, self._d_p, self._d_s, self._d_vr, self._d_wr):
            f.reset(None)
        if self._lp_f is not None:
            self._lp_f.reset()
            self._lp_m.reset()
        self.recursion.reset()
        self._int_v = 0.0
        self._int_w = 0.0
        self._vr_prev = 0.0
        self._wr_prev = 0.0
        self._primed = False
        if theta is None:
            self._y_l = 0.0
            self._dy_l = 0.0
        else:
            self._y_l = self.boom_length * theta + y_t
            self._dy_l = theta + phi_t

    def enable_load_adaptation(self, boom: BoomParams, geometry: ClosedChainGeometry,
                               delta_kg: float = 30.0) -> None:
        """Let the desired static sag follow ``m_tip`` (an adapted tip mass, :mod:`systems.boom.controllers.vdc.adaptive`).

        Tabulates the sag per kg of tip mass, ``(sag(m₀ + Δ) − sag(m₀))/Δ``
        (Δ = 30 kg, P-δ included as in :class:`StaticDeflectionTable`); the
        sag is then ``sag(m₀) + (m_tip − m₀) ∂sag/∂m`` (the residual
        curvature in m, from the P-δ term, is < 1 % of the change).
        """
        heavy = boom.with_tip_mass(boom.tip.mass_kg + delta_kg)
        t0 = self.table
        t1 = StaticDeflectionTable(heavy, geometry, theta_min_rad=t0.theta0,
                                   theta_max_rad=t0.theta0 + t0.step * (t0.n - 1) + 1e-12, step_rad=t0.step,
                                   n_elements=self.options.fe_elements, axial_gravity=self.options.static_axial_gravity)
        t1.y = [(a - b) / delta_kg for a, b in zip(t1.y, t0.y)]
        t1.phi = [(a - b) / delta_kg for a, b in zip(t1.phi, t0.phi)]
        t1.dy = [(a - b) / delta_kg for a, b in zip(t1.dy, t0.dy)]
        t1.dphi = [(a - b) / delta_kg for a, b in zip(t1.dphi, t0.dphi)]
        self.table_dm = t1

    def _static(self, theta_d: float) -> tuple[float, float, float, float]:
        ys, ps, dys, dps = self.table.lookup(theta_d)
        if self.table_dm is not None:
            dm = self.m_tip - self.m_tip0
            a, b, c, d = self.table_dm.lookup(theta_d)
            return ys + dm * a, ps + dm * b, dys + dm * c, dps + dm * d
        return ys, ps, dys, dps

    def desired_tip(self, theta_d: float) -> tuple[float, float]:
        """``(y_d(l), y'_d(l)) = (L θ_d + y_t,static(θ_d), θ_d + φ_t,static(θ_d))``."""
        ys, ps, _, _ = self._static(theta_d)
        return self.boom_length * theta_d + ys, theta_d + ps

    def step(
        self,
        theta_d: float,
        theta_dot_d: float,
        theta: float,
        theta_dot: float,
        y_t: float,
        phi_t: float,
        y_t_dot: float,
        phi_t_dot: float,
        theta_ddot_d: float = 0.0,
        theta_tip: float | None = None,
        theta_dot_tip: float | None = None,
        tip_dyn: Sequence[float] | None = None,
    ) -> FlexibleLinkOutput:
        """One sample of Sec. 5.2 (eq. 5.13-5.28, 5.160-5.161).

        Parameters
        ----------
        theta_d, theta_dot_d : float
            Desired boom angle and rate (rad, rad/s).
        theta, theta_dot : float
            Measured boom angle (encoder) and its eq. 6.2 rate.
        y_t, phi_t, y_t_dot, phi_t_dot : float
            Observer: tip deflection, slope (relative to the rigid line) and
            their rates.
        theta_ddot_d : float
            Desired boom acceleration (rad/s²); used by ``tip_accel="analytic"``.
        theta_tip, theta_dot_tip : float or None
            θ and θ̇ for the tip arc and angle (default: ``theta``,
            ``theta_dot``), e.g. the observer's filtered estimates.
        tip_dyn : sequence of 6 floats or None
            ``(y, ẏ, ÿ, φ, φ̇, φ̈)``: a dynamic tip deflection and slope
            target relative to the rigid line at θ_d (m, rad and rates),
            added to the static one (:class:`systems.boom.controllers.vdc.reference.ReferenceGenerator`,
            not in the thesis); None: the thesis' ``y_d(l) = L θ_d +
            y_t,static``.
        """
        g = self.gains
        dt = self.dt
        L = self.boom_length
        ys, ps, dys, dps = self._static(theta_d)
        p_d = L * theta_d + ys  # y_d(l)
        s_d = theta_d + ps  # y'_d(l)
        if tip_dyn is not None:
            yd, ydd, yddd, fd, fdd, fddd = tip_dyn
            p_d += yd
            s_d += fd
        else:
            ydd = yddd = fdd = fddd = 0.0
        th_tip = theta if theta_tip is None else theta_tip
        thd_tip = theta_dot if theta_dot_tip is None else theta_dot_tip
        p = L * th_tip + y_t  # y(l), eq. 5.22
        s = th_tip + phi_t  # y'(l)
        if self._deriv_desired:
            pd_dot = self._d_pd.update(p_d)  # Table 2, eq. 6.2
            sd_dot = self._d_sd.update(s_d)
        else:
            pd_dot = (L + dys) * theta_dot_d + ydd
            sd_dot = (1.0 + dps) * theta_dot_d + fdd
        if self._deriv_tip:
            p_dot = self._d_p.update(p)
            s_dot = self._d_s.update(s)
        else:
            p_dot = L * thd_tip + y_t_dot
            s_dot = thd_tip + phi_t_dot
        v_r = pd_dot + g.lambda_f * (p_d - p)  # 5.23
        w_r = sd_dot + g.lambda_m * (s_d - s)  # 5.24
        mode = self._acc_mode
        if mode == "analytic":  # d/dt of 5.23-5.24 (d²y_static/dθ² θ̇_d² neglected)
            a_r = (L + dys) * theta_ddot_d + yddd + g.lambda_f * (pd_dot - p_dot)
            al_r = (1.0 + dps) * theta_ddot_d + fddd + g.lambda_m * (sd_dot - s_dot)
        elif mode == "derivative":
            a_r = self._d_vr.update(v_r)
            al_r = self._d_wr.update(w_r)
        elif self._primed:
            a_r = (v_r - self._vr_prev) / dt  # 5.13 applied to ẏ_r(l)
            al_r = (w_r - self._wr_prev) / dt
        else:
            a_r = al_r = 0.0
        self._vr_prev = v_r
        self._wr_prev = w_r
        if not self._primed:
            self._y_l = p
            self._dy_l = s
            self._primed = True
        e_v = v_r - p_dot
        e_w = w_r - s_dot
        self._int_v += e_v * dt
        self._int_w += e_w * dt
        if self._ff:
            f_ff = self.m_tip * (a_r + G * math.cos(s))
            m_ff = self.i_tip * al_r
        else:
            f_ff = m_ff = 0.0
        f_tr = g.k_fv * e_v + g.k_fi * self._int_v + f_ff  # 5.25 (+ 5.162)
        m_tr = g.k_mv * e_w + g.k_mi * self._int_w + m_ff  # 5.26 (+ 5.163)
        self._y_l += v_r * dt  # y_r(l, k) = y_r(l, k-1) + ΔT ẏ_r(l, k)  (5.13 inverted)
        self._dy_l += w_r * dt
        ei = self.ei
        r = self.recursion.solve(
            self._y_l, self._dy_l, -m_tr / ei, f_tr / ei, v_r, a_r,  # 5.11-5.12
            load_accel=G * math.cos(theta) if self._grav else 0.0,
        )
        root_rate = self.l0 * theta_dot  # ẏ(0) = l0 θ̇
        e0 = r.ydot0 - root_rate
        e0w = r.dydot0 - theta_dot  # ẏ'(0) = θ̇
        f_b = r.f_br + g.k_fb * e0  # 5.27
        m_b = r.m_br + g.k_mb * e0w  # 5.28 (5.165 misprints f_Br)
        if self._lp_f is not None:  # SignalConditioning.root_filter_hz (not in the thesis)
            f_b = self._lp_f.update(f_b)
            m_b = self._lp_m.update(m_b)
        fbe, mbe, fte, mte = shape_loads(y_t, phi_t, self.length, ei)
        p_b = e0 * (r.f_br - fbe) + e0w * (r.m_br - mbe)  # 5.160
        p_t = e_v * (f_tr - fte) + e_w * (m_tr - mte)  # 5.161
        return tuple.__new__(FlexibleLinkOutput, (
            p_d, p, s_d, s, pd_dot, p_dot, sd_dot, s_dot, v_r, w_r, a_r, al_r,
            f_tr, m_tr, f_ff, m_ff, r.f_br, r.m_br, r.ydot0, r.dydot0, root_rate, theta_dot,
            f_b, m_b, fbe, mbe, fte, mte, p_b, p_t,
        ))  # fmt: skip
