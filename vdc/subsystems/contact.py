"""Object with a unilateral constraint: constraint description and hybrid required velocity.

Constraint description (seed 002 eq. 2-7, after De Luca and Manes 1994).  An
object {O} constrained in ``γ`` of its 6 directions has

    ^O X = T χ                                                  (eq. 2)
    ^O F = ^O U_C ^C F − Y_m φ_m − Y_f φ_f                      (eq. 3)
    Y_f# Y_f = I_γ,   [T  Y_f#ᵀ]⁻¹ = [Ωᵀ; Y_fᵀ]                  (eq. 6)
    ^O X = T χ + Y_f#ᵀ χ_f                                      (eq. 7)

with ``T ∈ R^{6×(6−γ)}``, ``Y_f ∈ R^{6×γ}`` and ``Tᵀ Y_f = 0`` (Remark 2.1);
so ``χ = Ωᵀ ^O X`` and ``χ_f = Y_fᵀ ^O X`` (``χ_f = 0`` while the contact
holds).  :func:`plane_contact` builds ``T`` and ``Y_f`` of a face contact with
a plane (seed 002 Sec. 4, for any pose of the plane in {O}).

Hybrid required velocity with filtered contact forces (seed 002 eq. 24-27)::

    η̇ + C η = C [Tᵀ; Y_f#] ^O U_C ^C F                         (eq. 24)
    η_mz = dead zone of η_m with widths Z                       (eq. 25)
    ^O X_r = T (χ_r − A_m η_mz) + Y_f#ᵀ (χ_fr − A_f η_f)        (eq. 26)
    χ*_r = χ_r − A_m η_mz                                       (eq. 27)
    χ̇_fr + C_f χ_fr = A_f C_f Y_f# ^O F*_r                      (text after Remark 3.2)

and seed 001's one-direction form (eq. 33-40): ``χ̇_r = χ̇_d + λ_χ (χ_d − χ)``,
``^G V_r = diag(R, R)(N_s χ̇_r + N_f a_f (φ̃_d − φ̃))`` with first-order filtered
``φ̃_d``, ``φ̃`` (eq. 35-36), ``^G F_r = diag(R, R)(N_s ψ̂ + N_f φ_d)``,
``ψ̂ = Y_s θ̂_s`` with ``Y_s = ψ`` and ``θ̂_s`` adapted by the projection
function driven by ``s_s = Y_s (χ̇_r − χ̇)``.

The first-order filters are discretized exactly for an input held over the
sample (zero-order hold): ``η⁺ = u + (η − u) e^{−c T}`` elementwise, so a
constant input is tracked without discretization error.  Diagonal gain
matrices (``C``, ``A_m``, ``A_f``, ``Z``) are passed as their diagonals.
Units: velocities [m/s; rad/s], forces [N; N m], ``A`` in (m/s)/N or
(rad/s)/(N m), ``C`` in 1/s.  No mujoco import; plain numpy.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from vdc.adaptation import projection_step

__all__ = [
    "planar_hybrid_velocity",
    "constrained_required_velocity",
    "constraint_description",
    "contact_required_force",
    "contact_required_velocity",
    "dead_zone",
    "filter_step",
    "force_coordinates",
    "force_design_step",
    "hybrid_required_velocity",
    "object_adaptation_drive",
    "object_required_net_force",
    "omega_matrix",
    "plane_contact",
    "pseudo_inverse",
    "psi_adaptation_step",
    "split_contact_force",
    "velocity_coordinates",
]

#: Face contact with a plane, in the plane's frame {P} (z normal; seed 002 Sec. 4):
#: free v_x, v_y, ω_z; constrained v_z, ω_x, ω_y.
_PLANE_FREE = (0, 1, 5)
_PLANE_CONSTRAINED = (2, 3, 4)


def plane_contact(u_o_p: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``T`` and ``Y_f`` in {O} of a face contact with a plane whose frame {P} has its z axis normal.

    In {P} (seed 002 Sec. 4): ``T_P = [e_1, e_2, e_6]``, ``Y_fP = [e_3, e_4, e_5]``.
    In {O}: ``T = ^P U_Oᵀ T_P`` (velocities, thesis eq. 3.3) and
    ``Y_f = ^O U_P Y_fP`` (forces, eq. 3.4), so ``Tᵀ Y_f = T_Pᵀ Y_fP = 0``.

    Parameters
    ----------
    u_o_p : array_like, shape (6, 6)
        ``^O U_P`` (:func:`vdc.spatial.u_matrix` of the plane frame's pose in {O}).

    Returns
    -------
    t : ndarray, shape (6, 3)
    y_f : ndarray, shape (6, 3)
    """
    u = np.asarray(u_o_p, dtype=float)
    if u.shape != (6, 6):
        raise ValueError(f"u_o_p must have shape (6, 6), got {u.shape}")
    eye = np.eye(6)
    t = np.linalg.solve(u.T, eye[:, list(_PLANE_FREE)])  # ^P U_Oᵀ = (^O U_P)⁻ᵀ
    return t, u @ eye[:, list(_PLANE_CONSTRAINED)]


def pseudo_inverse(y_f: ArrayLike) -> NDArray[np.float64]:
    """``Y_f# = (Y_fᵀ Y_f)⁻¹ Y_fᵀ`` (a left inverse: ``Y_f# Y_f = I_γ``, seed 002 after eq. 5), shape (γ, 6)."""
    y = np.asarray(y_f, dtype=float)
    return np.linalg.solve(y.T @ y, y.T)


def omega_matrix(t: ArrayLike, y_f_pinv: ArrayLike) -> NDArray[np.float64]:
    """``Ω`` of seed 002 eq. 6: the first ``6−γ`` rows of ``[T  Y_f#ᵀ]⁻¹`` transposed, shape (6, 6−γ)."""
    tm = np.asarray(t, dtype=float)
    inv = np.linalg.inv(np.hstack([tm, np.asarray(y_f_pinv, dtype=float).T]))
    return inv[: tm.shape[1]].T.copy()


def constraint_description(t: ArrayLike, y_f: ArrayLike, y_f_pinv: ArrayLike | None = None, *,
                           tol: float = 1e-10) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                        NDArray[np.float64], NDArray[np.float64]]:
    """Checked ``(T, Y_f, Y_f#, Ω)`` of seed 002 eq. 2-7.

    Parameters
    ----------
    t : array_like, shape (6, 6−γ)
        ``T`` of rank ``6−γ``, ``0 < γ < 6``.
    y_f : array_like, shape (6, γ)
        ``Y_f`` of rank ``γ`` with ``Tᵀ Y_f = 0`` (Remark 2.1).
    y_f_pinv : array_like, shape (γ, 6), optional
        A chosen ``Y_f#`` with ``Y_f# Y_f = I`` (seed 002 Sec. 4 uses ``Y_fᵀ``);
        default :func:`pseudo_inverse`.
    tol : float, keyword-only
        Tolerance of the checks, relative to the largest entry.

    Raises
    ------
    ValueError
        Naming the violated condition and its size.
    """
    tm, ym = np.asarray(t, dtype=float), np.asarray(y_f, dtype=float)
    if tm.ndim != 2 or ym.ndim != 2 or tm.shape[0] != 6 or ym.shape[0] != 6 or tm.shape[1] + ym.shape[1] != 6 \
            or not 0 < ym.shape[1] < 6:
        raise ValueError(f"T and Y_f must be 6×(6−γ) and 6×γ with 0 < γ < 6, got {tm.shape} and {ym.shape}")
    scale = max(np.abs(tm).max(), np.abs(ym).max(), 1e-300)
    if np.linalg.matrix_rank(tm) != tm.shape[1] or np.linalg.matrix_rank(ym) != ym.shape[1]:
        raise ValueError(f"T and Y_f must have full column rank, got ranks {np.linalg.matrix_rank(tm)} "
                         f"and {np.linalg.matrix_rank(ym)}")
    ortho = np.abs(tm.T @ ym).max()
    if ortho > tol * scale * scale:
        raise ValueError(f"T and Y_f are not orthogonal: max |Tᵀ Y_f| = {ortho:.3g} (seed 002 Remark 2.1)")
    pinv = pseudo_inverse(ym) if y_f_pinv is None else np.asarray(y_f_pinv, dtype=float)
    if pinv.shape != (ym.shape[1], 6):
        raise ValueError(f"y_f_pinv must have shape ({ym.shape[1]}, 6), got {pinv.shape}")
    left = np.abs(pinv @ ym - np.eye(ym.shape[1])).max()
    if left > tol:
        raise ValueError(f"y_f_pinv of shape {pinv.shape} is not a left inverse of Y_f (max |Y_f# Y_f − I| = {left:.3g})")
    return tm, ym, pinv, omega_matrix(tm, pinv)


def velocity_coordinates(omega: NDArray[np.float64], y_f: NDArray[np.float64],
                         x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``χ = Ωᵀ ^O X`` and ``χ_f = Y_fᵀ ^O X`` (seed 002 eq. 6-7), shapes (6−γ,) and (γ,)."""
    return omega.T @ x, y_f.T @ x


def force_coordinates(t: NDArray[np.float64], y_f_pinv: NDArray[np.float64],
                      f_o: NDArray[np.float64]) -> NDArray[np.float64]:
    """The filter input of seed 002 eq. 24, ``[Tᵀ; Y_f#] ^O F`` with ``^O F = ^O U_C ^C F``, shape (6,)."""
    return np.concatenate([t.T @ f_o, y_f_pinv @ f_o])


def filter_step(eta: NDArray[np.float64], u_in: NDArray[np.float64], c_per_s: NDArray[np.float64],
                dt_s: float) -> NDArray[np.float64]:
    """One sample of ``η̇ + C η = C u`` (seed 002 eq. 24; seed 001 eq. 35-36), exact for a held input.

    ``η⁺ = u + (η − u) e^{−c T}`` elementwise; ``c_per_s`` is the diagonal of ``C`` (1/s, > 0).
    """
    decay = np.exp(-c_per_s * dt_s)
    return u_in + (eta - u_in) * decay


def dead_zone(eta_m: NDArray[np.float64], widths: NDArray[np.float64]) -> NDArray[np.float64]:
    """``η_mz`` of seed 002 eq. 25: ``η − Z`` above ``Z``, ``η + Z`` below ``−Z``, else 0 (widths ``Z ≥ 0``)."""
    out = np.zeros_like(eta_m)
    for i in range(eta_m.shape[0]):
        e, z = eta_m[i], widths[i]
        if e > z:
            out[i] = e - z
        elif e < -z:
            out[i] = e + z
    return out


def hybrid_required_velocity(t: NDArray[np.float64], y_f_pinv: NDArray[np.float64], chi_r: NDArray[np.float64],
                             eta_mz: NDArray[np.float64], a_m: NDArray[np.float64], chi_fr: NDArray[np.float64],
                             eta_f: NDArray[np.float64],
                             a_f: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``^O X_r`` (seed 002 eq. 26) and ``χ*_r`` (eq. 27).

    Parameters
    ----------
    t : ndarray, shape (6, 6−γ)
    y_f_pinv : ndarray, shape (γ, 6)
    chi_r : ndarray, shape (6−γ,)
        Required free-motion velocity coordinates (e.g. ``χ_d + Λ ε``).
    eta_mz : ndarray, shape (6−γ,)
        Dead-zoned filtered motion-space forces (eq. 25).
    a_m : ndarray, shape (6−γ,)
        Diagonal of ``A_m`` (small, > 0).
    chi_fr : ndarray, shape (γ,)
        The force design vector (:func:`force_design_step`).
    eta_f : ndarray, shape (γ,)
        Filtered constraint-space forces (eq. 24).
    a_f : ndarray, shape (γ,)
        Diagonal of ``A_f``.

    Returns
    -------
    x_r : ndarray, shape (6,)
    chi_r_star : ndarray, shape (6−γ,)
    """
    chi_star = chi_r - a_m * eta_mz
    return t @ chi_star + y_f_pinv.T @ (chi_fr - a_f * eta_f), chi_star


def force_design_step(chi_fr: NDArray[np.float64], y_f_pinv: NDArray[np.float64], f_star_r: NDArray[np.float64],
                      a_f: NDArray[np.float64], c_f_per_s: NDArray[np.float64], dt_s: float) -> NDArray[np.float64]:
    """One sample of ``χ̇_fr + C_f χ_fr = A_f C_f Y_f# ^O F*_r`` (seed 002, text after Remark 3.2), shape (γ,)."""
    return filter_step(chi_fr, a_f * (y_f_pinv @ f_star_r), c_f_per_s, dt_s)


def object_required_net_force(y_o: NDArray[np.float64], theta_o: NDArray[np.float64], y_m: NDArray[np.float64],
                              theta_m: NDArray[np.float64], y_f: NDArray[np.float64], phi_fr: NDArray[np.float64],
                              k_o: NDArray[np.float64], x_r: NDArray[np.float64],
                              x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``^O F*_r = Y_O θ̂_O + Y_m θ̂_m + Y_f φ_fr`` (seed 002 eq. 9) and ``^O F_r = ^O F*_r + K_O (X_r − X)`` (eq. 8).

    ``y_o`` (6×13) is :func:`vdc.subsystems.rigid_body.regressor` evaluated with
    ``^O X*_r = T χ*_r`` and its derivative (eq. 10-11); ``y_m`` (6×p) the
    environment regressor of eq. 5.  Returns ``(F*_r, F_r)``, both shape (6,).
    """
    f_star = y_o @ theta_o + y_m @ theta_m + y_f @ phi_fr
    return f_star, f_star + k_o @ (x_r - x)


def object_adaptation_drive(y: NDArray[np.float64], t: NDArray[np.float64], chi_r_star: NDArray[np.float64],
                            chi: NDArray[np.float64]) -> NDArray[np.float64]:
    """``s_j = (Y)_jᵀ T (χ*_r − χ)`` of seed 002 eq. 13-14, one per column of ``y`` (``Y_O`` or ``Y_m``)."""
    return y.T @ (t @ (chi_r_star - chi))


# ----------------------------------------------------------------------------------------------
# Seed 001 eq. 24-26, 33-40: one motion and one force direction in a contact frame {C}
# ----------------------------------------------------------------------------------------------
def _diag2(rot: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.zeros((6, 6))
    out[:3, :3] = rot
    out[3:, 3:] = rot
    return out


def split_contact_force(n_s: NDArray[np.float64], n_f: NDArray[np.float64],
                        f_c: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``ψ = N_sᵀ ^C F`` and ``φ = N_fᵀ ^C F`` (seed 001 eq. 24-25); ``N_s`` (6, p), ``N_f`` (6, q)."""
    return n_s.T @ f_c, n_f.T @ f_c


def constrained_required_velocity(chi_dot_d: NDArray[np.float64], chi_d: NDArray[np.float64],
                                  chi: NDArray[np.float64], lambda_per_s: NDArray[np.float64]) -> NDArray[np.float64]:
    """``χ̇_r = χ̇_d + λ_χ (χ_d − χ)`` (seed 001 eq. 33), m/s (or rad/s)."""
    return chi_dot_d + lambda_per_s * (chi_d - chi)


def contact_required_velocity(r_g_c: NDArray[np.float64], n_s: NDArray[np.float64], n_f: NDArray[np.float64],
                              chi_dot_r: NDArray[np.float64], a_f: NDArray[np.float64],
                              phi_d_filt: NDArray[np.float64], phi_filt: NDArray[np.float64]) -> NDArray[np.float64]:
    """``^G V_r = diag(^G R_C, ^G R_C)(N_s χ̇_r + N_f a_f (φ̃_d − φ̃))`` (seed 001 eq. 34), shape (6,).

    ``φ̃_d``, ``φ̃`` are the first-order filtered desired and measured contact
    forces (eq. 35-36, :func:`filter_step` with ``c_f``); ``a_f`` in (m/s)/N.
    """
    return _diag2(r_g_c) @ (n_s @ chi_dot_r + n_f @ (a_f * (phi_d_filt - phi_filt)))


def contact_required_force(r_g_c: NDArray[np.float64], n_s: NDArray[np.float64], n_f: NDArray[np.float64],
                           psi_hat: NDArray[np.float64], phi_d: NDArray[np.float64]) -> NDArray[np.float64]:
    """``^G F_r = diag(^G R_C, ^G R_C)(N_s ψ̂ + N_f φ_d)`` (seed 001 eq. 37), shape (6,), [N; N m]."""
    return _diag2(r_g_c) @ (n_s @ psi_hat + n_f @ phi_d)


def psi_adaptation_step(theta_s: float, psi: float, chi_dot_r: float, chi_dot: float, gain: float,
                        lower: float, upper: float, dt_s: float) -> tuple[float, float]:
    """Seed 001 eq. 38-40 for one motion direction: ``θ̂_s⁺`` and ``ψ̂ = Y_s θ̂_s⁺``.

    ``Y_s = ψ`` (eq. 27, ``θ_s = 1``), ``s_s = Y_s (χ̇_r − χ̇)`` (eq. 39) and
    ``θ̂_s = P(s_s, ρ_s, θ_s−, θ_s+)`` (eq. 40) stepped by
    :func:`vdc.adaptation.projection_step` (explicit Euler, clipped).

    Parameters
    ----------
    theta_s : float
        Present θ̂_s (dimensionless).
    psi : float
        Measured motion-space contact force ψ (N).
    chi_dot_r, chi_dot : float
        Required and actual velocity along the motion direction (m/s).
    gain : float
        ρ_s > 0 (1/(N m)).
    lower, upper : float
        Bounds of θ̂_s.
    dt_s : float
        Sample time (s).
    """
    if not (math.isfinite(gain) and gain > 0.0):
        raise ValueError(f"gain must be a finite number > 0, got {gain!r}")
    s_s = psi * (chi_dot_r - chi_dot)
    nxt = projection_step(theta_s, s_s, gain, lower, upper, dt_s)
    return nxt, psi * nxt


def planar_hybrid_velocity(delta_f: float, chi_d: float, chi_dot_d: float, chi: float, phi_d_filtered: float,
                           phi_filtered: float, y_d: float, y_dot_d: float, y: float, *, lambda_chi: float,
                           a_f: float) -> tuple[float, float]:
    """Seed 001 eq. 33-34 in the plane, one motion and one force direction: ``(χ̇_r, v_{y,r})``.

    ``χ̇_r = χ̇_d + λ_χ (χ_d − χ)`` along the motion direction (eq. 33); along the
    force direction ``a_f (φ̃_d − φ̃)`` of the filtered forces (eq. 34, eq. 35-36:
    :class:`vdc.filters.FirstOrderLag`) in constrained motion (``δ_f = 1``), or
    position tracking ``ẏ_d + λ_χ (y_d − y)`` in free space (``δ_f = 0``).  Units:
    m, m/s, N; λ_χ 1/s, a_f m/(s N).
    """
    chi_r_dot = chi_dot_d + lambda_chi * (chi_d - chi)
    if delta_f > 0.5:
        return chi_r_dot, a_f * (phi_d_filtered - phi_filtered)
    return chi_r_dot, y_dot_d + lambda_chi * (y_d - y)
