"""The hydraulic step compiled with numba: the same arithmetic as :func:`hydraulics.actuator._build_core`.

:func:`make_compiled_core` returns a drop-in replacement for the pure-Python
closure of :func:`hydraulics.actuator._build_core` (same arguments, same
18-tuple, the same floats bit for bit: the kernel is a line-by-line copy,
every operation in the same order, no fast-math, the same libm functions).
The pure-Python closure stays the reference and the fallback:

* where numba is not installed (:func:`available` is False);
* for the entrained-air bulk-modulus model (``entrained_air_fraction`` > 0:
  a pressure-dependent β per pass), decided once per actuator;
* for a step in which the pump flow limit can bind (the kernel reports it
  and the step is redone by the Python closure: rare, never with the
  thesis' parameters), and for invalid arguments (the Python closure raises
  its ``ValueError``).

The kernel is one module-level function compiled with ``cache=True``: the
first use on a machine compiles it (a few seconds) and stores the machine
code in ``hydraulics/__pycache__`` (or ``NUMBA_CACHE_DIR``); later
processes load it from there in milliseconds.  numba is imported only when
an actuator asks for the compiled core, so importing :mod:`hydraulics`
costs nothing extra.

The spool coefficients (:func:`hydraulics.valve.spool_transition`, a matrix
exponential) stay in Python: computed once per physics step size for every
sub-step count (a table of ``max_substeps`` rows) and passed to the kernel.
"""

from __future__ import annotations

import functools
import math
from math import exp

import numpy as np

from hydraulics.params import HydraulicsParams
from hydraulics.valve import spool_transition

__all__ = ["available", "make_compiled_core"]

_INF = math.inf

# Layout of the parameter vector the kernel reads (indices).
(_AREA_A, _AREA_B, _STROKE, _V_A0, _V_B0, _BETA, _P_S, _P_R, _P_RELIEF, _P_FLOOR, _Q_MAX2, _P_SPAN,
 _CP1, _CN1, _CP2, _CN2, _U_MAX, _SPOOL, _C_LV, _C_LP, _LEAK, _P_SUM, _Z_SS, _INV_ZSS, _K_CP, _K_CN,
 _K_FP, _K_FN, _K0, _KV_POS, _KV_NEG, _DELTA1, _INV_THR, _N_MAX, _N_MIN) = range(35)
_N_PARAMS = 35


def available() -> bool:
    """Whether numba can be imported (the compiled core can be used)."""
    return _kernel() is not None


@functools.cache
def _kernel():
    """The compiled step function, or None without numba (imported here, on first use, so that
    importing :mod:`hydraulics` does not import numba)."""
    try:
        from hydraulics._kernel import hydraulic_step
    except ImportError:
        return None
    return hydraulic_step


def _parameters(params: HydraulicsParams, spool_substep_v: float, max_substeps: int,
                min_substeps: int) -> np.ndarray:
    """The kernel's parameter vector: the constants of ``_build_core``, computed the same way."""
    cyl, sup, flu, val, fri = (params.cylinder, params.supply, params.fluid, params.valve,
                               params.friction)
    area_b, stroke = cyl.piston_area_b_m2, cyl.stroke_m
    q_max = sup.pump_flow_limit_m3_per_s
    z_ss = fri.z_ss_m
    prm = np.empty(_N_PARAMS)
    prm[_AREA_A] = cyl.piston_area_a_m2
    prm[_AREA_B] = area_b
    prm[_STROKE] = stroke
    prm[_V_A0] = cyl.dead_volume_a_m3
    prm[_V_B0] = cyl.dead_volume_b_m3 + area_b * stroke
    prm[_BETA] = flu.bulk_modulus_pa
    prm[_P_S] = sup.supply_pressure_pa
    prm[_P_R] = sup.return_pressure_pa
    prm[_P_RELIEF] = sup.relief_pressure_pa
    prm[_P_FLOOR] = flu.cavitation_pressure_pa
    prm[_Q_MAX2] = q_max * q_max
    prm[_P_SPAN] = sup.supply_pressure_pa - flu.cavitation_pressure_pa
    prm[_CP1], prm[_CN1], prm[_CP2], prm[_CN2] = val.c_p1, val.c_n1, val.c_p2, val.c_n2
    prm[_U_MAX] = val.command_limit_v
    prm[_SPOOL] = 1.0 if val.spool_dynamics else 0.0
    prm[_C_LV] = val.valve_leakage_m3_per_s_pa
    prm[_C_LP] = cyl.piston_leakage_m3_per_s_pa
    prm[_LEAK] = 1.0 if (val.valve_leakage_m3_per_s_pa > 0.0 or cyl.piston_leakage_m3_per_s_pa > 0.0) else 0.0
    prm[_P_SUM] = sup.supply_pressure_pa + sup.return_pressure_pa
    prm[_Z_SS] = z_ss
    prm[_INV_ZSS] = 1.0 / z_ss
    prm[_K_CP], prm[_K_CN], prm[_K_FP], prm[_K_FN], prm[_K0] = (fri.k_cp_n, fri.k_cn_n, fri.k_fp_n, fri.k_fn_n,
                                                                fri.k0_n)
    prm[_KV_POS] = fri.k_vp_n_s_per_m * fri.phi
    prm[_KV_NEG] = fri.k_vn_n_s_per_m * fri.phi
    prm[_DELTA1] = fri.delta1_s_per_m
    prm[_INV_THR] = 1.0 / spool_substep_v
    prm[_N_MAX] = max_substeps
    prm[_N_MIN] = min_substeps
    return prm


def make_compiled_core(params: HydraulicsParams, spool_substep_v: float, max_substeps: int,
                       min_substeps: int, python_core):
    """The compiled replacement of ``python_core`` (from ``_build_core`` with the same arguments),
    or None where it cannot be used (no numba; the entrained-air model)."""
    if params.fluid.entrained_air_fraction > 0.0:
        return None
    kernel = _kernel()
    if kernel is None:
        return None
    prm = _parameters(params, spool_substep_v, max_substeps, min_substeps)
    val, fri = params.valve, params.friction
    omega, zeta, spool = val.spool_omega_rad_s, val.spool_damping_ratio, val.spool_dynamics
    filt_rate = fri.speed_filter_rate_per_s
    n_max = max_substeps
    tables: dict = {}

    def table_for(dt: float) -> np.ndarray:
        # Row n: the coefficients _build_core's cache holds for (dt, n): the spool over dt / n
        # (row 1: over dt) and the filter decay over dt; row 0 unused.
        table = np.zeros((n_max + 1, 10))
        for n in range(1, n_max + 1):
            h = dt / n if n > 1 else dt
            sp = spool_transition(omega, zeta, h) if spool else (0.0,) * 9
            table[n] = sp + (exp(-filt_rate * dt),)
        if len(tables) > 256:
            tables.clear()
        tables[dt] = table
        return table

    def core(p_a, p_b, xv, vv, z, xf, y, u, x, xdot, dt):
        if not (0.0 < dt < _INF and -_INF < x < _INF and -_INF < xdot < _INF and u == u):
            return python_core(p_a, p_b, xv, vv, z, xf, y, u, x, xdot, dt)  # raises its ValueError
        table = tables.get(dt)
        if table is None:
            table = table_for(dt)
        r = kernel(prm, table, float(p_a), float(p_b), float(xv), float(vv), float(z), float(xf), float(y),
                   float(u), float(x), float(xdot), float(dt))
        if r[17] < 0:  # the pump flow limit could bind in this step: the Python closure handles it
            return python_core(p_a, p_b, xv, vv, z, xf, y, u, x, xdot, dt)
        return r

    def kernel_inputs(dt: float) -> tuple[np.ndarray, np.ndarray]:
        """``(prm, table)``: what :func:`hydraulics._kernel.hydraulic_step` reads for a step of ``dt``
        (for a caller's own compiled loop, e.g. a plant's sub-steps)."""
        table = tables.get(dt)
        return prm, (table_for(dt) if table is None else table)

    core.kernel_inputs = kernel_inputs
    return core
