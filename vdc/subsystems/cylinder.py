"""The hydraulic cylinder's control law and adaptation, seed 001 eq. 113-126 (with 71-86).

One :class:`CylinderLaw` per cylinder, each with its own adapted parameters:

* eq. 113: ``f_pr = f_cr + Y_f θ̂_f`` — the required pressure force: the
  required piston force (eq. 112) plus the friction model in regressor form
  (:func:`hydraulics.friction_regressor`, the project's friction model of
  seed 001's ref. [16], θ_f ∈ R⁷);
* eq. 114-116: ``u_fd = Y_d θ̂_d + k_f (f_pr − f_p) + k_x (ẋ_r − ẋ)`` with
  ``Y_d = [ḟ_pr, ẋ/x̄, ẋ/(s̄ − x̄)]``, ``θ_d = [1/β, A_a, A_b]``;
* eq. 117: the valve voltage from u_fd with the adapted flow coefficients
  θ_v = (c_p1, c_n1, c_p2, c_n2), and eq. 118-119 (the denominators stay > 0:
  the coefficients' lower bounds are positive and the pressures are clipped
  inside (p_r, p_s));
* eq. 121-126: ``s_f = (ẋ_r − ẋ) Y_fᵀ``, ``s_d = (f_pr − f_p) Y_dᵀ``,
  ``s_v = (f_pr − f_p) Y_vᵀ`` (eq. 81), each element updated by the projection
  function (:class:`vdc.adaptation.ProjectionAdapter`).

Departure: eq. 76-77 take the chamber volumes as A_a x3 and A_b (s3 − x3); the
plant has hose and port volumes V_a0, V_b0 as well, so x̄ = x3 + V_a0/A_a and
s̄ − x̄ = s3 − x3 + V_b0/A_b (the same equations with the true volumes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hydraulics import HydraulicsParams, advance_friction_state, friction_regressor
from vdc.adaptation import AdaptedParameter, ProjectionAdapter


def _upsilon(dp: float) -> float:
    """υ(Δp) = sign(Δp) √|Δp| (eq. 75)."""
    return math.sqrt(dp) if dp >= 0.0 else -math.sqrt(-dp)


@dataclass(frozen=True)
class CylinderGains:
    """Table I actuator-space gains and the update gains (eq. 114, 124-126).

    Attributes
    ----------
    k_x_m : float
        k_x of eq. 114 (m), 0.03 (Table I).
    k_f_m2_per_s_n : float
        k_f of eq. 114 (m²/(s N)), 6.0e-8 (Table I).
    rho_friction : float
        ρ_f of eq. 124 (N/m: θ̇ = ρ s_f with s_f = (ẋ_r − ẋ) Y_f, Y_f ≤ 1), 200: a
        5 mm/s velocity error moves a Coulomb level by 1 N/s (CHOSEN: slow next to
        the force loop; the viscous terms get 100× that, Y_f ∝ ẋ being ~100× smaller).
    rho_beta, rho_area, rho_valve : float
        ρ_d (1/β and the two areas) and ρ_v (eq. 125-126), CHOSEN so that a
        200 N force error changes 1/β by ≈ 1 %/s (ḟ_pr ≈ 1e4 N/s), the areas
        by ≈ 0.03 %/s (ẋ/x̄ ≈ 0.2 1/s) and the flow coefficients by ≈ 0.1 %/s
        (υ(Δp) u / x̄ ≈ 1e4 Pa^½ V/m): slow next to the force loop (β k_f = 72 1/s).
    f_dot_filter_s : float
        Time constant of the filtered derivative ḟ_pr (s), 0.01 (CHOSEN).
    """

    k_x_m: float = 0.03
    k_f_m2_per_s_n: float = 6.0e-8
    rho_friction: float = 200.0
    rho_beta: float = 5e-18
    rho_area: float = 5e-8
    rho_valve: float = 5e-17
    f_dot_filter_s: float = 0.01


def cylinder_parameters(hyd: HydraulicsParams, gains: CylinderGains, name: str) -> tuple[AdaptedParameter, ...]:
    """The adapted table θ_f (7), θ_d (3), θ_v (4) of one cylinder with bounds and reasons."""
    fr = hyd.friction
    cyl = hyd.cylinder
    val = hyd.valve
    beta = hyd.fluid.bulk_modulus_pa
    g = f"cylinder {name}"
    ps = []
    rf = gains.rho_friction
    th = fr.theta  # (k_cp, k_cn, k_0, k_vp, k_vn, k_fp, k_fn)
    names = ("k_cp", "k_cn", "k_0", "k_vp", "k_vn", "k_fp", "k_fn")
    units = ("N", "N", "N", "N s/m", "N s/m", "N", "N")
    for nm, unit, v in zip(names, units, th):
        if nm in ("k_vp", "k_vn"):
            lo, hi = 2.5 * v, 0.25 * v  # viscous: from a quarter to 2.5× of nominal (v < 0)
            reason = "viscous friction, 0.25-2.5× nominal"
        elif nm == "k_0":
            lo, hi = -500.0, 500.0
            reason = "dc offset, ±500 N"
        else:
            lo, hi = 0.25 * v, 2.5 * v
            reason = "Coulomb/break-away, 0.25-2.5× nominal (paper: 1-2 kN)"
        ps.append(AdaptedParameter(f"{nm}_{name}", unit, v, lo, hi, rf * (1.0 if unit == "N" else 1e2), reason, g))
    ps.append(AdaptedParameter(f"inv_beta_{name}", "1/Pa", 1.0 / beta, 1.0 / 2.0e9, 1.0 / 0.6e9, gains.rho_beta,
                               "1/β: β between 0.6 and 2 GPa (oil with hoses and air)", g))
    ps.append(AdaptedParameter(f"A_a_{name}", "m2", cyl.piston_area_a_m2, 0.95 * cyl.piston_area_a_m2,
                               1.05 * cyl.piston_area_a_m2, gains.rho_area, "piston area ±5 %", g))
    ps.append(AdaptedParameter(f"A_b_{name}", "m2", cyl.piston_area_b_m2, 0.95 * cyl.piston_area_b_m2,
                               1.05 * cyl.piston_area_b_m2, gains.rho_area, "annulus area ±5 %", g))
    for nm, v in (("c_p1", val.c_p1), ("c_n1", val.c_n1), ("c_p2", val.c_p2), ("c_n2", val.c_n2)):
        ps.append(AdaptedParameter(f"{nm}_{name}", "m3/(s Pa^0.5 V)", v, 0.6 * v, 1.4 * v, gains.rho_valve,
                                   "flow coefficient ±40 % (valve tolerance, > 0 keeps eq. 118-119)", g))
    return tuple(ps)


class CylinderLaw:
    """Eq. 113-126 for one cylinder.

    Parameters
    ----------
    hyd : hydraulics.HydraulicsParams
        The controller's nominal model of this cylinder (areas, volumes, valve, friction).
    gains : CylinderGains
    sample_time_s : float
    name : str
        ``"1"`` or ``"2"`` (parameter names).
    adapt : bool
        Run eq. 124-126 (False: fixed nominal parameters).
    """

    def __init__(self, hyd: HydraulicsParams, gains: CylinderGains, *, sample_time_s: float, name: str,
                 adapt: bool = True) -> None:
        self.hyd = hyd
        self.gains = gains
        self.dt = float(sample_time_s)
        self.name = name
        self.adapter = ProjectionAdapter(cylinder_parameters(hyd, gains, name), sample_time_s=sample_time_s,
                                         enabled=adapt)
        cyl = hyd.cylinder
        self.stroke = cyl.stroke_m
        self.xa0 = cyl.dead_volume_a_m3 / cyl.piston_area_a_m2
        self.xb0 = cyl.dead_volume_b_m3 / cyl.piston_area_b_m2
        self.p_r = hyd.supply.return_pressure_pa
        self.u_max = hyd.valve.command_limit_v
        self.reset()

    def reset(self) -> None:
        self.adapter.reset()
        self.z = 0.0
        self.xf = 0.0
        self.f_pr_prev: float | None = None
        self.f_pr_dot = 0.0
        self.last: dict[str, float] = {}

    def step(self, *, f_cr: float, x: float, xdot: float, xdot_r: float, p_a: float, p_b: float,
             p_s: float, f_d: float | None = None) -> float:
        """One sample: the valve voltage u (V) for the required piston force ``f_cr`` (N).

        ``f_d`` (N): the force whose sign picks the presliding (stick) term of Y_f (the k_fp / k_fn
        columns, eq. 113 with the friction regressor of seed 001's ref. [16]); default ``f_cr``, as
        the paper.  A caller may pass a force in the direction the piston is required to move.
        """
        th = self.adapter.values
        fric = self.hyd.friction
        # Controller-side friction state (eq. 5.122/5.127 of the project's model) from the measured speed.
        self.z, self.xf = advance_friction_state(self.z, self.xf, xdot, self.dt, fric)
        y_f = friction_regressor(self.z, xdot, self.xf, f_cr if f_d is None else f_d, fric)
        f_fric = sum(a * b for a, b in zip(y_f, th[0:7]))
        # The sliding part only (Coulomb, offset, viscous: the first five terms, weighted by 1 − 𝓛): what
        # the contact-force estimate may subtract; at standstill the friction is anywhere in ±k_f.
        f_slide = sum(a * b for a, b in zip(y_f[:5], th[0:5]))
        f_pr = f_cr + f_fric  # eq. 113
        if self.f_pr_prev is None:
            self.f_pr_prev = f_pr
        raw = (f_pr - self.f_pr_prev) / self.dt
        self.f_pr_prev = f_pr
        a = self.dt / (self.gains.f_dot_filter_s + self.dt)
        self.f_pr_dot += a * (raw - self.f_pr_dot)
        inv_beta, area_a, area_b = th[7], th[8], th[9]
        # Measured pressure force (eq. 78) uses the nominal areas (the transducers measure p, not f).
        cyl = self.hyd.cylinder
        f_p = cyl.piston_area_a_m2 * p_a - cyl.piston_area_b_m2 * p_b
        xa = min(max(x, 0.0), self.stroke) + self.xa0
        xb = self.stroke - min(max(x, 0.0), self.stroke) + self.xb0
        y_d = (self.f_pr_dot, xdot / xa, xdot / xb)  # eq. 115
        g = self.gains
        u_fd = (y_d[0] * inv_beta + y_d[1] * area_a + y_d[2] * area_b
                + g.k_f_m2_per_s_n * (f_pr - f_p) + g.k_x_m * (xdot_r - xdot))  # eq. 114
        cp1, cn1, cp2, cn2 = th[10], th[11], th[12], th[13]
        # Pressures inside (p_r, p_s) so that eq. 118-119 hold (a noisy reading at a limit must not flip a sign).
        ps_ = max(p_s, self.p_r + 1e5)
        pa = min(max(p_a, self.p_r + 1e3), ps_ - 1e3)
        pb = min(max(p_b, self.p_r + 1e3), ps_ - 1e3)
        if u_fd >= 0.0:
            den = cp1 * _upsilon(ps_ - pa) / xa + cn2 * _upsilon(pb - self.p_r) / xb  # eq. 118
        else:
            den = cp2 * _upsilon(ps_ - pb) / xb + cn1 * _upsilon(pa - self.p_r) / xa  # eq. 119
        u = u_fd / den  # eq. 117
        u_sat = min(max(u, -self.u_max), self.u_max)
        # eq. 81: Y_v(u) with u_fd = −Y_v θ_v (eq. 120), evaluated at the applied voltage.
        pos, neg = (u_sat, 0.0) if u_sat > 0.0 else (0.0, u_sat)
        # Written out: u_f = Qa/x̄ − Qb/(s̄−x̄) with eq. 72-73:
        #   u > 0: cp1 υ(ps−pa) u / x̄ + cn2 υ(pb−pr) u / (s̄−x̄);  u < 0: cn1 υ(pa−pr) u / x̄ + cp2 υ(ps−pb) u / (s̄−x̄)
        # so −Y_v = (υ(ps−pa)/x̄ u⁺, υ(pa−pr)/x̄ u⁻, υ(ps−pb)/(s̄−x̄) u⁻, υ(pb−pr)/(s̄−x̄) u⁺) (eq. 81).
        minus_y_v = (_upsilon(ps_ - pa) / xa * pos, _upsilon(pa - self.p_r) / xa * neg,
                     _upsilon(ps_ - pb) / xb * neg, _upsilon(pb - self.p_r) / xb * pos)
        e_f = f_pr - f_p
        e_v = xdot_r - xdot
        s = ([e_v * y for y in y_f]  # eq. 121
             + [e_f * y for y in y_d]  # eq. 122
             + [-e_f * y for y in minus_y_v])  # eq. 123 (s_v = e_f Y_vᵀ)
        self.adapter.update(s)
        self.last = {"f_pr": f_pr, "f_p": f_p, "f_fric_model": f_fric, "f_fric_sliding": f_slide, "u_fd": u_fd, "u": u_sat,
                     "f_pr_dot": self.f_pr_dot}
        return u_sat
