"""The boom VDC's adapted parameters: table, regressors and drives (``--adapt``).

Parameter adaptation is the step the thesis leaves to "future research"
(Ch. 7-8).  It is done here as in seed 001 (eq. 8, 30-31, 101-103, 121-126)
and seed 002 (eq. 10-14, 18-21): every parameter that enters the control law
linearly, through a regressor ``Y``, is updated by the projection function of
:mod:`vdc.adaptation` with the scalar ``s`` that makes its error a term of
the subsystem's accompanying function:

==================  ===  ===========================================  ===================================
group               n    parameters (θ)                               drive s (seed 001 eq.)
==================  ===  ===========================================  ===================================
rigid bodies        12   per body {B11, B21, B22}: m, m r_x,      ``Y_Aᵀ (V_r − V)`` (102)
                         m r_y, I_O = I_zz + m(r_x² + r_y²)
tip load             2   m_L, I_L (the load the flexible link         ``[ÿ_r(l) + g cos y'(l)] e_v``,
                         drives, Sec. 5.2 / 5.162-5.163)             ``ÿ'_r(l) e_w`` (102 for the load)
piston friction      7   θ_f of eq. 5.131                             ``(ẋ_r − ẋ) Y_fᵀ`` (121)
cylinder             3   θ_d = (1/β, A_a, A_b) of 5.152-5.153         ``(f_pr − f_p) Y_dᵀ`` (122)
valve                4   θ_v = (c_p1, c_n1, c_p2, c_n2) of 5.142      ``−(f_pr − f_p) Y_vᵀ`` (123)
==================  ===  ===========================================  ===================================

28 parameters (the thesis guessed "about 40" bounds and gains).  The base
{B1} is fixed (``^B1 V = 0``): its drive is identically zero and it is left
out.

Planar reduction of the 13-parameter vector.  In the plane of motion only
rows (1, 2, 6) of ``Y_A`` are non-zero and its last three columns
(``m r_x², m r_y², I_zz``) all multiply the angular acceleration
(:func:`vdc.planar.regressor`), so only their sum ``I_O`` (the inertia about
the frame origin) is identifiable: 4 parameters per body, mapped back to the
6-vector of eq. 5.103 as ``(m, m r_x, m r_y, I_O, 0, 0)``.

Tip load.  ``e_v = ẏ_r(l) − ẏ(l)`` and ``e_w = ẏ'_r(l) − ẏ'(l)`` are the tip
velocity errors of eq. 5.25-5.26; the regressor is that of the load
feed-forward ``f_T = m_L (ÿ_r(l) + g cos y'(l))``, ``m_T = I_L ÿ'_r(l)``.
The load also sets the desired static sag (:class:`systems.boom.controllers.vdc.flexible_link.FlexibleLinkController`
with ``tip_mass_kg``): at a hold ``e_v = λ_f (y_d(l) − y(l))``, so the mass
stops only where the desired sag of ``m̂_L`` is the observed one.

Valve sign.  The plant's flow balance is ``ḟ_p/β = Y_v(u) θ_v − (A_a/x_a +
A_b/x_b) ẋ`` and the valve inverse sets ``Y_v(u) θ̂_v = u_fd``; subtracting
gives ``(ḟ_pr − ḟ_p)/β = Y_d (θ_d − θ̂_d) − Y_v (θ_v − θ̂_v) − K_Fp e_f −
K_x e_x``, hence ``s_v = −e_f Y_vᵀ`` (seed 001 writes ``u_fd = −Y_v θ̂_v``
and has ``+``).  While the valve saturates the inverse does not hold, so
``s_d`` and ``s_v`` are held at 0.

Bounds and gains (:func:`parameter_table`)
-----------------------------------------
Bounds are physical ranges around the nominal model, with the reason on
each row (e.g. CAD masses ± 50 %, the tip load 0-250 kg, bulk modulus
0.5-1.8 GPa).  Gains follow one rule per group, not a sweep:

* tip mass: the linearised hold dynamics of the VDC law is
  ``ṁ_L = −ρ_m g cos θ λ_f (∂y_s/∂m) (m̂_L − m_L)``; ``ρ_m`` gives it the
  time constant ``τ_load`` = 5 s at 50°;
* every other parameter: ``ρ_i = range_i / (τ_slow · s_ref,i)``: a drive of
  the size ``s_ref,i`` (the RMS of ``s_i`` measured on the nominal
  measurement 1 with adaptation off, :data:`S_REF`, floored at 1 % of its
  group's largest, :func:`reference_drive`) moves the estimate across its
  whole range in ``τ_slow`` = 600 s.

Composite tip-mass law (a departure from the seeds)
---------------------------------------------------
The tracking-error drive of the tip mass is informative at a hold but not
on a sine: there the tip's velocity error is dominated by the first mode's
phase: on the plant, before the rate limit below, it drove m̂_L to 235 kg
for a 90 kg load during the sine.  The observer's accelerometer estimate
(:mod:`systems.boom.controllers.vdc.observer.load`) is a direct measurement of the load, so the
drive is the composite one of Slotine & Li (composite adaptation):
``s_m = Y e_v + γ_c (m_obs − m̂_L)``, with ``ρ_m γ_c = 1/τ_composite``
(0.15 s) once the observer's load is observable.  In the accompanying
function the extra term adds ``−γ_c (m − m̂)²`` plus a cross term bounded
by the observer's error, so virtual stability is kept with a residual set
the size of that error.

Robustness (measured)
---------------------
* Every tracking-error drive passes ``s / (1 + |s|/s_ref)``: proportional
  for small drives, never faster than ``range/τ`` — so a limit cycle cannot
  carry a parameter across its range in seconds.
* While the valve saturates the tracking-error drives are zero (the
  errors are then the actuator's limit, not a model error).
* Which groups adapt (:class:`AdaptationGains` ``groups``): by default the
  tip mass only.  The other groups are implemented, bounded and their
  drives recorded, but on this plant their tracking-error drives are
  dominated by what the rigid model leaves out (the GMA filter lags, the
  flexible modes).  Measured (docs/boom.md table ``boom:adaptation-groups``,
  :func:`systems.boom.docs.adaptation_groups_rows`): before the ``k_x``
  schedule (below), adding the rigid bodies, the friction or the cylinder
  parameters tipped the 120 kg measurement 2 into a 0.28° limit cycle in
  the hold; with it no group does (seed 0), and the load's rotary inertia
  still raises measurement 1's residual vibration at 90 kg (0.41 → 0.62 mm).
  ``adapt_groups`` in the run settings switches them on.

Certainty equivalence (:class:`systems.boom.controllers.vdc.controller.VDCController`)
------------------------------------------------------------
Where the load enters a model, the adapted value replaces the nominal:
the flexible link's feed-forward and desired static sag (every sample), the
first-mode reference model of :mod:`systems.boom.controllers.vdc.reference` and, before a sine has
started, the governor's amplitude (once m̂_L has settled ≥ 3 kg from the
value they were built for), and the observer's modal model
(:class:`systems.boom.controllers.vdc.observer.load.LoadAwareObserver`).

The actuator's piston-velocity gain ``k_x`` (thesis 5.152-5.153, the
``K_x e_x`` term of the pressure law) is scheduled with the load, ``k_x ·
min(1, m_L0 / m̂_L)`` (``m_L0`` = 60 kg; lighter loads keep the tuned gain;
``AdaptationGains.schedule_k_x``).  Why: with 120 kg on the tip the hold at 50°
of measurement 2 falls into a 15-17 Hz limit cycle whenever the piston keeps
sliding at the end of the path (stiction hides it otherwise; valve RMS
2.5 V, 0.95° peak to peak, seeds 0, 1 and 4 once the load is known before the
path), and the sine excites the same mode (10.8-11.3 mm of tip-estimate
error).  Halving one gain at a time on measurement 2 at 120 kg, seed 1
(``python -m systems.boom.studies.adaptation_grid`` and the closing note in
docs/boom.md): only ``k_x`` removed the cycle (valve RMS in the hold 2.5 →
0.03 V, tip estimate 12 → 1.2 mm); ``k_fv``, ``k_fb``, ``k_fi``, ``k_fp`` and
``λ_f`` did not.  The inverse-mass law keeps the ratio of ``k_x`` to the
load it moves at the tuned value (0.5 at 120 kg, the halving measured).

Per sample
----------
:func:`adaptation_sample` (the drives, one projection step and the estimates
written into the chain's Θ_A, the link's load and the actuator's θ) is a
plain function over the packed vectors of :class:`BoomAdaptation` and of the
subsystems (numba-compilable, :mod:`vdc.jit`): the
adaptive controller's step is compiled like the fixed one's.  Re-tuning the
reference generator (an FE modal analysis) is signalled to the controller,
which does it in Python between samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hydraulics.params import HydraulicsParams
from systems.boom.params.beam import BoomParams
from fem.constants import GRAVITY_M_S2
from systems.boom.params.rigid import ClosedChainBodies
from vdc.adaptation import AdaptedParameter, ProjectionAdapter, projection_step
from vdc.planar import gravity_in_frame, regressor
from vdc.subsystems.valve_cylinder import P_FLOW_A, P_FLOW_B, P_INV_BETA, P_KX, P_THETA_F, P_VM
from vdc.subsystems.closed_chain import CHAIN_THETA
from systems.boom.controllers.vdc.flexible_link import P_I_TIP, P_M_TIP
from vdc.subsystems.closed_chain import chain_frame_accelerations

__all__ = ["BODY_NAMES", "GROUPS", "S_REF", "AdaptationGains", "BoomAdaptation", "adaptation_sample",
           "parameter_table", "reference_drive"]

#: Parameter groups (``AdaptedParameter.group``), ``AdaptationGains.groups``.
GROUPS = ("rigid body b11", "rigid body b21", "rigid body b22", "tip mass", "tip inertia", "piston friction",
          "cylinder", "valve")
#: Rigid bodies of the closed chain (ClosedChainModel attribute suffixes).
BODY_NAMES = ("b11", "b21", "b22")
_BODY_FIELDS = {"b1": "base", "b11": "boom_link", "b21": "cylinder", "b22": "piston"}
_BODY_PARAMS = ("m", "mrx", "mry", "io")
_FRICTION = ("k_cp", "k_cn", "k_0", "k_vp", "k_vn", "k_fp", "k_fn")

#: RMS of every drive ``s_i`` (before the rate limit) on the nominal
#: measurement 1 (adaptation off, seed 0), the ``s_ref`` of the gain rule;
#: measured by ``python -m systems.boom.studies.adaptation`` (a slow test re-measures
#: them).  Units: those of ``s`` (parameter unit / (s ρ)).
S_REF: dict[str, float] = {
    "b11_m": 0, "b11_mrx": 0.08717, "b11_mry": 0.01559, "b11_io": 0.001779, "b21_m": 0, "b21_mrx": 0.02376,
    "b21_mry": 0.03736, "b21_io": 0.0004446, "b22_m": 0.0541, "b22_mrx": 0.0238, "b22_mry": 0.03739,
    "b22_io": 0.0004446, "tip_mass_kg": 1.977, "tip_inertia_kg_m2": 0.06304, "friction_k_cp": 0.001059,
    "friction_k_cn": 6.115e-07, "friction_k_0": 0.001059, "friction_k_vp": 9.674e-05,
    "friction_k_vn": 2.582e-08, "friction_k_fp": 0.0005548, "friction_k_fn": 0,
    "inv_bulk_modulus_1_pa": 2.851e+06, "area_a_m2": 155.5, "area_b_m2": 77.66, "c_p1": 7.458e+06,
    "c_n1": 4.094e+04, "c_p2": 5.985e+04, "c_n2": 1.748e+06,
}

#: Groups of the slow rule, for the floor of ``s_ref`` (module docstring).
_GROUP_OF = {**{f"{b}_{p}": b for b in BODY_NAMES for p in _BODY_PARAMS},
             **{f"friction_{n}": "friction" for n in _FRICTION},
             "tip_inertia_kg_m2": "tip_inertia", "tip_mass_kg": "tip_mass",
             "inv_bulk_modulus_1_pa": "cylinder", "area_a_m2": "cylinder", "area_b_m2": "cylinder",
             "c_p1": "valve", "c_n1": "valve", "c_p2": "valve", "c_n2": "valve"}


def reference_drive(name: str, s_ref: dict[str, float] | None = None) -> float:
    """``s_ref`` of the slow gain rule: the measured RMS, floored at 1 % of its group's largest.

    The floor keeps a parameter the nominal path hardly excites (e.g. the
    negative-direction friction terms, a body's mass whose regressor is
    zero in the plane) from getting an unbounded gain.
    """
    table = S_REF if s_ref is None else s_ref
    group = _GROUP_OF[name]
    peak = max(v for k, v in table.items() if _GROUP_OF.get(k) == group)
    return max(table.get(name, 0.0), 0.01 * peak)


@dataclass(frozen=True)
class AdaptationGains:
    """The time constants of the gain rules (module docstring), s.

    ``tau_composite_s``: time constant with which the prediction-error term
    of the composite tip-mass law pulls m̂_L to the observer's estimate
    (:meth:`BoomAdaptation.drive_tip`).  ``groups``: the groups that adapt
    (:data:`GROUPS`; default the tip mass only, see "Which groups adapt" in
    the module docstring); the others keep their nominal values but their
    drives are still computed and recorded.
    """

    tau_load_s: float = 5.0
    tau_slow_s: float = 600.0
    reference_angle_rad: float = math.radians(50.0)
    tau_composite_s: float = 0.15
    groups: tuple[str, ...] = ("tip mass",)
    schedule_k_x: bool = True

    def __post_init__(self) -> None:
        for name in ("tau_load_s", "tau_slow_s", "tau_composite_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        unknown = [g for g in self.groups if g not in GROUPS]
        if unknown:
            raise ValueError(f"unknown adaptation groups {unknown}; known: {', '.join(GROUPS)}")


def _body(name: str, group_field: str, bodies: ClosedChainBodies, rule) -> list[AdaptedParameter]:
    b = getattr(bodies, group_field)
    m, rx, ry, izz = b.mass_kg, b.com_x_m, b.com_y_m, b.izz_kg_m2
    io = izz + m * (rx * rx + ry * ry)
    r_max = max(abs(rx), abs(ry), 0.05) * 1.5
    rows = [
        (f"{name}_m", "kg", m, 0.5 * m, 1.5 * m, "CAD mass (Table 6.1) ± 50 %"),
        (f"{name}_mrx", "kg m", m * rx, m * rx - 1.5 * m * r_max, m * rx + 1.5 * m * r_max,
         "first moment: mass ± 50 % times the centre of mass moved by up to 1.5 × its offset"),
        (f"{name}_mry", "kg m", m * ry, m * ry - 1.5 * m * r_max, m * ry + 1.5 * m * r_max,
         "first moment, as m r_x"),
        (f"{name}_io", "kg m²", io, 0.25 * io, 2.5 * io, "inertia about the frame origin: ×0.25 to ×2.5"),
    ]
    return [AdaptedParameter(n, u, v, lo, hi, rule(n, lo, hi), why, f"rigid body {name}") for n, u, v, lo, hi, why in rows]


def parameter_table(boom: BoomParams, bodies: ClosedChainBodies, hp: HydraulicsParams, *, lambda_f: float,
                    static_sag_per_kg_m: float, gains: AdaptationGains = AdaptationGains()
                    ) -> tuple[AdaptedParameter, ...]:
    """The 28 adapted parameters with bounds, gains and reasons (module docstring).

    Parameters
    ----------
    boom, bodies, hp
        The controller's nominal model (the starting values).
    lambda_f : float
        λ_f of eq. 5.23 (1/s), for the tip-load gain rule.
    static_sag_per_kg_m : float
        |∂y_s/∂m| of the desired static tip sag at the reference angle (m/kg).
    gains : AdaptationGains
        Time constants of the rules.
    """

    def slow(name: str, lo: float, hi: float) -> float:
        return (hi - lo) / (gains.tau_slow_s * reference_drive(name))

    rows: list[AdaptedParameter] = []
    for name in BODY_NAMES:
        rows += _body(name, _BODY_FIELDS[name], bodies, slow)
    m0 = boom.tip.mass_kg
    i0 = boom.tip.rotary_inertia_kg_m2
    yg = GRAVITY_M_S2 * math.cos(gains.reference_angle_rad)
    rho_m = 1.0 / (gains.tau_load_s * yg * lambda_f * static_sag_per_kg_m)
    rows += [
        AdaptedParameter("tip_mass_kg", "kg", m0, 0.0, 250.0, rho_m,
                         "0 (no load) to 250 kg (the cylinder's holding limit at full reach with margin); "
                         f"gain: τ = {gains.tau_load_s:g} s at 50°", "tip mass"),
        AdaptedParameter("tip_inertia_kg_m2", "kg m²", i0, 0.0, max(5.0 * i0, 1e-3),
                         slow("tip_inertia_kg_m2", 0.0, max(5.0 * i0, 1e-3)),
                         "0 to 5 × the nominal cube's; gain: the slow rule", "tip inertia"),
    ]
    f = hp.friction
    th_f = f.theta
    fric = [
        ("k_cp", "N", th_f[0], 0.0, 3.0 * max(th_f[0], 1.0), "Coulomb level, 0 to 3 × Table 6.3"),
        ("k_cn", "N", th_f[1], 0.0, 3.0 * max(th_f[1], 1.0), "Coulomb level, 0 to 3 × Table 6.3"),
        ("k_0", "N", th_f[2], -500.0, 500.0, "constant offset (nominal 0): ±500 N"),
        ("k_vp", "N s/m", th_f[3], 3.0 * min(th_f[3], -1.0), 0.0, "viscous (sign of Table 6.3, φ = −1): 0 to 3 ×"),
        ("k_vn", "N s/m", th_f[4], 3.0 * min(th_f[4], -1.0), 0.0, "viscous, as k_vp"),
        ("k_fp", "N", th_f[5], 0.0, 3.0 * max(th_f[5], 1.0), "load-dependent level, 0 to 3 ×"),
        ("k_fn", "N", th_f[6], 0.0, 3.0 * max(th_f[6], 1.0), "load-dependent level, 0 to 3 ×"),
    ]
    rows += [AdaptedParameter(f"friction_{n}", u, v, lo, hi, slow(f"friction_{n}", lo, hi), why, "piston friction")
             for n, u, v, lo, hi, why in fric]
    beta = hp.fluid.bulk_modulus_pa
    cyl = hp.cylinder
    a_a, a_b = cyl.piston_area_a_m2, cyl.piston_area_b_m2
    cyl_rows = [
        ("inv_bulk_modulus_1_pa", "1/Pa", 1.0 / beta, 1.0 / 1.8e9, 1.0 / 0.5e9,
         "1/β for β in 0.5-1.8 GPa (entrained air to stiff mineral oil)"),
        ("area_a_m2", "m²", a_a, 0.9 * a_a, 1.1 * a_a, "flow area A_a ± 10 % (seal, dead-volume model error)"),
        ("area_b_m2", "m²", a_b, 0.9 * a_b, 1.1 * a_b, "flow area A_b ± 10 %"),
    ]
    rows += [AdaptedParameter(n, u, v, lo, hi, slow(n, lo, hi), why, "cylinder") for n, u, v, lo, hi, why in cyl_rows]
    v = hp.valve
    rows += [AdaptedParameter(n, "m³/(s V √Pa)", c, 0.5 * c, 1.5 * c, slow(n, 0.5 * c, 1.5 * c),
                              "flow coefficient ± 50 % (Table 6.2 is one operating point)", "valve")
             for n, c in (("c_p1", v.c_p1), ("c_n1", v.c_n1), ("c_p2", v.c_p2), ("c_n2", v.c_n2))]
    return tuple(rows)


# Constants ``p`` of the per-sample functions (BoomAdaptation.p): the number of parameters n, the sample
# time (s), adapting (0/1), γ_c of the composite law, which groups write their estimates into the model
# (rigid bodies b11, b21, b22; any of friction, cylinder, valve), a reference generator to re-tune (0/1),
# then the indices of the parameters (per body m, m r_x, m r_y, I_O; tip mass, tip inertia; friction (7);
# 1/β, A_a, A_b; valve (4)), then per parameter its gain ρ, lower and upper bound, drive limit s_ref and
# whether its group adapts (0/1), n each.
(A_N, A_DT, A_ENABLED, A_COMPOSITE, A_G_B11, A_G_B21, A_G_B22, A_G_ACT, A_HAS_REF) = range(9)
A_I_BODY = 9
A_I_TIP_M = A_I_BODY + 12
A_I_TIP_I = A_I_TIP_M + 1
A_I_FRIC = A_I_TIP_I + 1
A_I_BETA = A_I_FRIC + 7
A_I_AA = A_I_BETA + 1
A_I_AB = A_I_AA + 1
A_I_VALVE = A_I_AB + 1
# the actuator's nominal k_x (NaN: not scheduled) and the nominal tip mass (kg) of the k_x schedule
A_KX0 = A_I_VALVE + 4
A_M0 = A_KX0 + 1
A_HDR = A_M0 + 1
# State ``s``: the estimates, the drives as integrated, the drives before the rate limit (n each), the
# tip mass the reference generator was built for (kg).


def _limited(p, s, i, drive):
    """``s / (1 + |s|/s_ref)``: proportional for small drives, at most ``s_ref`` (rate ≤ range/τ)."""
    n = int(p[A_N])
    s[2 * n + i] = drive
    return drive / (1.0 + abs(drive) / p[A_HDR + 3 * n + i])


def drive_body(p, s, body, rows, err):
    """``s = Y_Aᵀ (V_r − V)`` for body 0, 1, 2 (b11, b21, b22); ``rows`` = :func:`vdc.planar.regressor`."""
    n = int(p[A_N])
    r0, r1, r2 = rows
    ex, ey, ew = err
    j = A_I_BODY + 4 * body
    i_m, i_x, i_y, i_o = int(p[j]), int(p[j + 1]), int(p[j + 2]), int(p[j + 3])
    s[n + i_m] = _limited(p, s, i_m, r0[0] * ex + r1[0] * ey + r2[0] * ew)
    s[n + i_x] = _limited(p, s, i_x, r0[1] * ex + r1[1] * ey + r2[1] * ew)
    s[n + i_y] = _limited(p, s, i_y, r0[2] * ex + r1[2] * ey + r2[2] * ew)
    s[n + i_o] = _limited(p, s, i_o, r2[3] * ew)


def drive_tip(p, s, y_force, e_v, y_moment, e_w, has_observed, observed_mass_kg):
    """Tip-load drives; with an observed mass the composite law (module docstring)."""
    n = int(p[A_N])
    i_m = int(p[A_I_TIP_M])
    i_i = int(p[A_I_TIP_I])
    s_m = _limited(p, s, i_m, y_force * e_v)
    if has_observed:
        s_m += p[A_COMPOSITE] * (observed_mass_kg - s[i_m])
    s[n + i_m] = s_m
    s[n + i_i] = _limited(p, s, i_i, y_moment * e_w)


def drive_friction(p, s, y_f, e_x):
    """``s_f = (ẋ_r − ẋ) Y_fᵀ`` (seed 001 eq. 121)."""
    n = int(p[A_N])
    for k in range(7):
        i = int(p[A_I_FRIC + k])
        s[n + i] = _limited(p, s, i, y_f[k] * e_x)


def drive_cylinder(p, s, y_d, y_v, e_f, saturated):
    """``s_d = (f_pr − f_p) Y_dᵀ``, ``s_v = −(f_pr − f_p) Y_vᵀ`` (eq. 122-123); 0 while the valve saturates."""
    n = int(p[A_N])
    i_b, i_a, i_c = int(p[A_I_BETA]), int(p[A_I_AA]), int(p[A_I_AB])
    if saturated:
        s[n + i_b] = 0.0
        s[n + i_a] = 0.0
        s[n + i_c] = 0.0
        for k in range(4):
            s[n + int(p[A_I_VALVE + k])] = 0.0
        return
    s[n + i_b] = _limited(p, s, i_b, e_f * y_d[0])
    s[n + i_a] = _limited(p, s, i_a, e_f * y_d[1])
    s[n + i_c] = _limited(p, s, i_c, e_f * y_d[2])
    for k in range(4):
        i = int(p[A_I_VALVE + k])
        s[n + i] = _limited(p, s, i, -e_f * y_v[k])


def freeze(p, s):
    """Zero every drive this sample (the valve saturates: the errors are not the model's)."""
    n = int(p[A_N])
    for i in range(2 * n):
        s[n + i] = 0.0


def update(p, s):
    """One projection step (eq. 8) of every estimate of the active groups; a NaN drive holds."""
    n = int(p[A_N])
    dt = p[A_DT]
    o = A_HDR
    for i in range(n):
        si = s[n + i] if p[o + 4 * n + i] != 0.0 else 0.0
        if si != si:
            continue
        s[i] = projection_step(s[i], si, p[o + i], p[o + n + i], p[o + 2 * n + i], dt)


def apply_estimates(p, s, chain_p, flex_p, act_p):
    """Put the estimates into the chain's Θ_A (planar reduction), the link's load and the actuator's θ.

    Only the groups that adapt are written (the others keep the values set at reset), except the tip
    load, which the link always takes.
    """
    for body, flag in enumerate((A_G_B11, A_G_B21, A_G_B22)):
        if p[flag] != 0.0:
            j = A_I_BODY + 4 * body
            o = CHAIN_THETA[body + 1]
            chain_p[o] = s[int(p[j])]
            chain_p[o + 1] = s[int(p[j + 1])]
            chain_p[o + 2] = s[int(p[j + 2])]
            chain_p[o + 3] = s[int(p[j + 3])]
            chain_p[o + 4] = 0.0
            chain_p[o + 5] = 0.0
    m_tip = s[int(p[A_I_TIP_M])]
    flex_p[P_M_TIP] = m_tip
    flex_p[P_I_TIP] = s[int(p[A_I_TIP_I])]
    if p[A_KX0] == p[A_KX0]:  # the k_x schedule (module docstring, "Certainty equivalence")
        act_p[P_KX] = p[A_KX0] * min(1.0, p[A_M0] / max(m_tip, 1e-9))
    if p[A_G_ACT] != 0.0:
        for k in range(7):
            act_p[P_THETA_F + k] = s[int(p[A_I_FRIC + k])]
        act_p[P_INV_BETA] = s[int(p[A_I_BETA])]
        act_p[P_FLOW_A] = s[int(p[A_I_AA])]
        act_p[P_FLOW_B] = s[int(p[A_I_AB])]
        for k in range(4):
            act_p[P_VM + k] = s[int(p[A_I_VALVE + k])]


def adaptation_sample(p, s, state, theta_dot, theta_dot_r, theta_ddot_r, ang, v_r, v, fl, act, regs,
                      has_estimator, observable, observed_mass_kg, chain_p, flex_p, act_p, l2, b3_unit):
    """The drives of every adapted parameter (seed 001 eq. 102, 121-123) and one projection step (eq. 8).

    ``state``, ``ang``, ``v_r``, ``v``: the chain's configuration, frame angles and velocities of the
    sample; ``fl``, ``act``, ``regs``: the flexible link's and the actuator's outputs and the actuator's
    regressors; ``has_estimator``, ``observable``, ``observed_mass_kg``: the observer's load estimate.
    Writes the new estimates into the chain, link and actuator constants.  Returns whether the reference
    generator is to be re-tuned for the adapted tip mass (it has settled ≥ 3 kg from the one the
    reference was built for, within 1 kg of the observer's).
    """
    n = int(p[A_N])
    dv_r = chain_frame_accelerations(state, theta_dot, theta_dot_r, theta_ddot_r, l2, b3_unit)
    for body in range(3):
        if body == 0:
            a_r, a, dv, phi = v_r.b11, v.b11, dv_r.b11, ang.b11
        elif body == 1:
            a_r, a, dv, phi = v_r.b21, v.b21, dv_r.b21, ang.b21
        else:
            a_r, a, dv, phi = v_r.b22, v.b22, dv_r.b22, ang.b22
        rows = regressor(dv, a[2], a_r, gravity_in_frame(phi))
        drive_body(p, s, body, rows, (a_r[0] - a[0], a_r[1] - a[1], a_r[2] - a[2]))
    has_obs = observable
    if not has_obs and has_estimator:
        # the load is not observable yet: the tip estimate carries the nominal sag, so the tracking-error
        # drive would only see noise and dynamics (held at zero until the observer knows the load)
        drive_tip(p, s, 0.0, 0.0, fl.slope_accel_req, fl.slope_rate_req - fl.slope_rate_est, False, 0.0)
    else:
        drive_tip(p, s, fl.tip_accel_req + GRAVITY_M_S2 * math.cos(fl.slope_est),
                  fl.tip_rate_req - fl.tip_rate_est, fl.slope_accel_req,
                  fl.slope_rate_req - fl.slope_rate_est, has_obs, observed_mass_kg)
    y_f, y_d, y_v, e_f, sat = regs
    drive_friction(p, s, y_f, act.xdot_r - act.xdot)
    drive_cylinder(p, s, y_d, y_v, e_f, sat)
    if sat:  # saturated valve: no tracking-error drive, only the composite term of the load
        freeze(p, s)
        drive_tip(p, s, 0.0, 0.0, 0.0, 0.0, has_obs, observed_mass_kg)
    if p[A_ENABLED] == 0.0:
        return False
    update(p, s)
    apply_estimates(p, s, chain_p, flex_p, act_p)
    if p[A_HAS_REF] != 0.0 and has_obs:
        m_hat = s[int(p[A_I_TIP_M])]
        return abs(m_hat - s[3 * n]) >= 3.0 and abs(m_hat - observed_mass_kg) <= 1.0
    return False


class BoomAdaptation:
    """The running estimates of :func:`parameter_table` and the drives of the boom VDC.

    Parameters
    ----------
    table : tuple of AdaptedParameter
    sample_time_s : float
    enabled : bool
        False: estimates stay nominal, drives are still computed (the fixed
        controller with the bookkeeping, for the gain rule's ``s_ref``).
    k_x_nominal : float or None
        The actuator's nominal ``k_x`` (:class:`~systems.boom.controllers.vdc.gains.VDCGains`); given, it
        is scheduled with the adapted tip mass, ``k_x · min(1, m_L0 / m̂_L)`` (module docstring,
        "Certainty equivalence"); None: not scheduled.
    """

    def __init__(self, table: tuple[AdaptedParameter, ...], *, sample_time_s: float, enabled: bool = True,
                 composite_time_s: float = AdaptationGains.tau_composite_s,
                 groups: tuple[str, ...] = GROUPS, k_x_nominal: float | None = None) -> None:
        if k_x_nominal is not None and not (math.isfinite(k_x_nominal) and k_x_nominal >= 0.0):
            raise ValueError(f"k_x_nominal must be a finite number >= 0 or None, got {k_x_nominal!r}")
        self.adapter = ProjectionAdapter(table, sample_time_s=sample_time_s, enabled=enabled)
        self.groups = tuple(groups)
        self._active = [q.group in self.groups for q in table]
        idx = self.adapter.index
        self._i_body = {b: [idx(f"{b}_{p}") for p in _BODY_PARAMS] for b in BODY_NAMES}
        self.i_tip_m = idx("tip_mass_kg")
        self.i_tip_i = idx("tip_inertia_kg_m2")
        self.i_fric = [idx(f"friction_{n}") for n in _FRICTION]
        self.i_beta = idx("inv_bulk_modulus_1_pa")
        self.i_aa = idx("area_a_m2")
        self.i_ab = idx("area_b_m2")
        self.i_valve = [idx(n) for n in ("c_p1", "c_n1", "c_p2", "c_n2")]
        #: |s| limits of the rate-limited drives (module docstring, "Robustness").
        self._s_lim = [reference_drive(q.name) for q in table]
        rho_m = table[self.i_tip_m].gain
        #: γ_c of the composite law: ρ_m γ_c = 1/τ_composite.
        self.composite_gain = 1.0 / (rho_m * composite_time_s)
        n = len(table)
        hdr = np.zeros(A_HDR)
        hdr[A_N], hdr[A_DT], hdr[A_COMPOSITE] = n, float(sample_time_s), self.composite_gain
        hdr[A_G_B11], hdr[A_G_B21], hdr[A_G_B22] = (f"rigid body {b}" in self.groups for b in BODY_NAMES)
        hdr[A_G_ACT] = any(g in self.groups for g in ("piston friction", "cylinder", "valve"))
        hdr[A_I_BODY:A_I_TIP_M] = [i for b in BODY_NAMES for i in self._i_body[b]]
        hdr[A_I_TIP_M], hdr[A_I_TIP_I] = self.i_tip_m, self.i_tip_i
        hdr[A_I_FRIC:A_I_BETA] = self.i_fric
        hdr[A_I_BETA], hdr[A_I_AA], hdr[A_I_AB] = self.i_beta, self.i_aa, self.i_ab
        hdr[A_I_VALVE:A_KX0] = self.i_valve
        hdr[A_KX0] = math.nan if k_x_nominal is None else float(k_x_nominal)
        hdr[A_M0] = table[self.i_tip_m].nominal
        #: The constants and the state of the per-sample functions (``A_*`` above; the state: estimates,
        #: drives, raw drives, the reference generator's tip mass).
        self.p = np.concatenate([hdr, [q.gain for q in table], [q.lower for q in table], [q.upper for q in table],
                                 self._s_lim, [1.0 if a else 0.0 for a in self._active]])
        self.s = np.zeros(3 * n + 1)
        self.reset()

    def bind(self, p: np.ndarray, s: np.ndarray) -> None:
        """Keep the constants and the state in ``p``, ``s`` (views into a controller's vectors)."""
        p[:] = self.p
        s[:] = self.s
        self.p, self.s = p, s

    @property
    def names(self) -> tuple[str, ...]:
        return self.adapter.names

    @property
    def values(self) -> tuple[float, ...]:
        """Present estimates θ̂ (order: :attr:`names`)."""
        return tuple(self.s[:len(self.adapter)].tolist())

    def reset(self) -> None:
        """Estimates back to nominal, drives to zero (the raw drives keep the last sample's)."""
        n = len(self.adapter)
        self.p[A_ENABLED] = 1.0 if self.adapter.enabled else 0.0
        self.s[:n] = [q.nominal for q in self.adapter.parameters]
        self.s[n:2 * n] = 0.0

    def body_theta(self, body: str) -> tuple[float, float, float, float, float, float]:
        """Θ_A of eq. 5.103 for ``body`` from the estimates (planar reduction, module docstring)."""
        m, mrx, mry, io = (float(self.s[i]) for i in self._i_body[body])
        return (m, mrx, mry, io, 0.0, 0.0)

    def freeze(self) -> None:
        """Zero every tracking-error drive this sample (the valve saturates: the errors are not the model's)."""
        freeze(self.p, self.s)

    def drive_body(self, body: str, rows, err) -> None:
        """``s = Y_Aᵀ (V_r − V)`` for one body; ``rows`` = :func:`vdc.planar.regressor`, ``err`` = V_r − V."""
        drive_body(self.p, self.s, BODY_NAMES.index(body), rows, err)

    def drive_tip(self, y_force: float, e_v: float, y_moment: float, e_w: float,
                  observed_mass_kg: float | None = None) -> None:
        """Tip-load drives; with ``observed_mass_kg`` the composite law (module docstring)."""
        drive_tip(self.p, self.s, y_force, e_v, y_moment, e_w, observed_mass_kg is not None,
                  0.0 if observed_mass_kg is None else observed_mass_kg)

    def drive_friction(self, regressor, e_x: float) -> None:
        drive_friction(self.p, self.s, tuple(regressor), e_x)

    def drive_cylinder(self, y_d, y_v, e_f: float, saturated: bool) -> None:
        drive_cylinder(self.p, self.s, tuple(y_d), tuple(y_v), e_f, saturated)

    @property
    def drives(self) -> tuple[float, ...]:
        """The drives ``s`` of the last sample as integrated (rate-limited, composite term included)."""
        n = len(self.adapter)
        return tuple(self.s[n:2 * n].tolist())

    @property
    def raw_drives(self) -> tuple[float, ...]:
        """The tracking-error drives ``Yᵀ e`` of the last sample before the rate limit (what :data:`S_REF` measures)."""
        n = len(self.adapter)
        return tuple(self.s[2 * n:3 * n].tolist())

    def update(self) -> tuple[float, ...]:
        """One projection step of every estimate of the active groups with the drives set this sample."""
        if self.adapter.enabled:
            update(self.p, self.s)
        return self.values
