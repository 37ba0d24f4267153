"""Closed-form references for the uniform clamped-free (cantilever) beam.

Used to verify the FE model: natural frequencies of an Euler-Bernoulli
cantilever with a tip body (mass ``M``, rotary inertia ``J`` about its centre,
at the free end) and the static tip deflection/slope under self-weight plus a
tip weight.  Non-rotating (θ fixed), no hub.

With ``r = M/(ρL)``, ``j = J/(ρL³)`` and ``β⁴ = ω² ρ L⁴ / EI`` the
characteristic equation is

    1 + cos β cosh β + r β (cos β sinh β - sin β cosh β)
      - j β³ (cosh β sin β + sinh β cos β) + r j β⁴ (1 - cos β cosh β) = 0,

which reduces for ``j = 0`` to the point-mass equation
``1 + cos β cosh β + r β (cos β sinh β - sin β cosh β) = 0`` and for
``r = j = 0`` to ``1 + cos β cosh β = 0`` (β₁ = 1.8751, β₂ = 4.6941, …).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize

from fem._validate import check_count, check_real
from fem.constants import GRAVITY_M_S2

__all__ = [
    "clamped_free_beta",
    "clamped_free_frequencies_rad_s",
    "frequency_equation",
    "static_tip_deflection_m",
    "static_tip_slope_rad",
]


def frequency_equation(beta: float, mass_ratio: float, inertia_ratio: float = 0.0) -> float:
    """Characteristic function of the cantilever with a tip body, divided by ``cosh β``.

    Dividing by ``cosh β`` (> 0) keeps the roots and the sign pattern while
    keeping the value O(1 + rβ + jβ³ + rjβ⁴) instead of growing like ``e^β``.

    Parameters
    ----------
    beta : float
        ``β = L (ω² ρ / EI)^{1/4}`` (-).
    mass_ratio : float
        ``r = m_tip / (ρ L)`` (-).
    inertia_ratio : float, optional
        ``j = I_t / (ρ L³)`` (-).
    """
    b = float(beta)
    c, s = math.cos(b), math.sin(b)
    sech, tanh = 1.0 / math.cosh(b), math.tanh(b)
    r, j = float(mass_ratio), float(inertia_ratio)
    return (
        sech
        + c
        + r * b * (c * tanh - s)
        - j * b**3 * (s + tanh * c)
        + r * j * b**4 * (sech - c)
    )


def clamped_free_beta(n_modes: int, *, mass_ratio: float = 0.0, inertia_ratio: float = 0.0) -> np.ndarray:
    """The first ``n_modes`` roots ``β_n`` of :func:`frequency_equation`, ascending.

    Roots are bracketed by a sign scan of the scaled characteristic function
    on a grid of spacing π/256 from 0 (where it equals 2 > 0) and polished
    with Brent's method; consecutive roots are about π apart for every
    ``r, j >= 0`` (the first one tends to ``(3/r)^{1/4}`` for large ``r``), so
    no root is skipped.

    Parameters
    ----------
    n_modes : int
        Number of roots, >= 1.
    mass_ratio : float, optional
        ``r = m_tip / (ρ L) >= 0``.
    inertia_ratio : float, optional
        ``j = I_t / (ρ L³) >= 0``.

    Returns
    -------
    numpy.ndarray, shape (n_modes,)
    """
    n = check_count("n_modes", n_modes, minimum=1)
    r = check_real("mass_ratio", mass_ratio, positive=False)
    j = check_real("inertia_ratio", inertia_ratio, positive=False)
    step = math.pi / 256.0
    roots: list[float] = []
    lo, f_lo = 0.0, 2.0
    # A small first root (large r or j) lies below the first grid point:
    # refine the scan near 0 geometrically.
    for b in np.concatenate([np.geomspace(1e-6, step, 64)[:-1], step * np.arange(1, 256 * (n + 2))]):
        f_b = frequency_equation(b, r, j)
        if f_b == 0.0:
            roots.append(float(b))
        elif f_lo * f_b < 0.0:
            roots.append(scipy.optimize.brentq(frequency_equation, lo, b, args=(r, j), xtol=1e-15, rtol=1e-15))
        if len(roots) == n:
            return np.array(roots)
        lo, f_lo = b, f_b
    raise RuntimeError(f"found only {len(roots)} of {n} roots")  # pragma: no cover


def clamped_free_frequencies_rad_s(
    length_m: float,
    bending_stiffness_n_m2: float,
    mass_per_length_kg_m: float,
    *,
    tip_mass_kg: float = 0.0,
    tip_inertia_kg_m2: float = 0.0,
    n_modes: int = 3,
) -> np.ndarray:
    """Natural circular frequencies ``ω_n = β_n² sqrt(EI / (ρ L⁴))`` (rad/s).

    Parameters
    ----------
    length_m : float
        ``L`` (m).
    bending_stiffness_n_m2 : float
        ``EI`` (N m²).
    mass_per_length_kg_m : float
        ``ρ`` (kg/m).
    tip_mass_kg : float, optional
        Point mass at the free end (kg).
    tip_inertia_kg_m2 : float, optional
        Rotary inertia of the tip body about its centre (kg m²).
    n_modes : int, optional

    Returns
    -------
    numpy.ndarray, shape (n_modes,)
    """
    length = check_real("length_m", length_m, positive=True)
    ei = check_real("bending_stiffness_n_m2", bending_stiffness_n_m2, positive=True)
    rho = check_real("mass_per_length_kg_m", mass_per_length_kg_m, positive=True)
    m = check_real("tip_mass_kg", tip_mass_kg, positive=False)
    jt = check_real("tip_inertia_kg_m2", tip_inertia_kg_m2, positive=False)
    beta = clamped_free_beta(n_modes, mass_ratio=m / (rho * length), inertia_ratio=jt / (rho * length**3))
    return beta**2 * math.sqrt(ei / (rho * length**4))


def static_tip_deflection_m(
    length_m: float,
    bending_stiffness_n_m2: float,
    mass_per_length_kg_m: float,
    *,
    tip_mass_kg: float = 0.0,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> float:
    """Magnitude of the cantilever tip deflection under self-weight and a tip weight (m).

    ``m g L³/(3EI) + ρ g L⁴/(8EI)``; for a boom at angle θ multiply ``g`` by
    ``cos θ``.  The deflection is in the direction of gravity.
    """
    length = check_real("length_m", length_m, positive=True)
    ei = check_real("bending_stiffness_n_m2", bending_stiffness_n_m2, positive=True)
    rho = check_real("mass_per_length_kg_m", mass_per_length_kg_m, positive=True)
    m = check_real("tip_mass_kg", tip_mass_kg, positive=False)
    g = check_real("gravity_m_s2", gravity_m_s2, positive=False)
    return m * g * length**3 / (3.0 * ei) + rho * g * length**4 / (8.0 * ei)


def static_tip_slope_rad(
    length_m: float,
    bending_stiffness_n_m2: float,
    mass_per_length_kg_m: float,
    *,
    tip_mass_kg: float = 0.0,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> float:
    """Magnitude of the cantilever tip slope under self-weight and a tip weight (rad).

    ``m g L²/(2EI) + ρ g L³/(6EI)``.
    """
    length = check_real("length_m", length_m, positive=True)
    ei = check_real("bending_stiffness_n_m2", bending_stiffness_n_m2, positive=True)
    rho = check_real("mass_per_length_kg_m", mass_per_length_kg_m, positive=True)
    m = check_real("tip_mass_kg", tip_mass_kg, positive=False)
    g = check_real("gravity_m_s2", gravity_m_s2, positive=False)
    return m * g * length**2 / (2.0 * ei) + rho * g * length**3 / (6.0 * ei)
