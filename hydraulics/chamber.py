"""Chamber pressure dynamics (eq. 5.133, 5.138-5.139) and their exact sub-step solution.

One chamber, connected through one open valve edge to a port at pressure
p_port (p_s or p_r), obeys eq. 5.133 with the orifice law 5.132/5.135::

    dp/dt = r (g v(p_port - p) + q),    r = β / V,  g = c |x_v|  (≥ 0),

where q collects the flows that do not depend on the orifice: the
displacement term -A_a ẋ (chamber A, eq. 5.138) or +A_b ẋ (chamber B,
eq. 5.139) and the (small, laminar) leakages.  Over a sub-step the
integrator freezes r, g, q and p_port and solves this scalar equation
*exactly*:

with s = v(p_port - p) (so p = p_port - s|s|) and s* = -q/g the flow
balance, the equation becomes ``ds/dt = k (s* - s)/|s|`` with k = r g / 2,
which is separable.  Writing S = s sign(s*), S* = |s*|, τ = k h / S*, the
solution after h is ``S = S0 + (S* - S0) E(y)`` with E(y) = 1 - exp(-y),
where y ≥ 0 is the root of

* ``α E(y) + (y - E(y)) = τ``, α = S0/S*, if S0 ≥ 0 (S moves monotonically
  to S*; α > 1 from above, α < 1 from below);
* ``(1 + γ) E(y) - y = τ``, γ = -S0/S*, if S0 < 0 and τ < τ_c =
  γ - ln(1 + γ) (the pressure moves towards p_port against the valve flow);
  if τ ≥ τ_c the pressure passes p_port at τ_c and the first case with
  S0 = 0 takes the remaining τ - τ_c.

Both functions of y are monotonic on the relevant interval, with bounds that
bracket the root, so a few Newton steps converge to machine precision.  The
special cases s* = 0 (|s| decreases at the rate k until p = p_port) and
g = 0 (valve closed: p changes linearly) are closed forms.  This solution
is exact at Δp = 0, where the orifice law has its infinite slope, and it
reaches the flow balance in finite time exactly as the square-root law does,
so there is no stiffness problem however small V is or however long h is.

After the sub-step the pressure is limited to [cavitation floor, relief
pressure] (:func:`limit_chamber_pressure`, which also books the volume the
limit adds or spills), and the pressure-dependent bulk modulus of the
entrained-air model is :func:`bulk_modulus_pa`.

Every function here except :func:`effective_bulk_modulus` (its wrapper for
a :class:`~hydraulics.params.FluidParams`) is a plain function of floats,
marked :func:`~hydraulics.compiled.jitable`: the plant's step
(:func:`hydraulics.actuator.actuator_update`) calls them interpreted or
compiled with numba, the same source either way.
"""

from __future__ import annotations

import math
from math import expm1, log1p, sqrt

from hydraulics.compiled import jitable
from hydraulics.params import ATMOSPHERIC_PRESSURE_PA, FluidParams

__all__ = [
    "advance_chamber_pressure",
    "advance_chamber_pressure_flow_limited",
    "bulk_modulus_pa",
    "effective_bulk_modulus",
    "limit_chamber_pressure",
]

_NEWTON_MAX_ITER = 60
_NEWTON_RTOL = 1e-13
#: Conductances below this (m³ s⁻¹ Pa⁻½; at most ~5e-17 m³/s of flow) count as a
#: closed valve: keeps q/g finite for a spool decaying towards 0.
_G_CLOSED = 1e-20


@jitable
def _solve_balance_side(alpha: float, tau: float) -> float:
    """Root y of α E(y) + (y - E(y)) = τ (α ≥ 0, τ ≥ 0)."""
    if tau <= 0.0:
        return 0.0
    if alpha >= 1.0:
        # Concave increasing; both guesses are lower bounds: monotone Newton.
        y = tau / alpha
        y2 = tau + 1.0 - alpha
        if y2 > y:
            y = y2
    else:
        # Convex increasing.  Root of the quadratic model (a lower bound) for
        # small y, the upper bound τ + 1 - α (or τ/α) for large y.
        y = 2.0 * tau / (alpha + sqrt(alpha * alpha + 2.0 * (1.0 - alpha) * tau))
        if y > 1.0:
            y = tau + 1.0 - alpha
            if alpha > 0.0 and tau / alpha < y:
                y = tau / alpha
    for _ in range(_NEWTON_MAX_ITER):
        em = -expm1(-y)
        dy = (alpha * em + (y - em) - tau) / (alpha * (1.0 - em) + em)
        y -= dy
        if abs(dy) <= _NEWTON_RTOL * y:
            break
    return y


@jitable
def _solve_crossing_side(gamma: float, tau: float, tau_c: float) -> float:
    """Root y in [0, ln(1+γ)] of (1 + γ) E(y) - y = τ (0 ≤ τ < τ_c)."""
    y_c = log1p(gamma)
    # Concave increasing; both guesses are lower bounds (K'' ≤ -1 near y_c).
    y = tau / gamma
    y2 = y_c - sqrt(2.0 * (tau_c - tau))
    if y2 > y:
        y = y2
    g1 = 1.0 + gamma
    for _ in range(_NEWTON_MAX_ITER):
        em = -expm1(-y)
        slope = g1 * (1.0 - em) - 1.0
        if slope <= 0.0:
            return y_c
        dy = (g1 * em - y - tau) / slope
        y -= dy
        if y > y_c:
            return y_c
        if abs(dy) <= _NEWTON_RTOL * y:
            break
    return y


@jitable
def advance_chamber_pressure(
    p0_pa: float,
    port_pressure_pa: float,
    conductance: float,
    other_flow_m3_per_s: float,
    stiffness_pa_per_m3: float,
    h_s: float,
) -> float:
    """Exact solution of dp/dt = r (g v(p_port - p) + q) after ``h_s`` (frozen r, g, q).

    Parameters
    ----------
    p0_pa : float
        Chamber pressure at the start (Pa).
    port_pressure_pa : float
        Pressure of the port the open edge connects to (Pa).
    conductance : float
        g = c |x_v| ≥ 0 (m³ s⁻¹ Pa⁻½); g ≤ 1e-20 counts as a closed valve.
    other_flow_m3_per_s : float
        q, flow into the chamber not through the orifice (m³/s), e.g.
        -A_a ẋ for chamber A (eq. 5.138).
    stiffness_pa_per_m3 : float
        r = β / V > 0 (Pa/m³).
    h_s : float
        Interval (s), ≥ 0.

    Returns
    -------
    float
        p(h) (Pa).  No clamping (cavitation floor, relief) is applied here.

    Notes
    -----
    Plain floats and :mod:`math` only; no argument checking (hot path).
    """
    p_port = port_pressure_pa
    g = conductance
    q = other_flow_m3_per_s
    r = stiffness_pa_per_m3
    if g <= _G_CLOSED:
        return p0_pa + r * q * h_s
    e0 = p_port - p0_pa
    s0 = sqrt(e0) if e0 >= 0.0 else -sqrt(-e0)
    a0 = s0 if s0 >= 0.0 else -s0
    if g * (a0 + sqrt(r * abs(q) * h_s)) <= 1e-9 * abs(q):
        # Valve practically closed: the orifice flow is negligible next to q
        # and the balance point -q/g is astronomically far (γ - ln(1+γ)
        # cancels); the explicit update is exact to 1e-9 relative.
        return p0_pa + r * (q + g * s0) * h_s
    kh = 0.5 * r * g * h_s
    s_star = -q / g
    if (s_star if s_star >= 0.0 else -s_star) <= 1e-12 * (a0 + kh):
        # Flow balance at Δp = 0: |s| decreases at the rate k to 0 and stays.
        if a0 <= kh:
            return p_port
        s1 = s0 - kh if s0 > 0.0 else s0 + kh
        return p_port - s1 * abs(s1)
    if s_star > 0.0:
        big_s0, s_bal, sign = s0, s_star, 1.0
    else:
        big_s0, s_bal, sign = -s0, -s_star, -1.0
    tau = kh / s_bal
    if big_s0 >= 0.0:
        y = _solve_balance_side(big_s0 / s_bal, tau)
        big_s1 = big_s0 + (s_bal - big_s0) * -expm1(-y)
    else:
        gamma = -big_s0 / s_bal
        tau_c = gamma - log1p(gamma)
        if tau >= tau_c:
            y = _solve_balance_side(0.0, tau - tau_c)
            big_s1 = s_bal * -expm1(-y)
        else:
            y = _solve_crossing_side(gamma, tau, tau_c)
            big_s1 = big_s0 + (s_bal - big_s0) * -expm1(-y)
    s1 = sign * big_s1
    return p_port - s1 * abs(s1)


@jitable
def _time_to_reach(s0: float, s_target: float, s_star: float, k: float) -> float:
    """Time for ds/dt = k (s* - s)/|s| to go from s0 to s_target.

    Requires s* > s_target > 0 and s0 < s_target.
    """
    t = 0.0
    if s0 < 0.0:
        u0 = -s0
        t = (u0 - s_star * log1p(u0 / s_star)) / k
        s0 = 0.0
    return t + ((s0 - s_target) + s_star * math.log((s_star - s0) / (s_star - s_target))) / k


@jitable
def advance_chamber_pressure_flow_limited(
    p0_pa: float,
    supply_pressure_pa: float,
    conductance: float,
    other_flow_m3_per_s: float,
    stiffness_pa_per_m3: float,
    h_s: float,
    flow_limit_m3_per_s: float,
) -> float:
    """As :func:`advance_chamber_pressure` for a P-edge whose flow the pump limits.

    The edge passes min(g v(p_s - p), Q_max): below p_sat = p_s - (Q_max/g)²
    the pump delivers the constant Q_max (the supply pressure at the valve
    sags to p + (Q_max/g)²).  The solution switches between the constant-flow
    (linear) and the orifice regime at the exact time p crosses p_sat.
    """
    g, q, r, h = conductance, other_flow_m3_per_s, stiffness_pa_per_m3, h_s
    p_s = supply_pressure_pa
    if g <= _G_CLOSED:
        return p0_pa + r * q * h
    s_sat = flow_limit_m3_per_s / g
    p_sat = p_s - s_sat * s_sat
    rate_sat = r * (flow_limit_m3_per_s + q)
    if p0_pa < p_sat:  # limited from the start
        if rate_sat <= 0.0 or p0_pa + rate_sat * h <= p_sat:
            return p0_pa + rate_sat * h
        t1 = (p_sat - p0_pa) / rate_sat
        return advance_chamber_pressure(p_sat, p_s, g, q, r, h - t1)
    p1 = advance_chamber_pressure(p0_pa, p_s, g, q, r, h)
    if p1 >= p_sat:
        return p1
    # Falls through p_sat during the interval (needs -q > Q_max, i.e. s* > s_sat).
    e0 = p_s - p0_pa
    s0 = sqrt(e0) if e0 >= 0.0 else -sqrt(-e0)
    t1 = _time_to_reach(s0, s_sat, -q / g, 0.5 * r * g)
    if not 0.0 <= t1 <= h:  # round-off at the switching point
        t1 = min(max(t1, 0.0), h)
    return p_sat + rate_sat * (h - t1)


@jitable
def limit_chamber_pressure(p_pa: float, stiffness_pa_per_m3: float, floor_pa: float,
                           relief_pa: float) -> tuple[float, float]:
    """The pressure limited to [``floor_pa``, ``relief_pa``] and the volume the limit moved (m³).

    Parameters
    ----------
    p_pa : float
        Chamber pressure after a sub-step (Pa gauge).
    stiffness_pa_per_m3 : float
        r = β / V of the sub-step (Pa/m³): a pressure change Δp is the volume Δp / r.
    floor_pa, relief_pa : float
        Cavitation floor (the chamber refills from the return line below it)
        and relief pressure (the relief valve spills above it) (Pa gauge).

    Returns
    -------
    (float, float)
        The limited pressure, and the fluid volume that entered the chamber
        through the limit: (p_floor - p) / r > 0 (cavitation refill),
        -(p - p_relief) / r < 0 (relief spill) or 0.
    """
    if p_pa > relief_pa:
        return relief_pa, -((p_pa - relief_pa) / stiffness_pa_per_m3)
    if p_pa < floor_pa:
        return floor_pa, (floor_pa - p_pa) / stiffness_pa_per_m3
    return p_pa, 0.0


@jitable
def bulk_modulus_pa(p_pa: float, bulk_modulus_oil_pa: float, air_fraction: float, polytropic_index: float,
                    cavitation_pressure_abs_pa: float) -> float:
    """Effective bulk modulus β_e(p) (Pa) of oil with entrained air at gauge pressure ``p_pa``.

    ``air_fraction`` α₀ ≤ 0: the oil's own ``bulk_modulus_oil_pa`` (Sec. 6.3).
    Otherwise the entrained-air model of :class:`hydraulics.params.FluidParams`
    (air volume fraction α₀ at atmospheric pressure, polytropic index n),
    with the absolute pressure floored at ``cavitation_pressure_abs_pa``::

        a = α₀ (p_atm / p_abs)^(1/n),   β_e = ((1 - α₀) + a) / ((1 - α₀)/β + a / (n p_abs))
    """
    a0 = air_fraction
    beta = bulk_modulus_oil_pa
    if a0 <= 0.0:
        return beta
    p_abs = p_pa + ATMOSPHERIC_PRESSURE_PA
    if p_abs < cavitation_pressure_abs_pa:
        p_abs = cavitation_pressure_abs_pa
    n = polytropic_index
    air = a0 * (ATMOSPHERIC_PRESSURE_PA / p_abs) ** (1.0 / n)
    return ((1.0 - a0) + air) / ((1.0 - a0) / beta + air / (n * p_abs))


def effective_bulk_modulus(p_pa: float, fluid: FluidParams = FluidParams()) -> float:
    """Effective bulk modulus β_e(p) (Pa) at gauge pressure ``p_pa``: :func:`bulk_modulus_pa` of ``fluid``.

    With ``fluid.entrained_air_fraction`` = 0 this is the constant
    ``fluid.bulk_modulus_pa`` (Sec. 6.3).  Otherwise the entrained-air model
    of :class:`hydraulics.params.FluidParams` is used, with the absolute
    pressure floored at the cavitation pressure.
    """
    return bulk_modulus_pa(p_pa, fluid.bulk_modulus_pa, fluid.entrained_air_fraction, fluid.polytropic_index,
                           fluid.cavitation_pressure_abs_pa)
