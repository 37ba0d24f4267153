"""4/3 servo valve: orifice flows (eq. 5.132-5.137) and spool dynamics.

Flow convention (thesis Sec. 5.6.2): Q_a, Q_b are the flows *into* the
chambers; u > 0 connects P→A and B→T (extension), u < 0 connects P→B and
A→T::

    Q_a =  c_p1 v(p_s - p_a) u ε(u) + c_n1 v(p_a - p_r) u ε(-u)      (5.136)
    Q_b = -c_n2 v(p_b - p_r) u ε(u) - c_p2 v(p_s - p_b) u ε(-u)      (5.137)

with v(x) = sqrt(|x|) sign(x) (5.135) and ε the step of eq. 5.119.  Every
edge keeps the sign of its pressure drop, so a chamber pushed above p_s
flows back into the supply line and one sucked below p_r draws from the
return line.  Written per chamber, each of 5.136-5.137 is one open edge of
conductance g = c |x_v| (m³ s⁻¹ Pa⁻½) to one port (p_s or p_r):
Q = g v(p_port - p) (:func:`valve_edges`), the form the chamber integrator
of :mod:`hydraulics.chamber` solves exactly.

The law has an infinite slope at Δp = 0.  The flow itself is continuous
there (it is 0), and the integrator of :mod:`hydraulics.chamber` solves the
chamber equation in the variable s = v(p_port - p), in which it is regular,
so no laminar regularisation is needed (and none is added: the flows below
are exactly eq. 5.136-5.137).

The spool position x_v is expressed in volts of command (the flow
coefficients are per volt).  With spool dynamics on,
``x_v'' = ω² (u - x_v) - 2 ζ ω x_v'`` with the command held over the step;
:func:`spool_transition` gives the exact discrete update and the exact mean
of x_v over an interval (a matrix exponential, once per step size), and
:func:`advance_spool` applies it, once per sub-step.

:func:`selective`, :func:`pressure_drop_function`, :func:`saturate`,
:func:`valve_edges`, :func:`edge_leakage_flow` and :func:`advance_spool`
are plain functions of floats, marked :func:`~hydraulics.compiled.jitable`
(the plant's step, :func:`hydraulics.actuator.actuator_update`, runs them
interpreted or compiled with numba); the functions taking a
:class:`~hydraulics.params.ValveParams` are their Python wrappers.
"""

from __future__ import annotations

import math

import numpy as np

from hydraulics.compiled import jitable
from hydraulics.params import ValveParams

__all__ = [
    "advance_spool",
    "edge_leakage_flow",
    "orifice_flows",
    "pressure_drop_function",
    "saturate",
    "saturate_command",
    "selective",
    "spool_transition",
    "valve_edges",
    "valve_leakage_flows",
]


@jitable
def selective(x: float) -> float:
    """ε(x) of eq. 5.119: 1 if x > 0 else 0."""
    return 1.0 if x > 0.0 else 0.0


@jitable
def pressure_drop_function(dp_pa: float) -> float:
    """v(x) = sqrt(|x|) sign(x), eq. 5.135 (Pa^½)."""
    if dp_pa >= 0.0:
        return math.sqrt(dp_pa)
    return -math.sqrt(-dp_pa)


@jitable
def saturate(u_v: float, limit_v: float) -> float:
    """``u_v`` clipped to [-``limit_v``, ``limit_v``] (V); NaN passes through."""
    return limit_v if u_v > limit_v else (-limit_v if u_v < -limit_v else u_v)


def saturate_command(u_v: float, valve: ValveParams = ValveParams()) -> float:
    """Clip a valve voltage to ±``valve.command_limit_v`` (V).

    Raises
    ------
    ValueError
        If ``u_v`` is NaN.
    """
    u = float(u_v)
    if u != u:
        raise ValueError(f"valve command u_v must not be NaN, got {u_v!r}")
    return saturate(u, valve.command_limit_v)


@jitable
def valve_edges(x_v: float, supply_pressure_pa: float, return_pressure_pa: float, c_p1: float, c_n1: float,
                c_p2: float, c_n2: float) -> tuple[float, float, float, float]:
    """The open edge of each chamber at spool position ``x_v``: ``(g_a, port_a, g_b, port_b)``.

    Eq. 5.136-5.137 per chamber: Q_a = g_a v(port_a - p_a), Q_b = g_b v(port_b - p_b),
    with the conductances g = c |x_v| ≥ 0 (m³ s⁻¹ Pa⁻½) and the port pressures (Pa):

    * x_v > 0: A↔P (g_a = c_p1 x_v, port p_s), B↔T (g_b = c_n2 x_v, port p_r);
    * x_v < 0: A↔T (g_a = c_n1 |x_v|, port p_r), B↔P (g_b = c_p2 |x_v|, port p_s);
    * x_v = 0: closed (g = 0; port p_r).
    """
    if x_v > 0.0:
        return c_p1 * x_v, supply_pressure_pa, c_n2 * x_v, return_pressure_pa
    if x_v < 0.0:
        return -c_n1 * x_v, return_pressure_pa, -c_p2 * x_v, supply_pressure_pa
    return 0.0, return_pressure_pa, 0.0, return_pressure_pa


def orifice_flows(
    u_v: float,
    p_a_pa: float,
    p_b_pa: float,
    supply_pressure_pa: float,
    return_pressure_pa: float,
    valve: ValveParams = ValveParams(),
) -> tuple[float, float]:
    """Chamber flows (Q_a, Q_b) of eq. 5.136-5.137 (m³/s, positive into the chamber).

    Parameters
    ----------
    u_v : float
        Spool position in volts (saturated here at ±``command_limit_v``).
    p_a_pa, p_b_pa : float
        Chamber pressures (Pa gauge).
    supply_pressure_pa, return_pressure_pa : float
        p_s and p_r (Pa gauge).
    valve : ValveParams
        Flow coefficients c_p1, c_n1, c_p2, c_n2 (Table 6.2).

    Returns
    -------
    (float, float)
        Q_a, Q_b (g v(p_port - p) of :func:`valve_edges`).  Zero at u = 0;
        continuous in u and in every pressure.  The laminar edge leakage of
        :func:`valve_leakage_flows` is not included.
    """
    u = saturate_command(u_v, valve)
    if u == 0.0:
        return (0.0, 0.0)
    g_a, port_a, g_b, port_b = valve_edges(u, supply_pressure_pa, return_pressure_pa, valve.c_p1, valve.c_n1,
                                           valve.c_p2, valve.c_n2)
    return (g_a * pressure_drop_function(port_a - p_a_pa), g_b * pressure_drop_function(port_b - p_b_pa))


@jitable
def edge_leakage_flow(p_pa: float, supply_pressure_pa: float, return_pressure_pa: float,
                      leakage_m3_per_s_pa: float) -> float:
    """Laminar leakage of a chamber's two control edges into it (m³/s): C (p_s - p) - C (p - p_r)."""
    return leakage_m3_per_s_pa * (supply_pressure_pa + return_pressure_pa - 2.0 * p_pa)


def valve_leakage_flows(
    p_a_pa: float,
    p_b_pa: float,
    supply_pressure_pa: float,
    return_pressure_pa: float,
    valve: ValveParams = ValveParams(),
) -> tuple[float, float]:
    """Laminar leakage of the four control edges into chambers A and B (m³/s).

    Q_a,leak = C (p_s - p_a) - C (p_a - p_r), likewise for B, with
    C = ``valve.valve_leakage_m3_per_s_pa`` (default 0);
    :func:`edge_leakage_flow` per chamber.
    """
    c = valve.valve_leakage_m3_per_s_pa
    return (edge_leakage_flow(p_a_pa, supply_pressure_pa, return_pressure_pa, c),
            edge_leakage_flow(p_b_pa, supply_pressure_pa, return_pressure_pa, c))


def _expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring of a Taylor series (setup only)."""
    norm = float(np.max(np.sum(np.abs(a), axis=1)))
    squarings = max(0, int(math.ceil(math.log2(norm / 0.25)))) if norm > 0.25 else 0
    b = a / (2.0**squarings)
    result = np.eye(a.shape[0])
    term = np.eye(a.shape[0])
    for k in range(1, 30):
        term = term @ b / k
        result = result + term
        if float(np.max(np.abs(term))) < 1e-18:
            break
    for _ in range(squarings):
        result = result @ result
    return result


def spool_transition(omega_rad_s: float, damping_ratio: float, h_s: float) -> tuple[float, ...]:
    """Exact update of the second-order spool over ``h_s`` with the command held.

    Returns the nine coefficients ``(a11, a12, b1, a21, a22, b2, m1, m2, m3)``
    such that, for the state (x_v, x_v') at the start and the command u,

    * ``x_v(h)  = a11 x_v + a12 x_v' + b1 u``
    * ``x_v'(h) = a21 x_v + a22 x_v' + b2 u``
    * ``mean of x_v over [0, h] = m1 x_v + m2 x_v' + m3 u``.

    Raises
    ------
    ValueError
        If an argument is not a finite number > 0.
    """
    for name, value in (("omega_rad_s", omega_rad_s), ("damping_ratio", damping_ratio),
                        ("h_s", h_s)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    w, zeta = float(omega_rad_s), float(damping_ratio)
    # Augmented state (I, x_v, x_v', u) with I' = x_v, u' = 0.
    m = np.zeros((4, 4))
    m[0, 1] = 1.0
    m[1, 2] = 1.0
    m[2, 1] = -w * w
    m[2, 2] = -2.0 * zeta * w
    m[2, 3] = w * w
    e = _expm(m * float(h_s))
    return (float(e[1, 1]), float(e[1, 2]), float(e[1, 3]),
            float(e[2, 1]), float(e[2, 2]), float(e[2, 3]),
            float(e[0, 1] / h_s), float(e[0, 2] / h_s), float(e[0, 3] / h_s))


@jitable
def advance_spool(coefficients, x_v: float, v_v: float, u_v: float) -> tuple[float, float, float]:
    """One interval of the spool with the command ``u_v`` held: ``(mean x_v, x_v, x_v')`` (V, V, V/s).

    ``coefficients``: the first nine values of :func:`spool_transition` for
    the interval (any indexable: tuple, list, float array); ``x_v``,
    ``v_v``: the spool position and velocity at its start.  The mean is
    over the interval (what the chamber integrator uses), the state at its
    end.
    """
    c = coefficients
    mean = c[6] * x_v + c[7] * v_v + c[8] * u_v
    return mean, c[0] * x_v + c[1] * v_v + c[2] * u_v, c[3] * x_v + c[4] * v_v + c[5] * u_v
