"""The valve-controlled cylinder as one object: state in, force out, once per physics step.

:class:`HydraulicActuator` holds the hydraulic state (p_a, p_b, spool
position and velocity, bristle deflection z, filtered speed x̃) in
``__slots__`` and advances it with :meth:`HydraulicActuator.step`; the same
update is available as a pure function on a tuple from
:func:`make_step_function`.  Both run the same closure
(:func:`_build_core`), plain floats and :mod:`math` only, or its numba
copy (:mod:`hydraulics.compiled`, the same floats bit for bit) where numba
is installed.

Integration inside one physics step ``dt`` (x linear in time, ẋ constant):

1. The spool is advanced with the exact discrete solution of its
   second-order equation (:func:`hydraulics.valve.spool_transition`), which
   also gives the exact mean spool position over an interval.  If the spool
   moves by more than ``spool_substep_v`` volts in the step (a command
   jump), the step is split into up to ``max_substeps`` equal sub-steps.
2. In each sub-step every chamber is advanced with the exact solution of its
   pressure equation (eq. 5.138 / 5.139 with the orifice law 5.136 / 5.137)
   for coefficients frozen at the sub-step: mean spool position, volume at
   the sub-step midpoint, leakage at the start, β_e at the mean pressure
   (predictor-corrector, only with the entrained-air model)
   (:func:`hydraulics.chamber.advance_chamber_pressure`; the P-edge that the
   pump flow limit can throttle uses
   :func:`~hydraulics.chamber.advance_chamber_pressure_flow_limited`).  This
   is exact at Δp = 0 and unconditionally stable however small the chamber
   volume.
3. The pressure is then limited to [cavitation floor, relief pressure]; the
   volume that the limit adds or spills is booked.
4. z (eq. 5.122), x̃ (eq. 5.127) and the plant's presliding deflection y
   are advanced exactly for the constant ẋ.
5. f_p = A_a p_a - A_b p_b (eq. 5.140) and f_c = f_p - f_f (eq. 5.128) with
   the plant friction of :func:`hydraulics.friction.plant_friction_force`
   at the end-of-step state.

Chamber volumes: V_a = V_a0 + A_a x, V_b = V_b0 + A_b (l_0 - x), with x
clipped to [0, stroke] (the cylinder cannot be shorter or longer than its
end stops; a MuJoCo end stop that lets x overshoot by a little does not
change the volumes, and the chamber sees the clipped motion).
"""

from __future__ import annotations

import math
from math import exp, expm1, log1p, sqrt

from hydraulics.chamber import (
    _G_CLOSED,
    _NEWTON_MAX_ITER,
    _NEWTON_RTOL,
    advance_chamber_pressure_flow_limited,
    effective_bulk_modulus,
)
from hydraulics.friction import plant_friction_force
from hydraulics.params import HydraulicsParams
from hydraulics.valve import spool_transition

__all__ = ["HydraulicActuator", "make_step_function", "STATE_FIELDS"]

#: Order of the state tuple used by :func:`make_step_function`.
STATE_FIELDS: tuple[str, ...] = (
    "p_a_pa", "p_b_pa", "spool_position_v", "spool_velocity_v_per_s", "bristle_z_m",
    "xdot_filtered_m_s", "presliding_deflection_m",
)

_INF = math.inf


def _build_core(params: HydraulicsParams, spool_substep_v: float, max_substeps: int,
                min_substeps: int):
    """Return the closure advancing the whole hydraulic state by one step.

    ``core(p_a, p_b, xv, vv, z, xf, y, u, x, xdot, dt)`` returns the tuple
    ``(p_a, p_b, xv, vv, z, xf, y, f_c, f_p, f_f, vol_orifice_a, vol_orifice_b,
    vol_leak_a, vol_leak_b, vol_clamp_a, vol_clamp_b, p_s_eff, n_sub)`` where
    the volumes are the fluid volumes that entered each chamber during the
    step (m³) through the orifice, the leakages and the pressure limits
    (cavitation refill > 0, relief spill < 0).
    """
    cyl, sup, flu, val, fri = (params.cylinder, params.supply, params.fluid, params.valve,
                               params.friction)
    area_a = cyl.piston_area_a_m2
    area_b = cyl.piston_area_b_m2
    stroke = cyl.stroke_m
    v_a0 = cyl.dead_volume_a_m3
    v_b0 = cyl.dead_volume_b_m3 + area_b * stroke  # V_b = v_b0 - A_b x
    beta = flu.bulk_modulus_pa
    air = flu.entrained_air_fraction > 0.0
    p_s = sup.supply_pressure_pa
    p_r = sup.return_pressure_pa
    p_relief = sup.relief_pressure_pa
    p_floor = flu.cavitation_pressure_pa
    q_max = sup.pump_flow_limit_m3_per_s
    q_max2 = q_max * q_max
    p_span = p_s - flu.cavitation_pressure_pa  # largest possible P-edge pressure drop
    cp1, cn1, cp2, cn2 = val.c_p1, val.c_n1, val.c_p2, val.c_n2
    u_max = val.command_limit_v
    spool = val.spool_dynamics
    c_lv = val.valve_leakage_m3_per_s_pa
    c_lp = cyl.piston_leakage_m3_per_s_pa
    leak = c_lv > 0.0 or c_lp > 0.0
    p_sum = p_s + p_r
    z_ss = fri.z_ss_m
    inv_zss = 1.0 / z_ss
    k_cp, k_cn, k_fp, k_fn, k0 = fri.k_cp_n, fri.k_cn_n, fri.k_fp_n, fri.k_fn_n, fri.k0_n
    kv_pos = fri.k_vp_n_s_per_m * fri.phi
    kv_neg = fri.k_vn_n_s_per_m * fri.phi
    delta1 = fri.delta1_s_per_m
    filt_rate = fri.speed_filter_rate_per_s
    omega = val.spool_omega_rad_s
    zeta = val.spool_damping_ratio
    inv_thr = 1.0 / spool_substep_v
    n_max = max_substeps
    n_min = min_substeps
    fluid = flu
    flow_limited = advance_chamber_pressure_flow_limited
    passes = (0, 1) if air else (0,)  # predictor-corrector for a pressure-dependent β
    # Per-(dt, n) cache: spool coefficients and the filter decay.
    cache: dict = {}

    def coefficients(h: float, key):
        c = cache.get(key)
        if c is None:
            if len(cache) > 256:
                cache.clear()
            sp = spool_transition(omega, zeta, h) if spool else (0.0,) * 9
            c = sp + (exp(-filt_rate * key[0]),)
            cache[key] = c
        return c

    def chamber(p0, p_port, g, q, r, h):
        # Exact frozen-coefficient solution, see hydraulics.chamber (inlined copy
        # of advance_chamber_pressure for speed; tests check they agree).
        if g <= _G_CLOSED:
            return p0 + r * q * h
        e0 = p_port - p0
        s0 = sqrt(e0) if e0 >= 0.0 else -sqrt(-e0)
        a0 = s0 if s0 >= 0.0 else -s0
        aq = q if q >= 0.0 else -q
        if g * (a0 + sqrt(r * aq * h)) <= 1e-9 * aq:
            # Valve practically closed (spool within ~1e-9 of null): the orifice
            # flow is negligible next to q and the closed-form balance point
            # -q/g is astronomically far away (cancellation in γ - ln(1+γ));
            # take the explicit update, exact to 1e-9 relative.
            return p0 + r * (q + g * s0) * h
        kh = 0.5 * r * g * h
        s_star = -q / g
        if (s_star if s_star >= 0.0 else -s_star) <= 1e-12 * (a0 + kh):
            if a0 <= kh:
                return p_port
            s1 = s0 - kh if s0 > 0.0 else s0 + kh
            return p_port - s1 * (s1 if s1 >= 0.0 else -s1)
        if s_star > 0.0:
            big_s0, s_bal, sign = s0, s_star, 1.0
        else:
            big_s0, s_bal, sign = -s0, -s_star, -1.0
        tau = kh / s_bal
        if big_s0 >= 0.0:
            alpha = big_s0 / s_bal
            base = big_s0
        else:
            gamma = -big_s0 / s_bal
            tau_c = gamma - log1p(gamma)
            if tau >= tau_c:
                alpha = 0.0
                base = 0.0
                tau -= tau_c
            else:
                # Crossing side: (1+γ)E(y) - y = τ on [0, ln(1+γ)].
                y_c = log1p(gamma)
                y = tau / gamma
                y2 = y_c - sqrt(2.0 * (tau_c - tau))
                if y2 > y:
                    y = y2
                g1 = 1.0 + gamma
                for _ in range(_NEWTON_MAX_ITER):
                    em = -expm1(-y)
                    slope = g1 * (1.0 - em) - 1.0
                    if slope <= 0.0:
                        y = y_c
                        break
                    dy = (g1 * em - y - tau) / slope
                    y -= dy
                    if y > y_c:
                        y = y_c
                        break
                    if (dy if dy >= 0.0 else -dy) <= _NEWTON_RTOL * y:
                        break
                s1 = sign * (big_s0 + (s_bal - big_s0) * -expm1(-y))
                return p_port - s1 * (s1 if s1 >= 0.0 else -s1)
        # Balance side: α E(y) + (y - E(y)) = τ.
        if tau <= 0.0:
            y = 0.0
        else:
            if alpha >= 1.0:
                y = tau / alpha
                y2 = tau + 1.0 - alpha
                if y2 > y:
                    y = y2
            else:
                y = 2.0 * tau / (alpha + sqrt(alpha * alpha + 2.0 * (1.0 - alpha) * tau))
                if y > 1.0:
                    y = tau + 1.0 - alpha
                    if alpha > 0.0 and tau / alpha < y:
                        y = tau / alpha
            for _ in range(_NEWTON_MAX_ITER):
                em = -expm1(-y)
                dy = (alpha * em + (y - em) - tau) / (alpha * (1.0 - em) + em)
                y -= dy
                if (dy if dy >= 0.0 else -dy) <= _NEWTON_RTOL * y:
                    break
        s1 = sign * (base + (s_bal - base) * -expm1(-y))
        return p_port - s1 * (s1 if s1 >= 0.0 else -s1)

    def core(p_a, p_b, xv, vv, z, xf, y, u, x, xdot, dt):
        if not (0.0 < dt < _INF and -_INF < x < _INF and -_INF < xdot < _INF and u == u):
            raise ValueError(
                f"step needs finite x, xdot, a non-NaN u and dt > 0; got u={u!r}, x={x!r}, "
                f"xdot={xdot!r}, dt={dt!r}"
            )
        if u > u_max:
            u = u_max
        elif u < -u_max:
            u = -u_max
        # Chamber geometry: x clipped to the stroke, linear over the step.
        xc0 = 0.0 if x < 0.0 else (stroke if x > stroke else x)
        x1 = x + xdot * dt
        xc1 = 0.0 if x1 < 0.0 else (stroke if x1 > stroke else x1)
        vel = (xc1 - xc0) / dt
        # Sub-step count from the spool travel over the step.
        c = coefficients(dt, (dt, 1))
        n = n_min
        if spool:
            dxv = c[0] * xv + c[1] * vv + c[2] * u - xv
            if dxv < 0.0:
                dxv = -dxv
            m = 1 + int(dxv * inv_thr)
            if m > n:
                n = m if m < n_max else n_max
        if n > 1:
            h = dt / n
            c = coefficients(h, (dt, n))
        else:
            h = dt
        a11, a12, b1, a21, a22, b2, m1, m2, m3 = c[0], c[1], c[2], c[3], c[4], c[5], c[6], \
            c[7], c[8]
        vol_oa = vol_ob = vol_la = vol_lb = vol_ca = vol_cb = 0.0
        q_disp_a = -area_a * vel
        q_disp_b = area_b * vel
        p_s_eff = p_s
        for i in range(n):
            if spool:
                xm = m1 * xv + m2 * vv + m3 * u
                xv, vv = a11 * xv + a12 * vv + b1 * u, a21 * xv + a22 * vv + b2 * u
                if xm > u_max:
                    xm = u_max
                elif xm < -u_max:
                    xm = -u_max
            else:
                xm = u
                xv = u
            xmid = xc0 + vel * (i + 0.5) * h
            q_a = q_disp_a
            q_b = q_disp_b
            if leak:
                la = c_lv * (p_sum - 2.0 * p_a) - c_lp * (p_a - p_b)
                lb = c_lv * (p_sum - 2.0 * p_b) + c_lp * (p_a - p_b)
                q_a += la
                q_b += lb
                vol_la += la * h
                vol_lb += lb * h
            v_a = v_a0 + area_a * xmid
            v_b = v_b0 - area_b * xmid
            pa1, pb1 = p_a, p_b
            for _ in passes:
                if air:  # β_e at the mean pressure of the predicted interval (2nd pass)
                    r_a = effective_bulk_modulus(0.5 * (p_a + pa1), fluid) / v_a
                    r_b = effective_bulk_modulus(0.5 * (p_b + pb1), fluid) / v_b
                else:
                    r_a = beta / v_a
                    r_b = beta / v_b
                lim_a = lim_b = -1.0
                if xm > 0.0:
                    g_a = cp1 * xm
                    g_b = cn2 * xm
                    pb1 = chamber(p_b, p_r, g_b, q_b, r_b, h)
                    if g_a * g_a * p_span > q_max2:  # the pump limit can bind (never by default)
                        pa1 = flow_limited(p_a, p_s, g_a, q_a, r_a, h, q_max)
                        lim = q_max / g_a
                        lim_a = lim * lim
                    else:
                        pa1 = chamber(p_a, p_s, g_a, q_a, r_a, h)
                elif xm < 0.0:
                    g_a = -cn1 * xm
                    g_b = -cp2 * xm
                    pa1 = chamber(p_a, p_r, g_a, q_a, r_a, h)
                    if g_b * g_b * p_span > q_max2:
                        pb1 = flow_limited(p_b, p_s, g_b, q_b, r_b, h, q_max)
                        lim = q_max / g_b
                        lim_b = lim * lim
                    else:
                        pb1 = chamber(p_b, p_s, g_b, q_b, r_b, h)
                else:
                    pa1 = p_a + r_a * q_a * h
                    pb1 = p_b + r_b * q_b * h
            vol_oa += (pa1 - p_a) / r_a - q_a * h
            vol_ob += (pb1 - p_b) / r_b - q_b * h
            if pa1 > p_relief:
                vol_ca -= (pa1 - p_relief) / r_a
                pa1 = p_relief
            elif pa1 < p_floor:
                vol_ca += (p_floor - pa1) / r_a
                pa1 = p_floor
            if pb1 > p_relief:
                vol_cb -= (pb1 - p_relief) / r_b
                pb1 = p_relief
            elif pb1 < p_floor:
                vol_cb += (p_floor - pb1) / r_b
                pb1 = p_floor
            p_a = pa1
            p_b = pb1
            if lim_a >= 0.0:  # supply pressure at the valve sags while the pump limits
                p_s_eff = p_a + lim_a if p_s - p_a > lim_a else p_s
            elif lim_b >= 0.0:
                p_s_eff = p_b + lim_b if p_s - p_b > lim_b else p_s
            else:
                p_s_eff = p_s
        if spool and -1e-12 < xv - u < 1e-12 and -1e-9 < vv < 1e-9:
            xv, vv = u, 0.0  # settled: snap (keeps a held spool out of subnormal floats)
        # Friction states, exact for constant xdot (eq. 5.122, 5.127).
        dx = xdot * dt
        if dx > 0.0:
            z = z_ss + (z - z_ss) * exp(-dx * inv_zss)
        elif dx < 0.0:
            z = -z_ss + (z + z_ss) * exp(dx * inv_zss)
        axd = xdot if xdot >= 0.0 else -xdot
        xf = axd + (xf - axd) * c[9]
        if -1e-15 < xf - axd < 1e-15:
            xf = axd
        y += dx
        if y > z_ss:
            y = z_ss
        elif y < -z_ss:
            y = -z_ss
        # Forces (eq. 5.140, 5.125-5.128) with the plant presliding branch.
        f_p = area_a * p_a - area_b * p_b
        t = delta1 * xf
        lam = 1.0 / (1.0 + t * t * t)
        if z > 0.0:
            f_coul = k_cp if z >= z_ss else k_cp * z * inv_zss
        elif z < 0.0:
            f_coul = -k_cn if -z >= z_ss else k_cn * z * inv_zss
        else:
            f_coul = 0.0
        f_pre = (k_fp if y > 0.0 else k_fn) * y * inv_zss
        if xdot > 0.0:
            f_visc = kv_pos * xdot
        elif xdot < 0.0:
            f_visc = kv_neg * xdot
        else:
            f_visc = 0.0
        f_f = (1.0 - lam) * (f_coul + k0 + f_visc) + lam * f_pre
        return (p_a, p_b, xv, vv, z, xf, y, f_p - f_f, f_p, f_f, vol_oa, vol_ob, vol_la,
                vol_lb, vol_ca, vol_cb, p_s_eff, n)

    return core


def _select_core(params: HydraulicsParams, spool_substep_v: float, max_substeps: int, min_substeps: int,
                 compiled: bool | None):
    """The step closure: the pure-Python one, or the compiled replacement (see ``compiled``)."""
    if compiled not in (None, True, False):
        raise ValueError(f"compiled must be None, True or False, got {compiled!r}")
    core = _build_core(params, spool_substep_v, max_substeps, min_substeps)
    if compiled is False:
        return core
    from hydraulics.compiled import available, make_compiled_core  # imports numba, on demand

    fast = make_compiled_core(params, spool_substep_v, max_substeps, min_substeps, core)
    if fast is None:
        if compiled:
            why = ("numba is not installed" if not available()
                   else "the entrained-air model (entrained_air_fraction > 0) has no compiled kernel")
            raise ValueError(f"compiled=True: {why}")
        return core
    fast.compiled = True
    return fast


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
        Run each step with the numba kernel of :mod:`hydraulics.compiled`
        (the same floats bit for bit, ~2.5× faster per step) instead of the
        pure-Python closure.  ``None`` (default): where numba is installed
        and the model allows it (not with the entrained-air model); ``True``:
        required (``ValueError`` otherwise); ``False``: pure Python, the
        reference.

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
    """

    __slots__ = (
        "params", "_core", "p_a_pa", "p_b_pa", "spool_position_v", "spool_velocity_v_per_s",
        "bristle_z_m", "xdot_filtered_m_s", "presliding_deflection_m", "force_output_n",
        "force_pressure_n",
        "force_friction_n", "supply_pressure_effective_pa", "volume_orifice_a_m3",
        "volume_orifice_b_m3", "volume_leakage_a_m3", "volume_leakage_b_m3",
        "volume_limit_a_m3", "volume_limit_b_m3", "substeps",
    )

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
        self.reset(p_a_pa=p_a_pa, p_b_pa=p_b_pa)

    @property
    def compiled(self) -> bool:
        """Whether the steps run the compiled kernel (see the ``compiled`` parameter)."""
        return getattr(self._core, "compiled", False)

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
                                 - par.cylinder.piston_area_b_m2 * self.p_b_pa)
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
        r = self._core(self.p_a_pa, self.p_b_pa, self.spool_position_v,
                       self.spool_velocity_v_per_s, self.bristle_z_m, self.xdot_filtered_m_s,
                       self.presliding_deflection_m, u_v, x_m, xdot_m_s, dt_s)
        (self.p_a_pa, self.p_b_pa, self.spool_position_v, self.spool_velocity_v_per_s,
         self.bristle_z_m, self.xdot_filtered_m_s, self.presliding_deflection_m, f_c,
         self.force_pressure_n, self.force_friction_n) = r[:10]
        self.force_output_n = f_c
        self.volume_orifice_a_m3 += r[10]
        self.volume_orifice_b_m3 += r[11]
        self.volume_leakage_a_m3 += r[12]
        self.volume_leakage_b_m3 += r[13]
        self.volume_limit_a_m3 += r[14]
        self.volume_limit_b_m3 += r[15]
        self.supply_pressure_effective_pa = r[16]
        self.substeps = r[17]
        return f_c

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
    """(V_a, V_b) = (V_a0 + A_a x, V_b0 + A_b (l_0 - x)), x clipped to [0, l_0] (m³)."""
    cyl = params.cylinder
    x = min(max(float(x_m), 0.0), cyl.stroke_m)
    return (cyl.dead_volume_a_m3 + cyl.piston_area_a_m2 * x,
            cyl.dead_volume_b_m3 + cyl.piston_area_b_m2 * (cyl.stroke_m - x))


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
    ``state`` is a tuple in :data:`STATE_FIELDS` order.  Same closure, same
    results as the class (``compiled`` as there); no volume bookkeeping is
    kept.
    """
    if params is None:
        params = HydraulicsParams()
    if not isinstance(params, HydraulicsParams):
        raise ValueError(f"params must be a HydraulicsParams, got {params!r}")
    _check_options(spool_substep_v, max_substeps, min_substeps)
    core = _select_core(params, float(spool_substep_v), max_substeps, min_substeps, compiled)

    def step(state, u, x, xdot, dt):
        r = core(state[0], state[1], state[2], state[3], state[4], state[5], state[6], u, x,
                 xdot, dt)
        return r[:7], r[7]

    return step
