"""Piston friction, thesis Sec. 5.6.1 (eq. 5.119-5.131, Table 6.3).

Thesis model
------------
* ε(x) (5.119), g(z, z_ss) = clip(z/z_ss, 0, 1) (5.120);
* sliding friction, Coulomb through the bristle deflection z, dc offset k_0
  and a Stribeck/viscous term (5.121)::

      f_cf = k_cp g(z) ε(z) - k_cn g(-z) ε(-z) + k_0 + [k_vp ε(ẋ) + k_vn ε(-ẋ)] Φ ẋ

  (Φ = -1 and k_v = -1800 make the last term +1800 ẋ N);
* bristle dynamics ż = ẋ - |ẋ| z / z_ss (5.122);
* presliding friction as a function of an "output force" F_out (5.123-5.124;
  the printed bracket of 5.123 is misplaced, read
  ``f_sf = [k_fp ε(F_out) + k_fn ε(-F_out)] φ(F_out)``) with
  φ(F) = F / (1 + δ|F|);
* blend f_f = (1 - 𝓛) f_cf + 𝓛 f_sf (5.125), 𝓛 = 1/(1 + (δ₁ x̃)³) (5.126),
  x̃ the speed filtered by dx̃/dt = 10 (|ẋ| - x̃) (5.127);
* f_p = f_c + f_f (5.128), and the regressor form f_f = Y_f θ_f
  (5.129-5.131) in which the controller uses the *desired* output force F_d
  for F_out.  :func:`friction_force` is this model and
  :func:`friction_regressor` / :func:`friction_theta` its linear
  parametrisation; they agree to round-off.

What F_out is in the plant
--------------------------
With δ = 1 N⁻¹, φ(F) is a smoothed sign function (|φ| > 0.9 for |F| > 9 N),
so eq. 5.123 says "in presliding the friction is ±k_f, in the direction of
F_out".  That is the right feed-forward for a controller (push through the
break-away force in the direction you want to move) but no plant can use it
literally: with F_out = f_p (the pressure force) a stationary cylinder would
always lose 800 N of its holding force and the boom would sink; with F_out =
the net force on the piston (which the hydraulics does not know: it depends
on the load) the friction would still be ±800 N, more than a small net
force, and the piston would chatter instead of sticking.

In the plant (:func:`plant_friction_force`) F_out is therefore the force
carried by the presliding contact itself.  That contact is modelled as an
ideal elastic-plastic (Jenkins / Prandtl) element: its deflection y follows
the piston displacement, dy/dt = ẋ, but is limited to |y| ≤ z_ss (the
contact slips at the limit), and it carries

    F_out = f_sf,plant = k_fp y/z_ss  (y > 0),   k_fn y/z_ss  (y < 0)

i.e. [k_fp ε(F_out) + k_fn ε(-F_out)] times a bounded monotonic function of
the deflection (y/z_ss ∈ [-1, 1]) in place of φ.  At standstill (𝓛 → 1)
this is a stiff presliding spring of k_f / z_ss = 8 MN/m that balances any
net force F below break-away with the displacement F z_ss / k_f (37.5 µm
for 300 N) and, being elastic below the limit, does not creep however the
load or the piston vibrates; above 800 N it slips, the piston slides, x̃
grows and 𝓛 hands over to the sliding friction 600 N + 1800 ẋ (a
Stribeck-like drop from 800 N to 600 N over ~0.1 s, the filter time
constant of 5.127).  The bristle state z of eq. 5.122 is kept for the
Coulomb term of f_cf, as in the thesis: it reverses the Coulomb force
smoothly over a few z_ss at a velocity reversal.  Eq. 5.122 alone (a Dahl
model) would not do for the presliding branch: its |ẋ| z / z_ss term
ratchets the piston forward at every small oscillation, so a stuck piston
under a constant load creeps.  δ is used by the thesis model (controller
side) only.  The presliding element has no damping of its own (nor has the
thesis model): a stuck piston's vibration is damped by the valve flow and
by the structure.

One source for both paths
-------------------------
Every per-sample equation of the plant's friction is a plain function of
floats and of the friction vector ``fv`` (:func:`friction_vector`, layout
:data:`FRICTION_VECTOR_FIELDS`), marked :func:`~hydraulics.compiled.jitable`:
:func:`sliding_friction_n` (5.121), :func:`presliding_contact_force_n`,
:func:`plant_friction_n` (5.125 with the plant's presliding branch),
:func:`bristle_deflection_after` (5.122), :func:`filtered_speed_after`
(5.127) and :func:`presliding_deflection_after`.  The plant's step
(:func:`hydraulics.actuator.actuator_update`) runs them interpreted or
compiled with numba; the functions taking a :class:`FrictionParams` are
their Python wrappers (and the controller's side: :func:`friction_force`,
:func:`friction_regressor`, :func:`advance_friction_state`).
"""



from __future__ import annotations

import functools
import math

from hydraulics.compiled import jitable
from hydraulics.params import FrictionParams

__all__ = [
    "FRICTION_VECTOR_FIELDS",
    "advance_friction_state",
    "advance_presliding_deflection",
    "bristle_deflection_after",
    "bristle_shape",
    "filtered_speed_after",
    "friction_force",
    "friction_regressor",
    "friction_theta",
    "friction_vector",
    "monotonic_phi",
    "plant_friction_force",
    "plant_friction_n",
    "presliding_contact_force_n",
    "presliding_deflection_after",
    "presliding_friction",
    "sliding_friction",
    "sliding_friction_n",
    "switching_function",
]

#: Layout of the friction vector ``fv`` of :func:`friction_vector` (units in the names; kv = k_v Φ).
FRICTION_VECTOR_FIELDS: tuple[str, ...] = (
    "z_ss_m", "inv_z_ss_per_m", "k_cp_n", "k_cn_n", "k0_n", "kv_pos_n_s_per_m", "kv_neg_n_s_per_m", "k_fp_n",
    "k_fn_n", "delta1_s_per_m", "speed_filter_rate_per_s",
)
(F_Z_SS, F_INV_Z_SS, F_K_CP, F_K_CN, F_K0, F_KV_POS, F_KV_NEG, F_K_FP, F_K_FN, F_DELTA1,
 F_FILTER_RATE) = range(len(FRICTION_VECTOR_FIELDS))


@functools.lru_cache(maxsize=64)
def friction_vector(params: FrictionParams = FrictionParams()) -> tuple[float, ...]:
    """The friction vector ``fv`` (:data:`FRICTION_VECTOR_FIELDS`) of ``params``.

    kv_pos = k_vp Φ and kv_neg = k_vn Φ (the viscous term of eq. 5.121 is
    kv ẋ), inv_z_ss = 1 / z_ss.  A tuple (the interpreted path indexes it);
    the compiled path passes it as a float64 array.
    """
    p = params
    return (p.z_ss_m, 1.0 / p.z_ss_m, p.k_cp_n, p.k_cn_n, p.k0_n, p.k_vp_n_s_per_m * p.phi,
            p.k_vn_n_s_per_m * p.phi, p.k_fp_n, p.k_fn_n, p.delta1_s_per_m, p.speed_filter_rate_per_s)


@jitable
def bristle_shape(z_m: float, z_ss_m: float) -> float:
    """g(z, z_ss) of eq. 5.120: 1 if z ≥ z_ss, z/z_ss in between, 0 if z ≤ 0."""
    if z_m >= z_ss_m:
        return 1.0
    if z_m <= 0.0:
        return 0.0
    return z_m / z_ss_m


@jitable
def monotonic_phi(force_n: float, delta_per_n: float) -> float:
    """φ(F) = F / (1 + δ|F|) of eq. 5.124 (-)."""
    return force_n / (1.0 + delta_per_n * abs(force_n))


@jitable
def switching_function(xdot_filtered_m_s: float, delta1_s_per_m: float) -> float:
    """𝓛 = 1 / (1 + (δ₁ x̃)³) of eq. 5.126, in [0, 1] for x̃ ≥ 0."""
    a = delta1_s_per_m * xdot_filtered_m_s
    return 1.0 / (1.0 + a * a * a)


@jitable
def sliding_friction_n(fv, z_m: float, xdot_m_s: float) -> float:
    """f_cf of eq. 5.121 (N) for the friction vector ``fv``: Coulomb through z, dc offset, Stribeck/viscous.

    ``k_cp g(z) ε(z) - k_cn g(-z) ε(-z) + k_0 + [k_vp ε(ẋ) + k_vn ε(-ẋ)] Φ ẋ``,
    with g(z) = z/z_ss below saturation evaluated as k z (1/z_ss).
    """
    z_ss = fv[F_Z_SS]
    inv_zss = fv[F_INV_Z_SS]
    if z_m > 0.0:
        f_coul = fv[F_K_CP] if z_m >= z_ss else fv[F_K_CP] * z_m * inv_zss
    elif z_m < 0.0:
        f_coul = -fv[F_K_CN] if -z_m >= z_ss else fv[F_K_CN] * z_m * inv_zss
    else:
        f_coul = 0.0
    if xdot_m_s > 0.0:
        f_visc = fv[F_KV_POS] * xdot_m_s
    elif xdot_m_s < 0.0:
        f_visc = fv[F_KV_NEG] * xdot_m_s
    else:
        f_visc = 0.0
    return f_coul + fv[F_K0] + f_visc


@jitable
def presliding_contact_force_n(fv, y_m: float) -> float:
    """f_sf,plant (N): k_fp y/z_ss for y > 0, k_fn y/z_ss otherwise (y: presliding deflection, m)."""
    return (fv[F_K_FP] if y_m > 0.0 else fv[F_K_FN]) * y_m * fv[F_INV_Z_SS]


@jitable
def plant_friction_n(fv, z_m: float, y_m: float, xdot_m_s: float, xdot_filtered_m_s: float) -> float:
    """Friction the plant applies (N): ``(1 - 𝓛) f_cf(z, ẋ) + 𝓛 f_sf,plant(y)`` (eq. 5.125-5.126)."""
    lam = switching_function(xdot_filtered_m_s, fv[F_DELTA1])
    return (1.0 - lam) * sliding_friction_n(fv, z_m, xdot_m_s) + lam * presliding_contact_force_n(fv, y_m)


@jitable
def bristle_deflection_after(z_m: float, displacement_over_z_ss: float, z_ss_m: float) -> float:
    """Bristle deflection z (m) after a displacement Δx at constant ẋ: eq. 5.122 solved exactly.

    ``displacement_over_z_ss`` is ξ = Δx / z_ss (-).  For constant ẋ ≠ 0,
    eq. 5.122 relaxes z exponentially in the displacement:
    ``z → ±z_ss + (z - (±z_ss)) exp(-|ξ|)`` (the sign of ξ); ξ = 0 keeps z.
    """
    xi = displacement_over_z_ss
    if xi > 0.0:
        return z_ss_m + (z_m - z_ss_m) * math.exp(-xi)
    if xi < 0.0:
        return -z_ss_m + (z_m + z_ss_m) * math.exp(xi)
    return z_m


@jitable
def filtered_speed_after(xdot_filtered_m_s: float, xdot_m_s: float, decay: float) -> float:
    """Filtered speed x̃ (m/s) after an interval at constant ẋ: eq. 5.127 solved exactly.

    ``decay`` = exp(-rate Δt) of the interval: ``x̃ → |ẋ| + (x̃ - |ẋ|) decay``.
    """
    a = xdot_m_s if xdot_m_s >= 0.0 else -xdot_m_s
    return a + (xdot_filtered_m_s - a) * decay


@jitable
def presliding_deflection_after(y_m: float, displacement_m: float, z_ss_m: float) -> float:
    """Presliding deflection y (m) after a displacement Δx: ``clip(y + Δx, -z_ss, z_ss)``.

    Ideal elastic-plastic contact: dy/dt = ẋ while |y| < z_ss, the contact
    slips at ±z_ss.
    """
    y = y_m + displacement_m
    return z_ss_m if y > z_ss_m else (-z_ss_m if y < -z_ss_m else y)


def sliding_friction(z_m: float, xdot_m_s: float,
                     params: FrictionParams = FrictionParams()) -> float:
    """f_cf of eq. 5.121 (N): Coulomb through z, dc offset, Stribeck/viscous (:func:`sliding_friction_n`)."""
    return sliding_friction_n(friction_vector(params), z_m, xdot_m_s)


def presliding_friction(f_out_n: float, params: FrictionParams = FrictionParams()) -> float:
    """f_sf of eq. 5.123 as printed (thesis/controller form), F_out in N."""
    p = params
    k = p.k_fp_n if f_out_n > 0.0 else (p.k_fn_n if f_out_n < 0.0 else 0.0)
    return k * monotonic_phi(f_out_n, p.delta_per_n)


def friction_force(
    z_m: float,
    xdot_m_s: float,
    xdot_filtered_m_s: float,
    f_out_n: float,
    params: FrictionParams = FrictionParams(),
) -> float:
    """Total friction f_f of eq. 5.125 with the presliding branch of eq. 5.123 (N).

    This is the thesis model with an explicit output force ``f_out_n`` (the
    controller passes its desired output force F_d); it equals
    ``friction_regressor(...) · friction_theta(...)`` (to round-off).
    """
    lam = switching_function(xdot_filtered_m_s, params.delta1_s_per_m)
    return ((1.0 - lam) * sliding_friction(z_m, xdot_m_s, params)
            + lam * presliding_friction(f_out_n, params))


def plant_friction_force(
    z_m: float,
    y_m: float,
    xdot_m_s: float,
    xdot_filtered_m_s: float,
    params: FrictionParams = FrictionParams(),
) -> float:
    """Friction the plant applies (N): eq. 5.125 with the elastic-plastic presliding force.

    ``(1 - 𝓛) f_cf(z, ẋ) + 𝓛 f_sf,plant(y)``, f_sf,plant = k_fp y/z_ss for
    y > 0 and k_fn y/z_ss for y < 0 (y: presliding deflection, |y| ≤ z_ss,
    :func:`advance_presliding_deflection`); see the module docstring for why
    F_out is the presliding contact force in the plant.  The plant's step
    computes exactly this (:func:`plant_friction_n`).
    """
    return plant_friction_n(friction_vector(params), z_m, y_m, xdot_m_s, xdot_filtered_m_s)


def friction_regressor(
    z_m: float,
    xdot_m_s: float,
    xdot_filtered_m_s: float,
    f_d_n: float,
    params: FrictionParams = FrictionParams(),
) -> tuple[float, float, float, float, float, float, float]:
    """Regressor Y_f ∈ R^{1×7} of eq. 5.130 (F_d: desired output force, N).

    Uses z_ss, Φ, δ and δ₁ from ``params`` (they are not in θ_f).
    """
    p = params
    lam = switching_function(xdot_filtered_m_s, p.delta1_s_per_m)
    one = 1.0 - lam
    z_ss = p.z_ss_m
    pos = bristle_shape(z_m, z_ss) if z_m > 0.0 else 0.0
    neg = bristle_shape(-z_m, z_ss) if z_m < 0.0 else 0.0
    visc = p.phi * xdot_m_s
    ph = monotonic_phi(f_d_n, p.delta_per_n)
    return (
        one * pos,
        -one * neg,
        one,
        one * visc if xdot_m_s > 0.0 else 0.0,
        one * visc if xdot_m_s < 0.0 else 0.0,
        lam * ph if f_d_n > 0.0 else 0.0,
        lam * ph if f_d_n < 0.0 else 0.0,
    )


def friction_theta(params: FrictionParams = FrictionParams()) -> tuple[float, ...]:
    """θ_f of eq. 5.131: (k_cp, k_cn, k_0, k_vp, k_vn, k_fp, k_fn)."""
    return params.theta


def advance_friction_state(
    z_m: float,
    xdot_filtered_m_s: float,
    xdot_m_s: float,
    dt_s: float,
    params: FrictionParams = FrictionParams(),
) -> tuple[float, float]:
    """Exact update of (z, x̃) over ``dt_s`` for a constant velocity ``xdot_m_s``.

    Eq. 5.122 for constant ẋ ≠ 0 relaxes z exponentially in the displacement:
    ``z → ±z_ss + (z - (±z_ss)) exp(-|ẋ| dt / z_ss)``
    (:func:`bristle_deflection_after`); eq. 5.127 relaxes x̃ to |ẋ| with the
    rate 10 s⁻¹ (:func:`filtered_speed_after`).
    """
    z_ss = params.z_ss_m
    z1 = bristle_deflection_after(z_m, xdot_m_s * dt_s / z_ss, z_ss)
    f1 = filtered_speed_after(xdot_filtered_m_s, xdot_m_s, math.exp(-params.speed_filter_rate_per_s * dt_s))
    return z1, f1


def advance_presliding_deflection(
    y_m: float,
    xdot_m_s: float,
    dt_s: float,
    params: FrictionParams = FrictionParams(),
) -> float:
    """Exact update of the plant's presliding deflection y over ``dt_s`` (constant ẋ).

    Ideal elastic-plastic contact: dy/dt = ẋ while |y| < z_ss, the contact
    slips at ±z_ss, i.e. ``y → clip(y + ẋ dt, -z_ss, z_ss)``
    (:func:`presliding_deflection_after`).
    """
    return presliding_deflection_after(y_m, xdot_m_s * dt_s, params.z_ss_m)
