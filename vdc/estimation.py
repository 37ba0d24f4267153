"""Generic building blocks of linear state estimators (Kalman/Riccati observers).

Nothing here knows about the boom: every function works on plain matrices of
a continuous model ``ẋ = A x + B u + G w``, ``y = C x + D u + v`` with white
process noise of intensity ``W`` (``Q = G W Gᵀ``) and white measurement noise
of intensity ``R``.  :mod:`systems.boom.controllers.vdc.observer` assembles the boom's modal model and
uses these steps for its gain design and discretisation; any other estimator
(another flexible link, a cart-arm) can reuse them.

Steps, in the order an observer design uses them:

* :func:`modal_truncation` - lowest modes of ``K φ = λ M φ`` with a fixed sign
  convention (the reduced model's coordinates);
* :func:`white_noise_sigma` / :func:`measurement_noise_intensity` /
  :func:`process_noise_intensity` - noise intensities from sensor densities
  and noise input directions;
* :func:`continuous_kalman_gain` - ``L = P Cᵀ R⁻¹`` from the filter algebraic
  Riccati equation, solved in scaled units;
* :func:`discretise_observer` - exact zero- or first-order-hold
  discretisation of ``x̂̇ = (A − LC) x̂ + [B − LD, L] [u; y]``;
* :func:`zoh_transition` - exact ZOH of an open-loop model (one-step
  predictions);
* :func:`design_linear_observer` - the last three in one call.

Pure numpy/scipy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np
import scipy.linalg

__all__ = [
    "HOLDS",
    "LinearObserverDesign",
    "check_positive",
    "continuous_kalman_gain",
    "design_linear_observer",
    "discretise_observer",
    "measurement_noise_intensity",
    "modal_truncation",
    "process_noise_intensity",
    "readonly",
    "white_noise_sigma",
    "zoh_transition",
]

#: Signal holds between samples that :func:`discretise_observer` supports.
HOLDS = ("foh", "zoh")


def check_positive(name: str, value: float, *, allow_zero: bool = False) -> float:
    """``float(value)`` if it is finite and > 0 (>= 0 with ``allow_zero``), else ValueError.

    Parameters
    ----------
    name : str
        Used in the error message.
    value : float
    allow_zero : bool, keyword-only
        Accept 0.

    Returns
    -------
    float
    """
    v = float(value)
    ok = (v >= 0.0) if allow_zero else (v > 0.0)
    if not (ok and math.isfinite(v)):
        raise ValueError(f"{name} must be a finite number {'>=' if allow_zero else '>'} 0, got {value!r}")
    return v


def readonly(*arrays: np.ndarray) -> None:
    """Mark arrays read-only (in place), so that a shared design cannot be changed by accident."""
    for arr in arrays:
        arr.flags.writeable = False


# -- model reduction ---------------------------------------------------------------


def modal_truncation(
    stiffness: np.ndarray,
    mass: np.ndarray,
    n_modes: int,
    *,
    sign_dof: int | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lowest ``n_modes`` modes of the generalised eigenproblem ``K φ = λ M φ``.

    Parameters
    ----------
    stiffness, mass : ndarray, shape (n, n)
        Symmetric ``K`` and symmetric positive definite ``M``.
    n_modes : int
        Modes kept (1 <= n_modes <= n).
    sign_dof : int, optional
        If given, every kept shape is flipped so that this coordinate is
        >= 0 (a reproducible sign, e.g. the tip deflection positive).

    Returns
    -------
    eigenvalues : ndarray, shape (n,)
        All ``λ = ω²`` in ascending order (for a definiteness check).
    omega : ndarray, shape (n_modes,)
        Natural angular frequencies ``√λ`` of the kept modes (rad/s).
    shapes : ndarray, shape (n, n_modes)
        Mass-normalised shapes ``Φ`` (``Φᵀ M Φ = I``).

    Raises
    ------
    ValueError
        If ``K`` is not positive definite (λ₁ <= 0): the reduced model would
        have no stable oscillators.
    """
    lam, shapes_all = scipy.linalg.eigh(stiffness, mass)
    if not lam[0] > 0.0:
        raise ValueError(f"the stiffness matrix is not positive definite (lowest eigenvalue {lam[0]!r})")
    omega = np.sqrt(lam[:n_modes])
    shapes = shapes_all[:, :n_modes]
    if sign_dof is not None:
        shapes = shapes * np.where(shapes_all[sign_dof, :n_modes] < 0.0, -1.0, 1.0)
    return lam, omega, shapes


# -- noise -----------------------------------------------------------------------------


def white_noise_sigma(density: float, sample_time_s: float) -> float:
    """Per-sample standard deviation σ = d / √(2T) of a one-sided density ``d`` sampled at T.

    A white sequence of standard deviation σ at sample time T has the
    continuous (two-sided) intensity σ² T; a one-sided density d (unit/√Hz)
    has the intensity d²/2.
    """
    return density / math.sqrt(2.0 * sample_time_s)


def measurement_noise_intensity(sigmas: Sequence[float], sample_time_s: float) -> np.ndarray:
    """Continuous measurement noise intensity ``R = diag(σ² T)`` of per-sample deviations σ."""
    return np.diag(np.square(sigmas) * sample_time_s)


def process_noise_intensity(columns: Iterable[np.ndarray], densities: Sequence[float]) -> np.ndarray:
    """Process noise intensity ``Q = G diag(d²) Gᵀ`` (symmetrised).

    Parameters
    ----------
    columns : iterable of ndarray, shape (nx,)
        Input direction of every independent white noise (the columns of G).
    densities : sequence of float
        Its density ``d`` (state-derivative units per √Hz), one per column.
    """
    g_mat = np.column_stack(list(columns))
    q = (g_mat * np.square(densities)) @ g_mat.T
    return 0.5 * (q + q.T)


# -- gain ------------------------------------------------------------------------------


def continuous_kalman_gain(
    a: np.ndarray,
    c: np.ndarray,
    q: np.ndarray,
    r: np.ndarray,
    scale: np.ndarray | None = None,
) -> np.ndarray:
    """Steady-state Kalman-Bucy gain ``L = P Cᵀ R⁻¹`` of the filter ARE.

    ``A P + P Aᵀ − P Cᵀ R⁻¹ C P + Q = 0`` is solved by duality as
    ``solve_continuous_are(Aᵀ, Cᵀ, Q, R)`` after a diagonal change of state
    units ``x = S x̃`` and measurement units ``ỹ = R^{-1/2} y``: physical
    problems easily span ~20 decades (an encoder variance of 1e-12 next to a
    jerk intensity of 1e3), which the solver does not survive unscaled.  The
    gain is mapped back, ``L = S L̃ R^{-1/2}``.

    Parameters
    ----------
    a : ndarray, shape (nx, nx)
    c : ndarray, shape (ny, nx)
    q : ndarray, shape (nx, nx)
        Process noise intensity.
    r : ndarray, shape (ny, ny)
        Measurement noise intensity, diagonal (only its diagonal is used).
    scale : ndarray, shape (nx,), optional
        Typical magnitude of every state (conditioning only); default ones.

    Returns
    -------
    ndarray, shape (nx, ny)
    """
    s = np.ones(a.shape[0]) if scale is None else np.asarray(scale, dtype=float)
    n_meas = np.sqrt(np.diag(r))
    a_s = a * (s[None, :] / s[:, None])
    c_s = c * (s[None, :] / n_meas[:, None])
    q_s = q / np.outer(s, s)
    p_s = scipy.linalg.solve_continuous_are(a_s.T, c_s.T, q_s, np.eye(len(n_meas)))
    gain_s = p_s @ c_s.T
    return gain_s * (s[:, None] / n_meas[None, :])


# -- discretisation ---------------------------------------------------------------------


def discretise_observer(
    a: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
    d: np.ndarray,
    gain: np.ndarray,
    sample_time_s: float,
    hold: str = "foh",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact discretisation of the continuous observer ``x̂̇ = (A − LC) x̂ + [B − LD, L] w``.

    With ``w = [u; y]`` the observer is advanced as
    ``x̂_k = Φ x̂_{k−1} + Γ_prev w_{k−1} + Γ_now w_k`` (Van Loan block
    exponential).  ``hold="foh"``: first-order (triangle) hold of ``w``
    between samples, so the estimate at t_k already uses the sample at t_k;
    ``"zoh"``: zero-order hold (``Γ_now = 0``, about one sample of lag).

    Returns
    -------
    phi, gamma_prev, gamma_now : ndarray
        C-contiguous, shapes (nx, nx), (nx, nw), (nx, nw).
    """
    if hold not in HOLDS:
        raise ValueError(f"hold must be one of {HOLDS}, got {hold!r}")
    T = sample_time_s
    nx = a.shape[0]
    f = a - gain @ c
    g_w = np.hstack([b - gain @ d, gain])
    nw = g_w.shape[1]
    if hold == "foh":
        big = np.zeros((nx + 2 * nw, nx + 2 * nw))
        big[:nx, :nx] = f * T
        big[:nx, nx : nx + nw] = g_w * T
        big[nx : nx + nw, nx + nw :] = np.eye(nw)
        e = scipy.linalg.expm(big)
        phi, gam1, gam2 = e[:nx, :nx], e[:nx, nx : nx + nw], e[:nx, nx + nw :]
        gamma_prev, gamma_now = gam1 - gam2, gam2
    else:
        big = np.zeros((nx + nw, nx + nw))
        big[:nx, :nx] = f * T
        big[:nx, nx:] = g_w * T
        e = scipy.linalg.expm(big)
        phi, gamma_prev, gamma_now = e[:nx, :nx], e[:nx, nx:], np.zeros((nx, nw))
    phi, gamma_prev, gamma_now = (np.ascontiguousarray(x) for x in (phi, gamma_prev, gamma_now))
    return phi, gamma_prev, gamma_now


def zoh_transition(a: np.ndarray, b: np.ndarray, sample_time_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation ``x_k = A_d x_{k−1} + B_d u_k`` of ``ẋ = A x + B u``.

    Returns
    -------
    a_d, b_d : ndarray
        ``expm(A T)`` and ``∫₀ᵀ expm(A s) ds B`` (views into one block
        exponential).
    """
    nx, nu = b.shape
    big = np.zeros((nx + nu, nx + nu))
    big[:nx, :nx] = a * sample_time_s
    big[:nx, nx:] = b * sample_time_s
    e = scipy.linalg.expm(big)
    return e[:nx, :nx], e[:nx, nx:]


@dataclass(frozen=True, eq=False)
class LinearObserverDesign:
    """Gain and discrete matrices of one linear observer (see :func:`design_linear_observer`)."""

    gain: np.ndarray
    phi: np.ndarray
    gamma_prev: np.ndarray
    gamma_now: np.ndarray


def design_linear_observer(
    a: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
    d: np.ndarray,
    q: np.ndarray,
    r: np.ndarray,
    sample_time_s: float,
    *,
    scale: np.ndarray | None = None,
    hold: str = "foh",
) -> LinearObserverDesign:
    """Riccati gain and exact discretisation of a continuous linear observer in one call.

    :func:`continuous_kalman_gain` on ``(A, C, Q, R)`` followed by
    :func:`discretise_observer` on ``(A, B, C, D, L)``; the arguments are
    those of the two.
    """
    gain = continuous_kalman_gain(a, c, q, r, scale)
    phi, gamma_prev, gamma_now = discretise_observer(a, b, c, d, gain, sample_time_s, hold)
    return LinearObserverDesign(gain=gain, phi=phi, gamma_prev=gamma_prev, gamma_now=gamma_now)
