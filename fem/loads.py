"""External loads: gravity (thesis eq. 4.34) and a tip force (eq. 4.33's F).

Sign conventions.  ``θ`` is the boom angle from the horizontal, positive
raising the boom; the rotating frame has ``x`` along the undeformed beam and
the deflection ``w`` perpendicular to it, positive in the direction of
increasing ``θ``.  A material point at radius ``X`` is at height
``X sin θ + w cos θ``, so gravity has the transverse component
``-g cos θ`` and the gravity potential of beam and tip mass is

    V_g(θ, q) = g sin θ · S + g cos θ · rᵀ q,

with ``S`` = :attr:`FEModel.first_moment_kg_m` and ``r`` =
:attr:`FEModel.unit_load_kg` (exact for the interpolated deflection field).
The gravity vector ``G`` of eq. 4.33 is ``∂V_g/∂[θ, q]``.
"""

from __future__ import annotations

import numpy as np

from fem._validate import check_finite
from fem.assembly import FEModel
from fem.constants import GRAVITY_M_S2

__all__ = ["gravity_load", "gravity_potential_j", "tip_force_load", "DEFAULT_GRAVITY_M_S2"]

#: Default gravity (m/s²): the project constant :data:`fem.constants.GRAVITY_M_S2`,
#: kept under this name because fem exports it.
DEFAULT_GRAVITY_M_S2 = GRAVITY_M_S2


def _flexible_vector(model: FEModel, q: np.ndarray | None, name: str = "q") -> np.ndarray:
    if q is None:
        return np.zeros(model.n_flexible)
    v = np.asarray(q, dtype=float)
    if v.shape != (model.n_flexible,):
        raise ValueError(f"{name} must have shape ({model.n_flexible},), got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v!r}")
    return v


def gravity_load(
    model: FEModel,
    theta_rad: float,
    q: np.ndarray | None = None,
    *,
    gravity_m_s2: float = DEFAULT_GRAVITY_M_S2,
) -> np.ndarray:
    """Generalized gravity vector ``G`` of eq. 4.33 over ``[θ, v1, φ1, ..., vN, φN]``.

    Parameters
    ----------
    model : FEModel
    theta_rad : float
        Boom angle ``θ`` from the horizontal (rad).
    q : numpy.ndarray, shape (2N,), optional
        Flexible DOFs (m, rad); only the θ entry depends on it.  Default zero.
    gravity_m_s2 : float, optional
        ``g`` (m/s²).

    Returns
    -------
    numpy.ndarray, shape (2N+1,)
        ``G[0] = g cos θ · S - g sin θ · rᵀq`` (N m, gravity torque about the
        axis), ``G[1:] = g cos θ · r`` (N, N m): the assembled consistent
        element loads (eq. 4.34, corrected, see
        :func:`fem.elements.element_gravity_load`) of the transverse
        component ``g cos θ`` plus the tip-load weight on ``v_N``.  It enters
        the equation of motion as ``M q̈ + C q̇ + K q = F - G``.
    """
    theta = check_finite("theta_rad", theta_rad)
    g = check_finite("gravity_m_s2", gravity_m_s2)
    qf = _flexible_vector(model, q)
    r = model.unit_load_kg
    out = np.empty(model.n_flexible + 1)
    out[0] = g * np.cos(theta) * model.first_moment_kg_m - g * np.sin(theta) * float(r @ qf)
    out[1:] = g * np.cos(theta) * r
    return out


def gravity_potential_j(
    model: FEModel,
    theta_rad: np.ndarray | float,
    q: np.ndarray,
    *,
    gravity_m_s2: float = DEFAULT_GRAVITY_M_S2,
) -> np.ndarray:
    """Gravity potential ``V_g = g sin θ S + g cos θ rᵀq`` (J), vectorized.

    Parameters
    ----------
    theta_rad : float or numpy.ndarray, shape (n,)
    q : numpy.ndarray, shape (2N,) or (n, 2N)

    Returns
    -------
    numpy.ndarray, shape () or (n,)
    """
    g = check_finite("gravity_m_s2", gravity_m_s2)
    theta = np.asarray(theta_rad, dtype=float)
    qq = np.asarray(q, dtype=float)
    if qq.shape[-1] != model.n_flexible:
        raise ValueError(f"q must have last dimension {model.n_flexible}, got shape {qq.shape}")
    return g * np.sin(theta) * model.first_moment_kg_m + g * np.cos(theta) * (qq @ model.unit_load_kg)


def tip_force_load(model: FEModel, force_n: float) -> np.ndarray:
    """Generalized force of a transverse force at the free end, over ``[θ, q]``.

    Parameters
    ----------
    force_n : float
        Force (N) on the tip, perpendicular to the undeformed beam, positive
        along ``+w`` (the direction of increasing θ).

    Returns
    -------
    numpy.ndarray, shape (2N+1,)
        ``f (l0 + l)`` on θ (N m) and ``f`` on ``v_N`` (N).
    """
    f = check_finite("force_n", force_n)
    out = np.zeros(model.n_flexible + 1)
    out[0] = f * model.beam.outer_radius_m
    out[1 + model.tip_deflection_index] = f
    return out
