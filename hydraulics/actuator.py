"""The valve-controlled cylinder as one object: state in, force out, once per physics step.

:class:`HydraulicActuator` holds the hydraulic state (p_a, p_b, spool
position and velocity, bristle deflection z, filtered speed x̃, presliding
deflection y), its forces and volume counters in one vector (layout
:data:`HS_FIELDS`) and advances it with :meth:`HydraulicActuator.step`; the
same update is available as a pure function on a tuple from
:func:`make_step_function`.  Both run :func:`actuator_update`, the one
source of the step: a plain function of floats and float arrays
(parameters :func:`actuator_vector`, friction
:func:`hydraulics.friction.friction_vector`, per-step coefficients
:func:`step_table`) that calls the equations of :mod:`hydraulics.valve`,
:mod:`hydraulics.chamber` and :mod:`hydraulics.friction`.  Where numba is
installed it runs compiled (:func:`hydraulics.compiled.jit`: the same
source, the same floats bit for bit); otherwise, or with
``compiled=False``, interpreted.  A plant's own compiled loop (e.g. the
boom's sub-steps, :mod:`systems.boom._substeps`) calls the same
:func:`actuator_update` on the actuator's state vector.

Integration inside one physics step ``dt`` (x linear in time, ẋ constant):

1. The spool is advanced with the exact discrete solution of its
   second-order equation (:func:`hydraulics.valve.spool_transition`), which
   also gives the exact mean spool position over an interval
   (:func:`hydraulics.valve.advance_spool`).  If the spool moves by more
   than ``spool_substep_v`` volts in the step (a command jump), the step is
   split into up to ``max_substeps`` equal sub-steps.
2. In each sub-step every chamber is advanced with the exact solution of its
   pressure equation (eq. 5.138 / 5.139 with the orifice law 5.136 / 5.137)
   for coefficients frozen at the sub-step: mean spool position, volume at
   the sub-step midpoint, leakage at the start, β_e at the mean pressure
   (predictor-corrector, only with the entrained-air model)
   through the open edge of :func:`hydraulics.valve.valve_edges`
   (:func:`hydraulics.chamber.advance_chamber_pressure`; the P-edge that the
   pump flow limit can throttle uses
   :func:`~hydraulics.chamber.advance_chamber_pressure_flow_limited`; β_e
   is :func:`~hydraulics.chamber.bulk_modulus_pa`).  This is exact at
   Δp = 0 and unconditionally stable however small the chamber volume.
3. The pressure is then limited to [cavitation floor, relief pressure]; the
   volume that the limit adds or spills is booked
   (:func:`hydraulics.chamber.limit_chamber_pressure`).
4. z (eq. 5.122), x̃ (eq. 5.127) and the plant's presliding deflection y
   are advanced exactly for the constant ẋ
   (:func:`hydraulics.friction.bristle_deflection_after`,
   :func:`~hydraulics.friction.filtered_speed_after`,
   :func:`~hydraulics.friction.presliding_deflection_after`).
5. f_p = A_a p_a - A_b p_b (eq. 5.140) and f_c = f_p - f_f (eq. 5.128) with
   the plant friction of :func:`hydraulics.friction.plant_friction_n`
   (:func:`~hydraulics.friction.plant_friction_force`) at the end-of-step
   state.

Chamber volumes (:func:`chamber_volumes`): V_a = V_a0 + A_a x,
V_b = V_b0 + A_b (l_0 - x) (evaluated as (V_b0 + A_b l_0) - A_b x), with x
clipped to [0, stroke] (the cylinder cannot be shorter or longer than its
end stops; a MuJoCo end stop that lets x overshoot by a little does not
change the volumes, and the chamber sees the clipped motion).
"""

from __future__ import annotations

import math
from math import exp

import numpy as np

from hydraulics.chamber import (
    advance_chamber_pressure,
    advance_chamber_pressure_flow_limited,
    bulk_modulus_pa,
    effective_bulk_modulus,
    limit_chamber_pressure,
)
from hydraulics.compiled import jitable
from hydraulics.friction import (
    F_INV_Z_SS,
    F_Z_SS,
    bristle_deflection_after,
    filtered_speed_after,
    friction_vector,
    plant_friction_force,
    plant_friction_n,
    presliding_deflection_after,
)
from hydraulics.params import HydraulicsParams
from hydraulics.valve import advance_spool, edge_leakage_flow, saturate, spool_transition, valve_edges

__all__ = [
    "ACTUATOR_VECTOR_FIELDS",
    "HS_FIELDS",
    "HydraulicActuator",
    "STATE_FIELDS",
    "actuator_step_state",
    "actuator_update",
    "actuator_vector",
    "chamber_volumes",
    "chamber_volumes_m3",
    "make_step_function",
    "step_table",
]

#: Order of the state tuple used by :func:`make_step_function`.
STATE_FIELDS: tuple[str, ...] = (
    "p_a_pa", "p_b_pa", "spool_position_v", "spool_velocity_v_per_s", "bristle_z_m",
    "xdot_filtered_m_s", "presliding_deflection_m",
)
#: Layout of the actuator's state vector ``hs`` (:func:`actuator_update`): the states of
#: :data:`STATE_FIELDS`, f_c, f_p, f_f (N), the six cumulative volumes (m³), the effective
#: supply pressure (Pa) and the sub-step count of the last step.
HS_FIELDS: tuple[str, ...] = STATE_FIELDS + (
    "force_output_n", "force_pressure_n", "force_friction_n", "volume_orifice_a_m3", "volume_orifice_b_m3",
    "volume_leakage_a_m3", "volume_leakage_b_m3", "volume_limit_a_m3", "volume_limit_b_m3",
    "supply_pressure_effective_pa", "substeps",
)
(H_P_A, H_P_B, H_XV, H_VV, H_Z, H_XF, H_Y, H_F_C, H_F_P, H_F_F, H_VOL_OA, H_VOL_OB, H_VOL_LA, H_VOL_LB,
 H_VOL_CA, H_VOL_CB, H_P_S_EFF, H_SUBSTEPS) = range(len(HS_FIELDS))

#: Layout of the actuator vector ``prm`` of :func:`actuator_vector` (units in the names; flags 1.0/0.0).
ACTUATOR_VECTOR_FIELDS: tuple[str, ...] = (
    "area_a_m2", "area_b_m2", "stroke_m", "dead_volume_a_m3", "volume_b_at_x0_m3", "bulk_modulus_pa",
    "supply_pressure_pa", "return_pressure_pa", "relief_pressure_pa", "cavitation_pressure_pa",
    "pump_flow_limit_m3_per_s", "pump_flow_limit_squared_m6_per_s2", "p_edge_span_pa", "c_p1", "c_n1", "c_p2",
    "c_n2", "command_limit_v", "spool_dynamics", "valve_leakage_m3_per_s_pa", "piston_leakage_m3_per_s_pa",
    "leakage", "entrained_air_fraction", "polytropic_index", "cavitation_pressure_abs_pa",
    "inv_spool_substep_per_v", "max_substeps", "min_substeps",
)
(A_AREA_A, A_AREA_B, A_STROKE, A_V_A0, A_V_B0, A_BETA, A_P_S, A_P_R, A_P_RELIEF, A_P_FLOOR, A_Q_MAX, A_Q_MAX2,
 A_P_SPAN, A_CP1, A_CN1, A_CP2, A_CN2, A_U_MAX, A_SPOOL, A_C_LV, A_C_LP, A_LEAK, A_AIR, A_POLY, A_P_CAV_ABS,
 A_INV_THR, A_N_MAX, A_N_MIN) = range(len(ACTUATOR_VECTOR_FIELDS))

_INF = math.inf


def actuator_vector(params: HydraulicsParams, spool_substep_v: float = 1.0, max_substeps: int = 8,
                    min_substeps: int = 1) -> tuple[float, ...]:
    """The actuator vector ``prm`` (:data:`ACTUATOR_VECTOR_FIELDS`) of ``params`` and the sub-step options.

    ``volume_b_at_x0_m3`` is V_b0 + A_b l_0 (V_b = that - A_b x);
    ``p_edge_span_pa`` = p_s - p_floor, the largest pressure drop a P-edge
    can see (the pump limit can bind only where g² · span > Q_max²).
    """
    cyl, sup, flu, val = params.cylinder, params.supply, params.fluid, params.valve
    q_max = sup.pump_flow_limit_m3_per_s
    return (
        cyl.piston_area_a_m2, cyl.piston_area_b_m2, cyl.stroke_m, cyl.dead_volume_a_m3,
        cyl.dead_volume_b_m3 + cyl.piston_area_b_m2 * cyl.stroke_m, flu.bulk_modulus_pa,
        sup.supply_pressure_pa, sup.return_pressure_pa, sup.relief_pressure_pa, flu.cavitation_pressure_pa,
        q_max, q_max * q_max, sup.supply_pressure_pa - flu.cavitation_pressure_pa,
        val.c_p1, val.c_n1, val.c_p2, val.c_n2, val.command_limit_v, 1.0 if val.spool_dynamics else 0.0,
        val.valve_leakage_m3_per_s_pa, cyl.piston_leakage_m3_per_s_pa,
        1.0 if (val.valve_leakage_m3_per_s_pa > 0.0 or cyl.piston_leakage_m3_per_s_pa > 0.0) else 0.0,
        flu.entrained_air_fraction, flu.polytropic_index, flu.cavitation_pressure_abs_pa,
        1.0 / spool_substep_v, float(max_substeps), float(min_substeps),
    )


def step_table(params: HydraulicsParams, dt_s: float, max_substeps: int) -> tuple[tuple[float, ...], ...]:
    """The per-step coefficients :func:`actuator_update` reads for a step of ``dt_s``.

    Row n (1 ≤ n ≤ ``max_substeps``): the nine coefficients of
    :func:`hydraulics.valve.spool_transition` over dt/n (zeros with spool
    dynamics off), then the speed filter's decay exp(-rate dt) over the
    whole step (eq. 5.127).  Row 0 is unused.  A matrix exponential per
    row: computed once per step size.
    """
    val = params.valve
    decay = exp(-params.friction.speed_filter_rate_per_s * dt_s)
    rows = [(0.0,) * 10]
    for n in range(1, max_substeps + 1):
        h = dt_s / n if n > 1 else dt_s
        sp = spool_transition(val.spool_omega_rad_s, val.spool_damping_ratio, h) if val.spool_dynamics \
            else (0.0,) * 9
        rows.append(tuple(sp) + (decay,))
    return tuple(rows)


@jitable
def chamber_volumes(x_m: float, stroke_m: float, dead_volume_a_m3: float, area_a_m2: float,
                    volume_b_at_x0_m3: float, area_b_m2: float) -> tuple[float, float]:
    """(V_a, V_b) (m³) at piston position ``x_m`` clipped to [0, stroke]: V_a0 + A_a x, (V_b0 + A_b l_0) - A_b x."""
    x = 0.0 if x_m < 0.0 else (stroke_m if x_m > stroke_m else x_m)
    return dead_volume_a_m3 + area_a_m2 * x, volume_b_at_x0_m3 - area_b_m2 * x


@jitable
def actuator_update(prm, fv, table, hs, u_v: float, x_m: float, xdot_m_s: float, dt_s: float) -> float:
    """Advance the actuator's state vector ``hs`` by one physics step in place; return f_c (N).

    The integration of the module docstring (steps 1-5), as
    :meth:`HydraulicActuator.step` runs it (which checks the arguments:
    this function expects finite x, ẋ, a non-NaN u and dt > 0).

    Parameters
    ----------
    prm : float sequence
        :func:`actuator_vector`.
    fv : float sequence
        :func:`hydraulics.friction.friction_vector`.
    table : rows of float sequences
        :func:`step_table` for ``dt_s``.
    hs : mutable float sequence
        State vector (:data:`HS_FIELDS`): the states are advanced, f_c, f_p,
        f_f, the effective supply pressure and the sub-step count replaced,
        and the fluid volumes that entered each chamber during the step
        (through the orifice, the leakages and the pressure limits:
        cavitation refill > 0, relief spill < 0) added to the counters.
    u_v, x_m, xdot_m_s, dt_s : float
        Valve command (V, saturated here), piston position at the start of
        the step (m), piston velocity (m/s), step (s).
    """
    area_a = prm[A_AREA_A]
    area_b = prm[A_AREA_B]
    stroke = prm[A_STROKE]
    beta = prm[A_BETA]
    p_s = prm[A_P_S]
    p_r = prm[A_P_R]
    p_relief = prm[A_P_RELIEF]
    p_floor = prm[A_P_FLOOR]
    q_max = prm[A_Q_MAX]
    q_max2 = prm[A_Q_MAX2]
    p_span = prm[A_P_SPAN]
    cp1 = prm[A_CP1]
    cn1 = prm[A_CN1]
    cp2 = prm[A_CP2]
    cn2 = prm[A_CN2]
    u_max = prm[A_U_MAX]
    spool = prm[A_SPOOL] != 0.0
    c_lv = prm[A_C_LV]
    c_lp = prm[A_C_LP]
    leak = prm[A_LEAK] != 0.0
    air_fraction = prm[A_AIR]
    air = air_fraction > 0.0
    n_pass = 2 if air else 1  # predictor-corrector for a pressure-dependent β
    n_max = int(prm[A_N_MAX])
    n_min = int(prm[A_N_MIN])
    u = saturate(u_v, u_max)
    p_a = hs[H_P_A]
    p_b = hs[H_P_B]
    xv = hs[H_XV]
    vv = hs[H_VV]
    # Chamber geometry: x clipped to the stroke, linear over the step.
    xc0 = 0.0 if x_m < 0.0 else (stroke if x_m > stroke else x_m)
    x1 = x_m + xdot_m_s * dt_s
    xc1 = 0.0 if x1 < 0.0 else (stroke if x1 > stroke else x1)
    vel = (xc1 - xc0) / dt_s
    # Sub-step count from the spool travel over the step.
    c = table[1]
    n = n_min
    if spool:
        dxv = advance_spool(c, xv, vv, u)[1] - xv
        if dxv < 0.0:
            dxv = -dxv
        m = 1 + int(dxv * prm[A_INV_THR])
        if m > n:
            n = m if m < n_max else n_max
    if n > 1:
        h = dt_s / n
        c = table[n]
    else:
        h = dt_s
    vol_oa = vol_ob = vol_la = vol_lb = vol_ca = vol_cb = 0.0
    q_disp_a = -area_a * vel
    q_disp_b = area_b * vel
    p_s_eff = p_s
    for i in range(n):
        if spool:
            xm, xv, vv = advance_spool(c, xv, vv, u)
            xm = saturate(xm, u_max)
        else:
            xm = u
            xv = u
        q_a = q_disp_a
        q_b = q_disp_b
        if leak:
            la = edge_leakage_flow(p_a, p_s, p_r, c_lv) - c_lp * (p_a - p_b)
            lb = edge_leakage_flow(p_b, p_s, p_r, c_lv) + c_lp * (p_a - p_b)
            q_a += la
            q_b += lb
            vol_la += la * h
            vol_lb += lb * h
        v_a, v_b = chamber_volumes(xc0 + vel * (i + 0.5) * h, stroke, prm[A_V_A0], area_a, prm[A_V_B0], area_b)
        g_a, port_a, g_b, port_b = valve_edges(xm, p_s, p_r, cp1, cn1, cp2, cn2)
        pa1 = p_a
        pb1 = p_b
        r_a = r_b = 0.0
        lim_a = lim_b = -1.0
        for _ in range(n_pass):
            if air:  # β_e at the mean pressure of the predicted interval (2nd pass)
                r_a = bulk_modulus_pa(0.5 * (p_a + pa1), beta, air_fraction, prm[A_POLY], prm[A_P_CAV_ABS]) / v_a
                r_b = bulk_modulus_pa(0.5 * (p_b + pb1), beta, air_fraction, prm[A_POLY], prm[A_P_CAV_ABS]) / v_b
            else:
                r_a = beta / v_a
                r_b = beta / v_b
            lim_a = lim_b = -1.0
            if xm > 0.0 and g_a * g_a * p_span > q_max2:  # the pump limit can bind (never by default)
                pa1 = advance_chamber_pressure_flow_limited(p_a, p_s, g_a, q_a, r_a, h, q_max)
                lim = q_max / g_a
                lim_a = lim * lim
            else:
                pa1 = advance_chamber_pressure(p_a, port_a, g_a, q_a, r_a, h)
            if xm < 0.0 and g_b * g_b * p_span > q_max2:
                pb1 = advance_chamber_pressure_flow_limited(p_b, p_s, g_b, q_b, r_b, h, q_max)
                lim = q_max / g_b
                lim_b = lim * lim
            else:
                pb1 = advance_chamber_pressure(p_b, port_b, g_b, q_b, r_b, h)
        vol_oa += (pa1 - p_a) / r_a - q_a * h
        vol_ob += (pb1 - p_b) / r_b - q_b * h
        pa1, dv_a = limit_chamber_pressure(pa1, r_a, p_floor, p_relief)
        pb1, dv_b = limit_chamber_pressure(pb1, r_b, p_floor, p_relief)
        vol_ca += dv_a
        vol_cb += dv_b
        p_a = pa1
        p_b = pb1
        if lim_a >= 0.0:  # supply pressure at the valve sags while the pump limits
            p_s_eff = p_a + lim_a if p_s - p_a > lim_a else p_s
        elif lim_b >= 0.0:
            p_s_eff = p_b + lim_b if p_s - p_b > lim_b else p_s
        else:
            p_s_eff = p_s
    if spool and -1e-12 < xv - u < 1e-12 and -1e-9 < vv < 1e-9:
        xv = u  # settled: snap (keeps a held spool out of subnormal floats)
        vv = 0.0
    # Friction states, exact for constant xdot (eq. 5.122, 5.127) and the presliding contact.
    z_ss = fv[F_Z_SS]
    dx = xdot_m_s * dt_s
    z = bristle_deflection_after(hs[H_Z], dx * fv[F_INV_Z_SS], z_ss)
    xf = filtered_speed_after(hs[H_XF], xdot_m_s, c[9])
    axd = xdot_m_s if xdot_m_s >= 0.0 else -xdot_m_s
    if -1e-15 < xf - axd < 1e-15:
        xf = axd  # settled: snap
    y = presliding_deflection_after(hs[H_Y], dx, z_ss)
    # Forces (eq. 5.140, 5.125-5.128) with the plant presliding branch.
    f_p = area_a * p_a - area_b * p_b
    f_f = plant_friction_n(fv, z, y, xdot_m_s, xf)
    f_c = f_p - f_f
    hs[H_P_A] = p_a
    hs[H_P_B] = p_b
    hs[H_XV] = xv
    hs[H_VV] = vv
    hs[H_Z] = z
    hs[H_XF] = xf
    hs[H_Y] = y
    hs[H_F_C] = f_c
    hs[H_F_P] = f_p
    hs[H_F_F] = f_f
    hs[H_VOL_OA] += vol_oa
    hs[H_VOL_OB] += vol_ob
    hs[H_VOL_LA] += vol_la
    hs[H_VOL_LB] += vol_lb
    hs[H_VOL_CA] += vol_ca
    hs[H_VOL_CB] += vol_cb
    hs[H_P_S_EFF] = p_s_eff
    hs[H_SUBSTEPS] = n
    return f_c


@jitable
def actuator_step_state(prm, fv, table, hs, p_a_pa, p_b_pa, spool_position_v, spool_velocity_v_per_s, bristle_z_m,
                        xdot_filtered_m_s, presliding_deflection_m, u_v, x_m, xdot_m_s, dt_s):
    """:func:`actuator_update` on the state given as floats (``hs``: scratch): the new state and f_c, 8 floats."""
    hs[H_P_A] = p_a_pa
    hs[H_P_B] = p_b_pa
    hs[H_XV] = spool_position_v
    hs[H_VV] = spool_velocity_v_per_s
    hs[H_Z] = bristle_z_m
    hs[H_XF] = xdot_filtered_m_s
    hs[H_Y] = presliding_deflection_m
    f_c = actuator_update(prm, fv, table, hs, u_v, x_m, xdot_m_s, dt_s)
    return hs[H_P_A], hs[H_P_B], hs[H_XV], hs[H_VV], hs[H_Z], hs[H_XF], hs[H_Y], f_c


class _Core:
    """The step of one parameter set: :func:`actuator_update` compiled or interpreted, its vectors, its tables.

    ``compiled``: numba's dispatchers and float64 arrays; otherwise the plain
    functions on tuples and lists (the interpreted path indexes those faster
    than arrays).  The numbers are the same either way.
    """

    __slots__ = ("compiled", "update", "step_state", "prm", "fv", "tables", "_params", "_max_substeps")

    def __init__(self, params: HydraulicsParams, spool_substep_v: float, max_substeps: int, min_substeps: int,
                 compiled: bool) -> None:
        prm = actuator_vector(params, spool_substep_v, max_substeps, min_substeps)
        fv = friction_vector(params.friction)
        self.compiled = compiled
        if compiled:
            from hydraulics.compiled import jit

            self.update = jit(actuator_update)
            self.step_state = jit(actuator_step_state)
            self.prm = np.array(prm, dtype=np.float64)
            self.fv = np.array(fv, dtype=np.float64)
        else:
            self.update = actuator_update
            self.step_state = actuator_step_state
            self.prm = prm
            self.fv = fv
        self.tables: dict = {}
        self._params = params
        self._max_substeps = max_substeps

    def new_state(self):
        """A zero state vector (:data:`HS_FIELDS`) of the kind this core's functions take."""
        n = len(HS_FIELDS)
        return np.zeros(n) if self.compiled else [0.0] * n

    def table(self, dt_s: float):
        """:func:`step_table` for ``dt_s`` (cached; 256 step sizes at most)."""
        table = self.tables.get(dt_s)
        if table is None:
            table = step_table(self._params, dt_s, self._max_substeps)
            if self.compiled:
                table = np.array(table, dtype=np.float64)
            if len(self.tables) > 256:
                self.tables.clear()
            self.tables[dt_s] = table
        return table


def _select_core(params: HydraulicsParams, spool_substep_v: float, max_substeps: int, min_substeps: int,
                 compiled: bool | None) -> _Core:
    """The step of ``params``: compiled where numba is available (``compiled`` None or True), else interpreted."""
    if compiled not in (None, True, False):
        raise ValueError(f"compiled must be None, True or False, got {compiled!r}")
    if compiled is not False:
        from hydraulics.compiled import available

        if available():
            return _Core(params, spool_substep_v, max_substeps, min_substeps, True)
        if compiled:
            raise ValueError("compiled=True: numba is not installed (or NUMBA_DISABLE_JIT is set)")
    return _Core(params, spool_substep_v, max_substeps, min_substeps, False)


def _check_step(u_v: float, x_m: float, xdot_m_s: float, dt_s: float) -> None:
    if not (0.0 < dt_s < _INF and -_INF < x_m < _INF and -_INF < xdot_m_s < _INF and u_v == u_v):
        raise ValueError(
            f"step needs finite x, xdot, a non-NaN u and dt > 0; got u={u_v!r}, x={x_m!r}, "
            f"xdot={xdot_m_s!r}, dt={dt_s!r}"
        )


def _field(index: int, doc: str) -> property:
    def get(self) -> float:
        return float(self._hs[index])

    def set(self, value: float) -> None:
        self._hs[index] = float(value)

    return property(get, set, doc=doc)


def _check_options(spool_substep_v: float, max_substeps: int, min_substeps: int) -> None:
    if not (isinstance(spool_substep_v, (int, float)) and math.isfinite(spool_substep_v)
            and spool_substep_v > 0.0):
        raise ValueError(f"spool_substep_v must be a finite number > 0, got {spool_substep_v!r}")
    for name, value in (("max_substeps", max_substeps), ("min_substeps", min_substeps)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    if min_substeps > max_substeps:
        raise ValueError(
            f"min_substeps ({min_substeps!r}) must not exceed max_substeps ({max_substeps!r})"
        )


class HydraulicActuator:
    """Valve-controlled Ø35/25-300 cylinder with friction: the plant's hydraulics.

    Parameters
    ----------
    params : HydraulicsParams
        Model parameters (thesis defaults).
    p_a_pa, p_b_pa : float, optional
        Initial chamber pressures (Pa gauge); default p_r (vented).
    spool_substep_v : float
        Spool travel per sub-step (V) above which a step is split, 1.0.
    max_substeps, min_substeps : int
        Bounds of the sub-step count per physics step (8, 1).  With the
        entrained-air bulk-modulus model β_e(p) is frozen per sub-step at the
        mean of a predicted interval (predictor-corrector); raising
        ``min_substeps`` to 4 tightens it further (bang-bang near both ends:
        0.15 % of p_s with 1, 0.006 % with 4, for α₀ = 0.5 %).
    compiled : bool or None
        Run each step with :func:`actuator_update` compiled by numba
        (:func:`hydraulics.compiled.jit`: the same source, the same floats
        bit for bit, several times faster per step) instead of interpreted.
        ``None`` (default): where numba is installed; ``True``: required
        (``ValueError`` otherwise); ``False``: interpreted.

    Attributes
    ----------
    p_a_pa, p_b_pa : float
        Chamber pressures (Pa gauge).
    spool_position_v, spool_velocity_v_per_s : float
        Spool state (V, V/s); with spool dynamics off the position is the
        last saturated command.
    bristle_z_m, xdot_filtered_m_s : float
        Friction states z (eq. 5.122) and x̃ (eq. 5.127).
    presliding_deflection_m : float
        Deflection y of the plant's elastic-plastic presliding contact
        (|y| ≤ z_ss), see :mod:`hydraulics.friction`.
    force_output_n, force_pressure_n, force_friction_n : float
        f_c, f_p, f_f after the last step (N).
    supply_pressure_effective_pa : float
        Supply pressure at the valve in the last sub-step (p_s unless the
        pump flow limit binds).
    volume_orifice_a_m3, volume_orifice_b_m3, volume_leakage_a_m3,
    volume_leakage_b_m3, volume_limit_a_m3, volume_limit_b_m3 : float
        Cumulative fluid volume that entered each chamber through the valve
        orifice, the leakages and the pressure limits (cavitation refill > 0,
        relief spill < 0) since the last :meth:`reset` (m³).
    substeps : int
        Sub-steps used by the last step.

    Notes
    -----
    The attributes above are views of one state vector (layout
    :data:`HS_FIELDS`; a float64 array for the compiled step, a list for the
    interpreted one) that :func:`actuator_update` advances in place; a
    plant's own compiled loop may advance the same vector.
    """

    __slots__ = ("params", "_core", "_hs")

    p_a_pa = _field(H_P_A, "Chamber pressure p_a (Pa gauge).")
    p_b_pa = _field(H_P_B, "Chamber pressure p_b (Pa gauge).")
    spool_position_v = _field(H_XV, "Spool position x_v (V).")
    spool_velocity_v_per_s = _field(H_VV, "Spool velocity (V/s).")
    bristle_z_m = _field(H_Z, "Bristle deflection z (m), eq. 5.122.")
    xdot_filtered_m_s = _field(H_XF, "Filtered speed x̃ (m/s), eq. 5.127.")
    presliding_deflection_m = _field(H_Y, "Presliding deflection y (m), |y| ≤ z_ss.")
    force_output_n = _field(H_F_C, "f_c after the last step (N).")
    force_pressure_n = _field(H_F_P, "f_p after the last step (N).")
    force_friction_n = _field(H_F_F, "f_f after the last step (N).")
    volume_orifice_a_m3 = _field(H_VOL_OA, "Volume into chamber A through the orifice (m³).")
    volume_orifice_b_m3 = _field(H_VOL_OB, "Volume into chamber B through the orifice (m³).")
    volume_leakage_a_m3 = _field(H_VOL_LA, "Volume into chamber A through the leakages (m³).")
    volume_leakage_b_m3 = _field(H_VOL_LB, "Volume into chamber B through the leakages (m³).")
    volume_limit_a_m3 = _field(H_VOL_CA, "Volume into chamber A through the pressure limits (m³).")
    volume_limit_b_m3 = _field(H_VOL_CB, "Volume into chamber B through the pressure limits (m³).")
    supply_pressure_effective_pa = _field(H_P_S_EFF, "Supply pressure at the valve in the last sub-step (Pa).")

    @property
    def substeps(self) -> int:
        """Sub-steps used by the last step."""
        return int(self._hs[H_SUBSTEPS])

    @substeps.setter
    def substeps(self, value: int) -> None:
        self._hs[H_SUBSTEPS] = int(value)

    def __init__(
        self,
        params: HydraulicsParams | None = None,
        *,
        p_a_pa: float | None = None,
        p_b_pa: float | None = None,
        spool_substep_v: float = 1.0,
        max_substeps: int = 8,
        min_substeps: int = 1,
        compiled: bool | None = None,
    ) -> None:
        if params is None:
            params = HydraulicsParams()
        if not isinstance(params, HydraulicsParams):
            raise ValueError(f"params must be a HydraulicsParams, got {params!r}")
        _check_options(spool_substep_v, max_substeps, min_substeps)
        self.params = params
        self._core = _select_core(params, float(spool_substep_v), max_substeps, min_substeps, compiled)
        self._hs = self._core.new_state()
        self.reset(p_a_pa=p_a_pa, p_b_pa=p_b_pa)

    @property
    def compiled(self) -> bool:
        """Whether the steps run compiled (see the ``compiled`` parameter)."""
        return self._core.compiled

    def reset(
        self,
        *,
        p_a_pa: float | None = None,
        p_b_pa: float | None = None,
        spool_position_v: float = 0.0,
        bristle_z_m: float = 0.0,
        xdot_filtered_m_s: float = 0.0,
        presliding_deflection_m: float = 0.0,
    ) -> None:
        """Set the state (spool at rest) and zero the volume counters.

        Raises
        ------
        ValueError
            If a pressure is outside [cavitation floor, relief pressure] or a
            value is not finite (x̃ must be ≥ 0).
        """
        par = self.params
        lo, hi = par.fluid.cavitation_pressure_pa, par.supply.relief_pressure_pa
        values = {}
        for name, value, default in (("p_a_pa", p_a_pa, par.supply.return_pressure_pa),
                                     ("p_b_pa", p_b_pa, par.supply.return_pressure_pa)):
            v = default if value is None else value
            if not (isinstance(v, (int, float)) and lo <= v <= hi):
                raise ValueError(f"{name} must be a pressure in [{lo}, {hi}] Pa, got {v!r}")
            values[name] = float(v)
        for name, v in (("spool_position_v", spool_position_v), ("bristle_z_m", bristle_z_m),
                        ("xdot_filtered_m_s", xdot_filtered_m_s),
                        ("presliding_deflection_m", presliding_deflection_m)):
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ValueError(f"{name} must be finite, got {v!r}")
        if xdot_filtered_m_s < 0.0:
            raise ValueError(f"xdot_filtered_m_s must be >= 0, got {xdot_filtered_m_s!r}")
        z_ss = par.friction.z_ss_m
        if not -z_ss <= presliding_deflection_m <= z_ss:
            raise ValueError(
                f"presliding_deflection_m must be in [-z_ss, z_ss] = [{-z_ss}, {z_ss}], "
                f"got {presliding_deflection_m!r}"
            )
        self.p_a_pa = values["p_a_pa"]
        self.p_b_pa = values["p_b_pa"]
        self.spool_position_v = float(spool_position_v)
        self.spool_velocity_v_per_s = 0.0
        self.bristle_z_m = float(bristle_z_m)
        self.xdot_filtered_m_s = float(xdot_filtered_m_s)
        self.presliding_deflection_m = float(presliding_deflection_m)
        self.force_pressure_n = (par.cylinder.piston_area_a_m2 * self.p_a_pa
                                 - par.cylinder.piston_area_b_m2 * self.p_b_pa)  # eq. 5.140
        self.force_friction_n = _friction_now(par, self)
        self.force_output_n = self.force_pressure_n - self.force_friction_n
        self.supply_pressure_effective_pa = par.supply.supply_pressure_pa
        self.volume_orifice_a_m3 = self.volume_orifice_b_m3 = 0.0
        self.volume_leakage_a_m3 = self.volume_leakage_b_m3 = 0.0
        self.volume_limit_a_m3 = self.volume_limit_b_m3 = 0.0
        self.substeps = 0

    def step(self, u_v: float, x_m: float, xdot_m_s: float, dt_s: float) -> float:
        """Advance the hydraulics by one physics step and return the cylinder force f_c (N).

        Coupling contract (one-step lag): the simulation loop reads the
        piston position x and velocity ẋ of the slide joint at the start of
        the physics step, calls ``step(u, x, ẋ, dt)``, which advances p_a,
        p_b, the spool, z and x̃ over [t, t + dt] treating x as linear in
        time with the constant velocity ẋ (x(t + τ) = x + ẋ τ), and applies
        the returned f_c = f_p - f_f (eq. 5.128, 5.140) to the slide actuator
        during the *next* physics step.  The force therefore lags the
        mechanical state by one step; f_c > 0 extends the cylinder.

        The chamber volumes follow the x passed in at each step.  If it
        differs from the previous step's x + ẋ dt (with MuJoCo's
        semi-implicit Euler by (ẋ_{k+1} - ẋ_k) dt), that difference is not
        booked as compression; the pressure error this makes is bounded by
        β A |Δẋ| dt / V and does not accumulate (the differences telescope).

        Parameters
        ----------
        u_v : float
            Valve command (V), saturated at ±10 V; held over the step.
        x_m : float
            Piston position at the start of the step, 0 = fully retracted
            (m).  Values outside [0, stroke] are allowed (clipped for the
            chamber volumes).
        xdot_m_s : float
            Piston velocity (m/s), > 0 extending.
        dt_s : float
            Physics step (s), typically 0.5-2 ms; any dt > 0 works.

        Returns
        -------
        float
            f_c (N) at the end of the step.

        Raises
        ------
        ValueError
            If dt ≤ 0, x or ẋ is not finite, or u is NaN.
        """
        if not (0.0 < dt_s < _INF and -_INF < x_m < _INF and -_INF < xdot_m_s < _INF and u_v == u_v):
            _check_step(u_v, x_m, xdot_m_s, dt_s)  # raises
        core = self._core
        table = core.tables.get(dt_s)
        if table is None:
            table = core.table(dt_s)
        return core.update(core.prm, core.fv, table, self._hs, float(u_v), float(x_m), float(xdot_m_s),
                           float(dt_s))

    @property
    def state(self) -> tuple[float, ...]:
        """The state tuple in :data:`STATE_FIELDS` order."""
        return (self.p_a_pa, self.p_b_pa, self.spool_position_v, self.spool_velocity_v_per_s,
                self.bristle_z_m, self.xdot_filtered_m_s, self.presliding_deflection_m)

    def chamber_volumes_m3(self, x_m: float) -> tuple[float, float]:
        """(V_a, V_b) at piston position ``x_m`` (clipped to the stroke) (m³)."""
        return chamber_volumes_m3(self.params, x_m)

    def hydraulic_stiffness_n_per_m(self, x_m: float) -> float:
        """Oil-column stiffness β (A_a²/V_a + A_b²/V_b) at ``x_m`` (N/m).

        With the one-step force lag of the coupling, an explicit loop needs
        roughly dt < 1 / sqrt(k / m_eff) (m_eff: mass seen at the piston).
        """
        par = self.params
        v_a, v_b = chamber_volumes_m3(par, x_m)
        a_a, a_b = par.cylinder.piston_area_a_m2, par.cylinder.piston_area_b_m2
        beta_a = effective_bulk_modulus(self.p_a_pa, par.fluid)
        beta_b = effective_bulk_modulus(self.p_b_pa, par.fluid)
        return beta_a * a_a * a_a / v_a + beta_b * a_b * a_b / v_b


def _friction_now(params: HydraulicsParams, act: HydraulicActuator) -> float:
    # Friction of the current state at rest (used by reset for a consistent f_c).
    return plant_friction_force(act.bristle_z_m, act.presliding_deflection_m, 0.0,
                                act.xdot_filtered_m_s, params.friction)


def chamber_volumes_m3(params: HydraulicsParams, x_m: float) -> tuple[float, float]:
    """(V_a, V_b) = (V_a0 + A_a x, V_b0 + A_b (l_0 - x)), x clipped to [0, l_0] (m³): :func:`chamber_volumes`."""
    prm = actuator_vector(params)
    return chamber_volumes(float(x_m), prm[A_STROKE], prm[A_V_A0], prm[A_AREA_A], prm[A_V_B0], prm[A_AREA_B])


def make_step_function(
    params: HydraulicsParams | None = None,
    *,
    spool_substep_v: float = 1.0,
    max_substeps: int = 8,
    min_substeps: int = 1,
    compiled: bool | None = None,
):
    """Pure-function form of :meth:`HydraulicActuator.step`.

    Returns ``step(state, u, x, xdot, dt) -> (new_state, f_c)`` where
    ``state`` is a tuple in :data:`STATE_FIELDS` order.  The same update,
    the same results as the class (:func:`actuator_step_state`;
    ``compiled`` as there); no volume bookkeeping is kept.
    """
    if params is None:
        params = HydraulicsParams()
    if not isinstance(params, HydraulicsParams):
        raise ValueError(f"params must be a HydraulicsParams, got {params!r}")
    _check_options(spool_substep_v, max_substeps, min_substeps)
    core = _select_core(params, float(spool_substep_v), max_substeps, min_substeps, compiled)
    scratch = core.new_state()
    fn, prm, fv, tables = core.step_state, core.prm, core.fv, core.tables

    def step(state, u, x, xdot, dt):
        if not (0.0 < dt < _INF and -_INF < x < _INF and -_INF < xdot < _INF and u == u):
            _check_step(u, x, xdot, dt)  # raises
        table = tables.get(dt)
        if table is None:
            table = core.table(dt)
        r = fn(prm, fv, table, scratch, float(state[0]), float(state[1]), float(state[2]), float(state[3]),
               float(state[4]), float(state[5]), float(state[6]), float(u), float(x), float(xdot), float(dt))
        return r[:7], r[7]

    return step
