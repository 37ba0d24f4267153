"""Modal analysis of the clamped-free (θ fixed) beam: ``K_qq φ = ω² M_qq φ``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fem._validate import check_count
from fem.assembly import FEModel
from fem.damping import modal_damping_ratios

__all__ = ["Modes", "modal_analysis"]


@dataclass(frozen=True, eq=False)
class Modes:
    """Natural modes of the clamped beam.

    Attributes
    ----------
    omega_rad_s : numpy.ndarray, shape (n,)
        Circular natural frequencies, ascending (rad/s).
    shapes : numpy.ndarray, shape (2N, n)
        Mode shapes over the flexible DOFs, column ``i`` for mode ``i``,
        mass-normalized (``Φᵀ M_qq Φ = I``, so ``Φᵀ K_qq Φ = diag(ω²)``;
        units m/√kg for deflections, rad/√kg for slopes), signed so that the
        tip deflection is >= 0.
    damping_ratios : numpy.ndarray, shape (n,), or None
        Modal damping ratios (-) of the Rayleigh pair passed to
        :func:`modal_analysis`, else None.
    """

    omega_rad_s: np.ndarray
    shapes: np.ndarray
    damping_ratios: np.ndarray | None = None

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies ``ω / 2π`` (Hz)."""
        return self.omega_rad_s / (2.0 * np.pi)


def modal_analysis(
    model: FEModel,
    *,
    n_modes: int | None = None,
    rayleigh: tuple[float, float] | None = None,
) -> Modes:
    """Solve the generalized symmetric eigenproblem ``K_qq φ = ω² M_qq φ``.

    Parameters
    ----------
    model : FEModel
        Consistent or lumped; only ``M_qq`` and ``K_qq`` are used (θ fixed,
        i.e. the non-rotating clamped-free beam).
    n_modes : int, optional
        Number of lowest modes (default all ``2N``).
    rayleigh : (float, float), optional
        ``(α, β)`` of eq. 4.35; if given the modal damping ratios are returned.

    Returns
    -------
    Modes

    Notes
    -----
    ``eigh`` reduces the problem with the Cholesky factor of ``M_qq``; the
    relative error of ω₁ has a round-off floor of order ``ε ω_max²/ω₁²``, far
    below the discretization error of practical meshes (the size for the
    project's boom: docs/components.md (fem/modal.py, "Round-off floor of eigh")).
    """
    n_all = model.n_flexible
    n = n_all if n_modes is None else check_count("n_modes", n_modes, minimum=1)
    if n > n_all:
        raise ValueError(f"n_modes must be <= {n_all} (2 N), got {n_modes!r}")
    lam, phi = scipy.linalg.eigh(model.k_qq, model.m_qq, subset_by_index=[0, n - 1])
    if np.any(lam <= 0.0):
        raise ValueError(f"non-positive eigenvalue {lam.min()!r}: K_qq or M_qq is not definite")
    # Deterministic sign: tip deflection >= 0 (or, should it vanish, the
    # largest entry of the shape).
    tip = phi[model.tip_deflection_index]
    largest = phi[np.abs(phi).argmax(axis=0), np.arange(n)]
    ref = np.where(np.abs(tip) > 1e-9 * np.abs(largest), tip, largest)
    phi = phi * np.where(ref < 0.0, -1.0, 1.0)
    omega = np.sqrt(lam)
    zeta = None if rayleigh is None else modal_damping_ratios(omega, *rayleigh)
    for a in (omega, phi) + (() if zeta is None else (zeta,)):
        a.flags.writeable = False
    return Modes(omega_rad_s=omega, shapes=phi, damping_ratios=zeta)
