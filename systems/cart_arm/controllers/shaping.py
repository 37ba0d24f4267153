"""A rest-to-rest reference shaped for the arms' flexible modes (the cart-arm's maneuvers).

The rigid reference γ(t) from the start to the origin is the 7th-order
blend of :func:`systems.cart_arm.controllers.fl.smooth_step7` over ``T``,
convolved with an input shaper (Singer & Seering's zero-vibration impulse
sequences, ZV or ZVD, one per mode, convolved) tuned to the *zero dynamics*
of seed 004's model: the arms' modes while the rigid coordinates follow
their reference exactly (the flexible rows of eq. 9 / 16 with ξ_r
prescribed, at the origin).  A tracked reference then leaves those modes at
rest when it ends.

Along the shaped γ(t) the flexible trajectory q(t) and the motor voltages
E(t) are those of the controller's own nonlinear model (eq. 9 / 16) with
the rigid coordinates prescribed: at each instant

    M̄(ξ)[:, q] q̈ − B E = −M̄(ξ)[:, r] γ̈ − C̄ ξ̇ − K ξ + f(ξ, ξ̇),

a square system in (q̈, E), integrated from rest (``scipy.integrate.solve_ivp``).
That is the model's exact inverse along the reference (a flat-output
construction for this fully actuated rigid part): the controller then tracks
ξ_ref = (γ, q), ξ̇_ref = (γ̇, q̇) with the feed-forward U_ff that makes its
feedback linearisation return E(t) at the reference state.  The shaper
cancels the zero dynamics' residual vibration only for their linearisation;
what the 60° rotation leaves (the coupling ∝ cos θ1) is measured by
:attr:`ShapedReference.residual_tip_m`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from systems.cart_arm.controllers.large_motion import ExactKinetic, LargeMotionTerms
from systems.cart_arm.controllers.model import CartArmModel

SHAPERS = ("zv", "zvd")


def zero_vibration_impulses(omega_rad_s: float, zeta: float, shaper: str) -> tuple[tuple[float, float], ...]:
    """(amplitude, time (s)) of the ZV (2 impulses) or ZVD (3) shaper of a mode (ω_n, ζ).

    Amplitudes (1, K)/(1 + K) and (1, 2K, K²)/(1 + K)², K = exp(−ζπ/√(1−ζ²)),
    spaced by half the damped period π/ω_d (Singer & Seering 1990).
    """
    if not (math.isfinite(omega_rad_s) and omega_rad_s > 0.0):
        raise ValueError(f"omega_rad_s must be finite and > 0, got {omega_rad_s!r}")
    if not (math.isfinite(zeta) and 0.0 <= zeta < 1.0):
        raise ValueError(f"zeta must be in [0, 1), got {zeta!r}")
    if shaper not in SHAPERS:
        raise ValueError(f"shaper must be one of {SHAPERS}, got {shaper!r}")
    root = math.sqrt(1.0 - zeta * zeta)
    k = math.exp(-zeta * math.pi / root)
    half = math.pi / (omega_rad_s * root)
    coef = (1.0, k) if shaper == "zv" else (1.0, 2.0 * k, k * k)
    total = sum(coef)
    return tuple((c / total, i * half) for i, c in enumerate(coef))


def convolve(a, b) -> tuple[tuple[float, float], ...]:
    """Impulse sequence of two shapers in series."""
    return tuple((x * y, s + t) for x, s in a for y, t in b)


def zero_dynamics(model: CartArmModel) -> tuple[np.ndarray, np.ndarray]:
    """(ω_n (rad/s), ζ) of the modes left when the rigid coordinates are held (at the origin), by frequency."""
    n, nr = model.n, model.n_rigid
    nq = n - nr
    xi = np.zeros(n)
    m = model.mass_matrix(xi)
    lhs = np.hstack([m[:, nr:], -model.b])
    # q̈ = −A_k q − A_c q̇ from the square system with the rigid coordinates at rest.
    sol_k = np.linalg.solve(lhs, -model.k[:, nr:])[:nq]
    sol_c = np.linalg.solve(lhs, -model.c_bar[:, nr:])[:nq]
    a = np.block([[np.zeros((nq, nq)), np.eye(nq)], [sol_k, sol_c]])
    lam = np.linalg.eigvals(a)
    lam = lam[lam.imag > 0.0]
    lam = lam[np.argsort(np.abs(lam))]
    return np.abs(lam), -lam.real / np.abs(lam)


@dataclass(frozen=True, eq=False)
class ShapedReference:
    """The shaped rigid reference, the model's flexible response and voltages along it, on a time grid.

    Build with :func:`shaped_reference`.

    Attributes
    ----------
    t_s : ndarray, shape (k,)
        Grid from 0 to :attr:`duration_s` (s).
    xi, xi_dot : ndarray, shape (k, n)
        ξ_ref (rigid reference and the model's q) and its rate (SI).
    voltage_v : ndarray, shape (k, n_inputs)
        E(t) of the model's inverse along the reference (V).
    impulses : tuple of (float, float)
        The shaper's (amplitude, time (s)).
    blend_s : float
        T of the 7th-order blend that is shaped (s).
    residual_tip_m : float
        Largest tip amplitude (m) the model's arms are left with at the end
        (from their modal energy, the flexible rows' K and M̄).
    """

    t_s: np.ndarray
    xi: np.ndarray
    xi_dot: np.ndarray
    voltage_v: np.ndarray
    impulses: tuple[tuple[float, float], ...]
    blend_s: float
    residual_tip_m: float
    n_flex: int = 0

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1])

    def __call__(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(γ, γ̇, 0, 0) of the rigid coordinates at ``t_s`` (the table's; acceleration and jerk not kept)."""
        xi, xd, _ = self.at(t_s)
        nr = self.xi.shape[1] - self.n_flex
        z = np.zeros(nr)
        return xi[:nr], xd[:nr], z, z

    def at(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ξ_ref, ξ̇_ref, E) at ``t_s`` (linear interpolation; the end values after the end)."""
        t = min(max(float(t_s), 0.0), self.duration_s)
        k = int(np.searchsorted(self.t_s, t, side="right")) - 1
        k = min(max(k, 0), len(self.t_s) - 2)
        w = (t - self.t_s[k]) / (self.t_s[k + 1] - self.t_s[k])
        lerp = lambda a: (1.0 - w) * a[k] + w * a[k + 1]  # noqa: E731
        return lerp(self.xi), lerp(self.xi_dot), lerp(self.voltage_v)


class _Bumps:
    """Correction shapes φ_j(τ) = τ⁴(1 − τ)⁴ P_j(2τ − 1) (P_j Legendre), τ = t / end.

    Zero with their first three derivatives at both ends, so a reference corrected by them is
    still rest-to-rest and ends on its target.
    """

    def __init__(self, count: int, end_s: float) -> None:
        from numpy.polynomial import Polynomial, legendre

        self.end_s = float(end_s)
        base = Polynomial([0, 0, 0, 0, 1]) * Polynomial([1, -1]) ** 4
        polys = [base * Polynomial(legendre.leg2poly([0] * j + [1]))(Polynomial([-1, 2])) for j in range(count)]
        width = 9 + count

        def pad(p) -> np.ndarray:
            out = np.zeros(width)
            out[: len(p.coef)] = p.coef
            return out

        self._c = [np.array([pad(p.deriv(d)) for p in polys]) for d in range(3)]

    def __call__(self, t: float) -> np.ndarray:
        """(count, 3): value (m), rate (m/s), acceleration (m/s²) per unit coefficient."""
        tau = t / self.end_s
        count = self._c[0].shape[0]
        if not 0.0 < tau < 1.0:
            return np.zeros((count, 3))
        out = np.empty((count, 3))
        for d, c in enumerate(self._c):
            powers = tau ** np.arange(c.shape[1])
            out[:, d] = (c @ powers) / self.end_s**d
        return out


def _rigid(t: float, start: np.ndarray, target: np.ndarray, blend_s: float, impulses,
           bumps: _Bumps | None = None, correction: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """(γ, γ̇, γ̈) of the shaped blend, the cart corrected by ``correction`` · ``bumps``."""
    from systems.cart_arm.controllers.fl import smooth_step7

    acc = np.zeros(4)
    for a, ti in impulses:
        acc += a * np.asarray(smooth_step7(t - ti, blend_s))
    d = target - start
    pos, vel, ac = start + acc[0] * d, acc[1] * d, acc[2] * d
    if correction is not None:
        # On the cart only: the angles' references, and with them the arms' time-varying
        # coefficients, stay as shaped, so the residual is affine in the correction.
        b = correction @ bumps(t)
        pos[0] += b[0]
        vel[0] += b[1]
        ac[0] += b[2]
    return pos, vel, ac


def shaped_reference(model: CartArmModel, start, target, *, blend_s: float, shaper: str = "zvd",
                     modes: int | None = None, grid_s: float = 0.002, correct: bool = True,
                     large_motion: bool | None = None, elbow_mass_kg: float = 0.0) -> ShapedReference:
    """Shape the rigid reference from ``start`` to ``target`` and invert the model along it.

    Parameters
    ----------
    model : CartArmModel
        The controller's model (eq. 9 / 16).
    start, target : sequence of float
        Rigid coordinates (y m, θ1 rad[, θ2 rad]), both at rest.
    blend_s : float
        T of the 7th-order blend (s).
    shaper : {"zv", "zvd"}
        Shaper of the first zero-dynamics mode; the others get a ZV.
    modes : int, optional
        Zero-dynamics modes shaped (default: those below 60 rad/s, the
        paper's two modes per arm).
    grid_s : float
        Time grid of the table (s).
    correct : bool
        Null the model's residual vibration at the end (all its modal
        coordinates and rates) by adding 2 n_q smooth correction shapes to
        the cart's reference; the residual is affine in their coefficients
        (the angles' references, and so the arms' time-varying
        coefficients, are left as shaped; nearly, with the geometric
        stiffness), so a linear solve on finite differences and one more
        Newton step do it.
    large_motion : bool
        Add what the model leaves out: :class:`LargeMotionTerms` (one arm) or
        :class:`ExactKinetic` (articulated; ``elbow_mass_kg`` its elbow mass).  None
        (default): True.  Without them the articulated plant's tips leave the
        reference by ~10 % of their 0.2-0.27 m peaks (docs/cart_arm.md).
    """
    from scipy.integrate import solve_ivp

    if not (math.isfinite(blend_s) and blend_s > 0.0):
        raise ValueError(f"blend_s must be finite and > 0, got {blend_s!r}")
    nr, n = model.n_rigid, model.n
    start = np.asarray(start, dtype=float)[:nr]
    target = np.asarray(target, dtype=float)[:nr]
    w, z = zero_dynamics(model)
    if modes is None:
        modes = int(np.sum(w < 60.0))
    impulses: tuple[tuple[float, float], ...] = ((1.0, 0.0),)
    for k in range(modes):
        impulses = convolve(impulses, zero_vibration_impulses(float(w[k]), float(z[k]), shaper if k == 0 else "zv"))
    end = blend_s + max(t for _, t in impulses)
    nq = n - nr
    bumps = _Bumps(2 * nq, end)
    lhs_b = -model.b
    if large_motion is None:
        large_motion = True
    if not large_motion:
        extra = None
    elif model.articulated:
        extra = ExactKinetic(model, elbow_mass_kg=elbow_mass_kg)
    else:
        extra = LargeMotionTerms(model)

    def solve(t: float, y: np.ndarray, c: np.ndarray | None):
        pos, vel, acc = _rigid(t, start, target, blend_s, impulses, bumps, c)
        xi = np.concatenate([pos, y[:nq]])
        xd = np.concatenate([vel, y[nq:]])
        m = model.mass_matrix(xi)
        f = model.nonlinear_force(xi, xd)
        if extra is not None:
            dm, df = extra(xi, xd, acc if model.articulated else float(acc[0]))
            m = m + dm
            f = f + df
        rhs = -m[:, :nr] @ acc - model.c_bar @ xd - model.k @ xi + f
        sol = np.linalg.solve(np.hstack([m[:, nr:], lhs_b]), rhs)
        return xi, xd, sol[:nq], sol[nq:]

    def final_state(c: np.ndarray | None, t_eval=None):
        out = solve_ivp(lambda t, y: np.concatenate([y[nq:], solve(t, y, c)[2]]), (0.0, end), np.zeros(2 * nq),
                        t_eval=t_eval, rtol=1e-7, atol=1e-10)
        if not out.success:
            raise RuntimeError(f"the model's inverse along the reference failed: {out.message}")
        return out

    c = np.zeros(2 * nq) if correct else None
    if correct:
        r0 = final_state(c).y[:, -1]
        jac = np.empty((2 * nq, 2 * nq))
        h = 1e-3  # m of correction shape: the map is affine, the step only sets the round-off
        for j in range(2 * nq):
            e = np.zeros(2 * nq)
            e[j] = h
            jac[:, j] = (final_state(e).y[:, -1] - r0) / h
        c = np.linalg.solve(jac, -r0)
        # Newton steps more with the same Jacobian: the geometric stiffness (∝ ÿ q, and the forearm's
        # pull) makes the residual only nearly affine in c (one arm: 0.36 mm left after the first
        # solve; articulated, 0.9 mm of forearm tip after the second).
        for _ in range(1 if not model.articulated else 3):
            r = final_state(c).y[:, -1]
            if np.max(np.abs(r[:nq])) < 1e-7:
                break
            c = c - np.linalg.solve(jac, r)
    grid = np.arange(0.0, end + 0.5 * grid_s, grid_s)
    grid[-1] = min(grid[-1], end)
    out = final_state(c, t_eval=grid)
    xis, xds, volts = [], [], []
    for t, y in zip(out.t, out.y.T):
        xi, xd, _, e = solve(float(t), y, c)
        xis.append(xi)
        xds.append(xd)
        volts.append(e)
    # Residual at the end: each arm's largest tip amplitude with the modal energy left.
    q_e, qd_e = out.y[:nq, -1], out.y[nq:, -1]
    mq = model.mass_matrix(np.zeros(n))[nr:, nr:]
    kq = model.k[nr:, nr:]
    energy = 0.5 * float(qd_e @ mq @ qd_e) + 0.5 * float(q_e @ kq @ q_e)
    worst = 0.0
    for i, arm in enumerate(model.arms):
        s = model.flex_slice(i)
        sl = slice(s.start - nr, s.stop - nr)
        worst = max(worst, math.sqrt(2.0 * energy * float(arm.tip @ np.linalg.inv(kq[sl, sl]) @ arm.tip)))
    return ShapedReference(t_s=np.asarray(out.t), xi=np.asarray(xis), xi_dot=np.asarray(xds),
                           voltage_v=np.asarray(volts), impulses=impulses, blend_s=float(blend_s),
                           residual_tip_m=worst, n_flex=nq)
