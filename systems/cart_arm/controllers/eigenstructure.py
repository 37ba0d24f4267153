"""Robust eigenstructure assignment and the output-feedback gain of seed 004 eq. 26.

Reference [14] of seed 004 is Kautsky, Nichols & Van Dooren (1985), the
method behind :func:`scipy.signal.place_poles` (``"KNV0"``; ``"YT"`` is the
Tits-Yang refinement of the same robustness criterion).  The design:

1. State feedback ``U = −K x`` on the linear model of eq. 22 + 25
   (:meth:`systems.cart_arm.controllers.feedback_linearization.FeedbackLinearization.linear_state_space`,
   state x = (ξ, ξ̇)) to the target poles (:class:`PoleTargets`).
   ``place_poles`` accepts a pole of multiplicity at most rank B; and the
   output-feedback step below needs distinct poles (eigenvalue derivatives
   are unbounded at a multiple eigenvalue), so repeated target poles are
   split by ±``repeated_pole_split`` (relative, default ±2 %).
2. Seed 004: "velocity feedbacks of the flexible modes are not available and
   their gains should be eliminated" (Table 3 has zeros there).  Zeroing
   them moves the closed loop, so the modal-velocity gains are taken to zero
   in ``continuation_steps`` steps while the other gains (on ξ — pots and,
   through c_ε⁻¹, strain gauges — and on the rigid rates — tachometers) are
   re-solved to keep the closed-loop eigenvalues on the targets (damped
   Gauss-Newton on the eigenvalues with analytic eigenvalue derivatives,
   minimum-norm steps, so that the gains stay close to the well-conditioned
   KNV/YT solution they start from).  The result G has exact zeros on the
   modal velocities, as eq. 26 / Table 3.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.optimize import linear_sum_assignment
from scipy.signal import place_poles

__all__ = [
    "PAPER_TABLE3_ARTICULATED",
    "PAPER_TABLE3_ONE_ARM",
    "PoleTargets",
    "modal_table",
    "output_feedback_gain",
    "paper_targets",
    "place_state_feedback",
    "pole_errors",
    "target_poles",
    "transient_cost",
]

#: Seed 004 Table 3 (1): one-arm gain, columns (y, θ1, q11, q12, ẏ, θ̇1, q̇11, q̇12),
#: rows (e_a0, e_a1), in the paper's units and signs (q with the paper's sign).
PAPER_TABLE3_ONE_ARM = np.array([
    [-6.5560, -1.0032, -9.0686, -5.7710, 6.3015, -1.3067, 0.0, 0.0],
    [-0.8985, -0.9722, -1.8692, -0.0205, -1.0264, 2.4745, 0.0, 0.0],
])
PAPER_TABLE3_ONE_ARM.setflags(write=False)

#: Seed 004 Table 3 (2): the articulated gain as OCR'd — 3 × 6 of the 3 × 14
#: matrix survive, their columns cannot be identified; kept for the record.
PAPER_TABLE3_ARTICULATED = np.array([
    [-13.7232, -2.1394, 0.5658, 3.3502, 91.3450, -27.7692],
    [-3.1973, -3.9846, -0.7586, -0.3899, 38.3708, -7.8262],
    [-0.8363, -1.1753, -1.3848, 2.2190, 55.2495, -7.1356],
])
PAPER_TABLE3_ARTICULATED.setflags(write=False)


@dataclass(frozen=True)
class PoleTargets:
    """Closed-loop targets (seed 004 Table 1 / 2, "Closed-loop" columns).

    Attributes
    ----------
    rigid_poles_rad_s : tuple of float
        Magnitudes p > 0 of the real closed-loop poles s = −p (rad/s): 2 per
        rigid coordinate (all real poles assigned, seed 004 Table 1/2
        literally), or 1 per rigid coordinate, in which case the fastest
        open-loop real poles — the motors' back-EMF poles — are kept where
        they are, as the flexible frequencies are.
    mode_damping_ratios : tuple of float
        ζ of the flexible modes in order of frequency (-), one per mode.
    mode_frequencies_rad_s : tuple of float or None
        Natural frequencies |s| of the flexible modes (rad/s); None keeps
        the open-loop ones ("the closed-loop modal frequencies are
        maintained as the open-loop ones").
    repeated_pole_split : float
        Relative split of repeated real poles (module docstring) (-).
    """

    rigid_poles_rad_s: tuple[float, ...]
    mode_damping_ratios: tuple[float, ...]
    mode_frequencies_rad_s: tuple[float, ...] | None = None
    repeated_pole_split: float = 0.02

    def __post_init__(self) -> None:
        for p in self.rigid_poles_rad_s:
            if not (p > 0.0 and math.isfinite(p)):
                raise ValueError(f"rigid pole magnitudes must be positive, got {p!r}")
        for z in self.mode_damping_ratios:
            if not 0.0 < z < 1.0:
                raise ValueError(f"mode damping ratios must be in (0, 1), got {z!r}")
        if self.mode_frequencies_rad_s is not None:
            if len(self.mode_frequencies_rad_s) != len(self.mode_damping_ratios):
                raise ValueError(
                    f"{len(self.mode_frequencies_rad_s)} mode frequencies for "
                    f"{len(self.mode_damping_ratios)} damping ratios")
            for w in self.mode_frequencies_rad_s:
                if not w > 0.0:
                    raise ValueError(f"mode frequencies must be positive, got {w!r}")
        if not 0.0 <= self.repeated_pole_split < 0.2:
            raise ValueError(f"repeated_pole_split must be in [0, 0.2), got {self.repeated_pole_split!r}")


def paper_targets(*, articulated: bool, keep_motor_poles: bool = True) -> PoleTargets:
    """The closed-loop targets of seed 004 Table 1 (one arm) or Table 2 (articulated).

    Flexible modes at their open-loop frequencies with ζ = 15 %, 0.5 %
    (Table 1) / 17 %, 17 %, 0.5 %, 0.5 % (Table 2).  Rigid real poles:

    * ``keep_motor_poles=False``: the tables literally, 1.5782 ×2, 2.3333 ×2
      (Table 1) / 2.0613 ×2, 2.1332 ×2, 3.1701 ×2 (Table 2) rad/s; every real
      pole slow, which cancels most of the motors' back-EMF damping by
      positive rate feedback (fragile, ``tests/control/test_eigenstructure.py``).
    * ``keep_motor_poles=True`` (default): one slow pole per rigid
      coordinate at the tables' distinct values (1.5782, 2.3333 /
      2.0613, 2.1332, 3.1701 rad/s) and the motor poles kept at their
      open-loop values, as the paper keeps the flexible frequencies.

    Why the default (gains and pole sensitivity of both, measured):
    docs/cart_arm.md (controllers/eigenstructure.py, "Why keep_motor_poles by default").
    """
    if articulated:
        zeta = (0.17, 0.17, 0.005, 0.005)
        rigid = (2.0613, 2.1332, 3.1701)
    else:
        zeta = (0.15, 0.005)
        rigid = (1.5782, 2.3333)
    if not keep_motor_poles:
        rigid = tuple(p for p in rigid for _ in range(2))
    return PoleTargets(rigid, zeta)


def modal_table(poles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split poles into real ones and complex modes.

    Returns
    -------
    real : numpy.ndarray
        The real poles (rad/s), sorted by magnitude.
    frequency_rad_s, damping_ratio : numpy.ndarray
        |s| and −Re s / |s| of each complex pair (Im s > 0), by frequency.
    """
    p = np.asarray(poles, dtype=complex)
    scale = np.maximum(np.abs(p), 1e-12)
    is_real = np.abs(p.imag) <= 1e-9 * scale
    real = np.sort_complex(p[is_real].real.astype(complex)).real
    real = real[np.argsort(np.abs(real))]
    upper = p[(~is_real) & (p.imag > 0)]
    upper = upper[np.argsort(np.abs(upper))]
    return real, np.abs(upper), -upper.real / np.abs(upper)


def target_poles(targets: PoleTargets, open_loop_poles: np.ndarray, n_rigid: int) -> np.ndarray:
    """The closed-loop pole set (rad/s, with conjugates) for ``targets``.

    Parameters
    ----------
    targets : PoleTargets
    open_loop_poles : numpy.ndarray
        Eigenvalues of the open-loop linear model (for the mode frequencies).
    n_rigid : int
        Number of rigid coordinates (2 real poles each).

    Raises
    ------
    ValueError
        If the numbers of rigid poles or modes do not fit the model.
    """
    real_ol, w_ol, _ = modal_table(open_loop_poles)
    n_modes = len(targets.mode_damping_ratios)
    n_given = len(targets.rigid_poles_rad_s)
    if n_given not in (n_rigid, 2 * n_rigid):
        raise ValueError(f"{n_given} rigid poles given, the model needs {n_rigid} or {2 * n_rigid}")
    if w_ol.size != n_modes:
        raise ValueError(f"the open-loop model has {w_ol.size} oscillatory modes, targets give {n_modes}")
    kept = np.zeros(0)
    if n_given == n_rigid:
        kept = np.sort(real_ol[np.argsort(np.abs(real_ol))][-n_rigid:])
    w = np.asarray(targets.mode_frequencies_rad_s if targets.mode_frequencies_rad_s is not None else w_ol)
    z = np.asarray(targets.mode_damping_ratios)
    upper = -z * w + 1j * w * np.sqrt(1.0 - z**2)
    rigid = np.sort(np.asarray(targets.rigid_poles_rad_s, dtype=float))
    split = []
    i = 0
    while i < rigid.size:
        j = i
        while j + 1 < rigid.size and abs(rigid[j + 1] - rigid[i]) <= 1e-9 * rigid[i]:
            j += 1
        k = j - i + 1
        offs = np.linspace(-1.0, 1.0, k) * targets.repeated_pole_split if k > 1 else np.zeros(1)
        split.extend(rigid[i] * (1.0 + offs))
        i = j + 1
    return np.concatenate([-np.asarray(split), kept, upper, upper.conj()])


def place_state_feedback(a: np.ndarray, b: np.ndarray, poles: np.ndarray, *, method: str = "YT") -> np.ndarray:
    """Robust full-state gain K (u = −K x) by KNV / Tits-Yang (seed 004 ref. [14]).

    The poles are placed exactly; ``maxiter`` bounds only the robustness
    (eigenvector conditioning) iterations, whose non-convergence scipy
    reports as a warning.  The output-feedback step re-solves the gains from
    this start anyway, so the warning is not passed on.
    """
    if method not in ("YT", "KNV0"):
        raise ValueError(f"method must be 'YT' or 'KNV0', got {method!r}")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Convergence was not reached", category=UserWarning)
        res = place_poles(a, b, poles, method=method, maxiter=200)
    return np.asarray(res.gain_matrix)


def matched_poles(ev: np.ndarray, tgt: np.ndarray) -> np.ndarray:
    """``ev`` reordered to match ``tgt`` one to one (Hungarian assignment on the relative distance)."""
    cost = np.abs(ev[:, None] - tgt[None, :]) / np.abs(tgt)[None, :]
    rows, cols = linear_sum_assignment(cost)
    out = np.empty_like(tgt)
    out[cols] = ev[rows]
    return out


def pole_errors(achieved: np.ndarray, targets: np.ndarray) -> tuple[float, float]:
    """Worst relative error of |s| and worst absolute error of ζ over matched poles.

    Poles are matched one to one (Hungarian assignment on the relative
    distance).  For real poles ζ = 1.
    """
    tgt = np.asarray(targets, dtype=complex)
    ach = matched_poles(np.asarray(achieved, dtype=complex), tgt)
    ferr = np.max(np.abs(np.abs(ach) - np.abs(tgt)) / np.abs(tgt))
    zt = -tgt.real / np.abs(tgt)
    za = -ach.real / np.abs(ach)
    return float(ferr), float(np.max(np.abs(za - zt)))


def _eig_jacobian(
    a: np.ndarray, b: np.ndarray, g: np.ndarray, free: np.ndarray, tgt: np.ndarray,
    clusters: list[list[int]],
) -> tuple[np.ndarray, np.ndarray]:
    """Residual of the closed-loop poles vs ``tgt`` and its Jacobian in G[:, free].

    Complex targets (Im > 0): (Re, Im) of (λ − t) / |t|.  Real targets, in
    clusters of nearby values (split repeated poles): the coefficients of
    ∏(s − λ_i) over the cluster vs those of ∏(s − t_i), scaled by |t|^k,
    which stay smooth when eigenvalues meet, trade places or turn into a
    complex pair.  Eigenvalues are matched to targets by a Hungarian
    assignment; eigenvalue derivatives ``∂λ/∂G_jk = −(wᴴ B)_j v_k / (wᴴ v)``
    (left/right eigenvectors).
    """
    lam, wl, vr = sla.eig(a - b @ g, left=True, right=True)
    cost = np.abs(lam[:, None] - tgt[None, :]) / np.abs(tgt)[None, :]
    rows_i, cols_j = linear_sum_assignment(cost)
    of_target = np.empty(tgt.size, dtype=int)
    of_target[cols_j] = rows_i

    def dlam(i: int) -> np.ndarray:
        v, w = vr[:, i], wl[:, i]
        return -np.outer(w.conj() @ b, v[free]).ravel() / (w.conj() @ v)

    jac, res = [], []
    for j, t in enumerate(tgt):
        if t.imag > 0.0:
            s = abs(t)
            i = of_target[j]
            d = dlam(i) / s
            r = (lam[i] - t) / s
            jac += [d.real, d.imag]
            res += [r.real, r.imag]
    for cl in clusters:
        t = tgt[cl].real
        sc = float(np.mean(np.abs(t)))
        idx = [of_target[j] for j in cl]
        lc = lam[idx]
        k = len(cl)
        pw = sc ** np.arange(1, k + 1)
        r = (np.poly(lc)[1:] - np.poly(t)[1:]) / pw
        d = np.zeros((k, int(free.sum()) * b.shape[1]), dtype=complex)
        for q, i in enumerate(idx):
            others = np.delete(lc, q)
            dc = -np.poly(others) if k > 1 else -np.ones(1)
            d += np.outer(dc / pw, dlam(i))
        jac += list(d.real)
        res += list(r.real)
    return np.array(jac), np.array(res)


def _real_clusters(tgt: np.ndarray) -> list[list[int]]:
    """Real targets chained into clusters of values less than 10 % apart."""
    idx = [int(j) for j in np.argsort(-tgt.real) if tgt[j].imag == 0.0]
    clusters: list[list[int]] = []
    for j in idx:
        if clusters and abs(tgt[j] - tgt[clusters[-1][-1]]) <= 0.1 * abs(tgt[clusters[-1][-1]]):
            clusters[-1].append(j)
        else:
            clusters.append([j])
    return clusters


def _correct(
    a: np.ndarray, b: np.ndarray, g: np.ndarray, free: np.ndarray, tgt: np.ndarray,
    clusters: list[list[int]], scale: np.ndarray, *, tol: float, max_iter: int,
) -> tuple[np.ndarray, float]:
    """Damped Gauss-Newton (minimum-norm steps in scaled gains) on the pole residual."""
    g = g.copy()
    jac, res = _eig_jacobian(a, b, g, free, tgt, clusters)
    err = float(np.max(np.abs(res)))
    for _ in range(max_iter):
        if err < tol:
            break
        dx = -scale * np.linalg.lstsq(jac * scale[None, :], res, rcond=None)[0]
        step = 1.0
        while step > 1e-4:
            trial = g.copy()
            trial[:, free] += (step * dx).reshape(trial[:, free].shape)
            jac_t, res_t = _eig_jacobian(a, b, trial, free, tgt, clusters)
            err_t = float(np.max(np.abs(res_t)))
            if err_t < err:
                g, jac, res, err = trial, jac_t, res_t, err_t
                break
            step *= 0.5
        else:
            break
    return g, err


def _minimize_weighted_gain(
    a: np.ndarray, b: np.ndarray, g: np.ndarray, free: np.ndarray, tgt: np.ndarray,
    clusters: list[list[int]], scale: np.ndarray, weights: np.ndarray, reference: np.ndarray, *,
    tol: float, iterations: int,
) -> np.ndarray:
    """Use the freedom left by the pole constraints to shrink ``‖(G − G_ref) diag(weights)‖_F``.

    Projected-gradient steps in the null space of the pole-residual Jacobian
    (scaled gains), each followed by the Gauss-Newton corrector; a step is
    kept only if the poles stay within ``tol`` and the norm decreases.
    """
    wcol = np.broadcast_to(weights[free], g[:, free].shape).ravel()
    ref = reference[:, free].ravel()

    def cost(gg: np.ndarray) -> float:
        return float(np.sum(((gg[:, free].ravel() - ref) * wcol) ** 2))

    step = 0.2
    for _ in range(iterations):
        jac, _res = _eig_jacobian(a, b, g, free, tgt, clusters)
        grad = 2.0 * (g[:, free].ravel() - ref) * wcol**2 * scale  # d cost / d z, gains = scale z
        null = sla.null_space(jac * scale[None, :])
        if null.size == 0:
            break
        dz = -null @ (null.T @ grad)
        norm = float(np.linalg.norm(dz))
        if norm < 1e-12:
            break
        c0 = cost(g)
        accepted = False
        while step > 1e-4:
            trial = g.copy()
            trial[:, free] += (step / norm * dz * scale * np.linalg.norm(g[:, free].ravel() / scale)).reshape(
                trial[:, free].shape)
            trial, err = _correct(a, b, trial, free, tgt, clusters, scale, tol=tol, max_iter=20)
            if err < tol and cost(trial) < c0:
                g, accepted = trial, True
                step = min(2.0 * step, 0.5)
                break
            step *= 0.5
        if not accepted:
            break
    return g


def _minimize_cost(
    a: np.ndarray, b: np.ndarray, g: np.ndarray, free: np.ndarray, tgt: np.ndarray,
    clusters: list[list[int]], scale: np.ndarray, cost: Callable[[np.ndarray], float], *,
    tol: float, iterations: int,
) -> np.ndarray:
    """Projected-gradient descent of ``cost(G)`` on the set of gains with the target poles.

    Finite-difference gradient in the scaled gains, projected on the null
    space of the pole-residual Jacobian; each step is corrected back onto
    the poles (Gauss-Newton) and kept only if the cost decreases.
    """
    step = 0.1
    for _ in range(iterations):
        jac, _res = _eig_jacobian(a, b, g, free, tgt, clusters)
        x0 = g[:, free].ravel()
        c0 = cost(g)
        grad = np.zeros_like(x0)
        for k in range(x0.size):
            gg = g.copy()
            xk = x0.copy()
            xk[k] += 1e-6 * scale[k]
            gg[:, free] = xk.reshape(gg[:, free].shape)
            grad[k] = (cost(gg) - c0) / 1e-6
        null = sla.null_space(jac * scale[None, :])
        if null.size == 0:
            break
        dz = -null @ (null.T @ grad)
        norm = float(np.linalg.norm(dz))
        if norm < 1e-14:
            break
        accepted = False
        while step > 1e-5:
            trial = g.copy()
            trial[:, free] += (step / norm * dz * scale).reshape(trial[:, free].shape)
            trial, err = _correct(a, b, trial, free, tgt, clusters, scale, tol=tol, max_iter=20)
            if err < tol and cost(trial) < c0:
                g, accepted = trial, True
                step = min(2.0 * step, 1.0)
                break
            step *= 0.5
        if not accepted:
            break
    return g


def transient_cost(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray, x0s: np.ndarray) -> Callable[[np.ndarray], float]:
    """``G ↦ Σ x0ᵀ P x0`` with ``(A−BG)ᵀP + P(A−BG) + Q + GᵀRG = 0``: ∫(xᵀQx + uᵀRu) dt from each x0.

    ``inf`` if the closed loop is not stable.
    """
    x0s = np.atleast_2d(np.asarray(x0s, dtype=float))

    def cost(g: np.ndarray) -> float:
        acl = a - b @ g
        if np.max(np.linalg.eigvals(acl).real) >= 0.0:
            return float("inf")
        p = sla.solve_continuous_lyapunov(acl.T, -(q + g.T @ r @ g))
        return float(np.einsum("ki,ij,kj->", x0s, p, x0s))

    return cost


def output_feedback_gain(
    a: np.ndarray,
    b: np.ndarray,
    poles: np.ndarray,
    *,
    free: np.ndarray,
    k0: np.ndarray,
    initial_step: float = 0.05,
    tol: float = 1e-10,
    state_weights: np.ndarray | None = None,
    reference_gain: np.ndarray | None = None,
    gain_iterations: int = 60,
    cost: Callable[[np.ndarray], float] | None = None,
    cost_iterations: int = 60,
) -> tuple[np.ndarray, float]:
    """Gain G with ``G[:, ~free] = 0`` whose closed loop ``A − B G`` has ``poles``.

    Continuation from the full-state gain ``k0`` (poles exact): the non-free
    columns are scaled by α from 1 to 0; after each step a damped
    Gauss-Newton corrector with minimum-norm steps (gains scaled by |k0|)
    puts the poles back on the targets; a step that does not converge is
    halved.

    Parameters
    ----------
    a, b : numpy.ndarray
        Linear model.
    poles : numpy.ndarray
        Target closed-loop poles (distinct, conjugates included).
    free : numpy.ndarray of bool, keyword-only
        Columns of G that may be nonzero (the measured states).
    k0 : numpy.ndarray, keyword-only
        Starting full-state gain (e.g. :func:`place_state_feedback`).
    initial_step : float, keyword-only
        First continuation step in α.
    tol : float, keyword-only
        Relative pole residual accepted at each step.
    state_weights : numpy.ndarray or None, keyword-only
        Typical magnitude of each state (e.g. 1.5 m, 1 rad, 1 cm): after the
        continuation, the freedom the poles leave (m·p gains for n pole
        conditions) is used to shrink ``‖G diag(state_weights)‖_F``, the
        voltage such states ask for, or its distance to ``reference_gain``.
        None: skipped.
    reference_gain : numpy.ndarray or None, keyword-only
        G_ref of that reduction (None: 0).
    gain_iterations : int, keyword-only
        Iterations of that reduction.
    cost : callable or None, keyword-only
        Finally, the remaining freedom minimises ``cost(G)`` (e.g.
        :func:`transient_cost`: the transient of the manoeuvres), poles
        held.  None: skipped.
    cost_iterations : int, keyword-only
        Iterations of that minimisation.

    Returns
    -------
    gain : numpy.ndarray
        G (m × n_states).
    residual : float
        Final worst relative pole residual (-).
    """
    free = np.asarray(free, dtype=bool)
    if free.shape != (a.shape[0],):
        raise ValueError(f"free must have shape ({a.shape[0]},), got {free.shape}")
    if not 0.0 < initial_step <= 1.0:
        raise ValueError(f"initial_step must be in (0, 1], got {initial_step!r}")
    tgt = np.asarray(poles, dtype=complex)
    tgt = np.where(np.abs(tgt.imag) <= 1e-12 * np.abs(tgt), tgt.real + 0j, tgt)
    clusters = _real_clusters(tgt)
    k0 = np.asarray(k0, dtype=float)
    scale = np.maximum(np.abs(k0[:, free]).ravel(), 1e-3 * max(1.0, float(np.max(np.abs(k0)))))
    g = k0.copy()
    alpha, step = 1.0, initial_step
    err = float("inf")
    while alpha > 0.0:
        new_alpha = max(0.0, alpha - step)
        trial = g.copy()
        trial[:, ~free] = new_alpha * k0[:, ~free]
        trial, err = _correct(a, b, trial, free, tgt, clusters, scale, tol=tol, max_iter=25)
        if err < tol or (new_alpha == 0.0 and step < 1e-3):
            g, alpha = trial, new_alpha
            step = min(2.0 * step, 0.2)
        else:
            step *= 0.5
            if step < 1e-4:
                g, alpha = trial, new_alpha  # give up the continuation; polish at α = 0 below
                step = 1.0
    g[:, ~free] = 0.0
    g, err = _correct(a, b, g, free, tgt, clusters, scale, tol=0.01 * tol, max_iter=50)
    if state_weights is not None:
        w = np.asarray(state_weights, dtype=float)
        if w.shape != (a.shape[0],) or np.any(w < 0.0):
            raise ValueError(f"state_weights must be {a.shape[0]} values ≥ 0, got {state_weights!r}")
        ref = np.zeros_like(g) if reference_gain is None else np.asarray(reference_gain, dtype=float)
        if ref.shape != g.shape:
            raise ValueError(f"reference_gain must have shape {g.shape}, got {ref.shape}")
        g = _minimize_weighted_gain(a, b, g, free, tgt, clusters, scale, w, ref, tol=max(tol, 1e-9),
                                    iterations=gain_iterations)
        g, err = _correct(a, b, g, free, tgt, clusters, scale, tol=0.01 * tol, max_iter=50)
    if cost is not None:
        scale2 = np.maximum(np.abs(g[:, free]).ravel(), 1e-2 * max(1.0, float(np.max(np.abs(g)))))
        g = _minimize_cost(a, b, g, free, tgt, clusters, scale2, cost, tol=max(tol, 1e-9), iterations=cost_iterations)
        g, err = _correct(a, b, g, free, tgt, clusters, scale2, tol=0.01 * tol, max_iter=50)
    return g, err
