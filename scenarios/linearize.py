"""Eigenvalues of a plant linearised by finite differences of MuJoCo itself.

``python -m scenarios eig NAME [--closed-loop] [--segments N] [--json]``.

The linearised object is the *sampled* system the simulation runs: one
control period T of the loop (``n`` physics sub-steps of the plant, which
include its actuator law, e.g. the DC motors' back-EMF or the hydraulics)
with the command held.  Open loop the command is the equilibrium's; closed
loop it is what the system's controller returns from its (noise-free)
sensors at the perturbed state.  Central differences of that map
x_{k+1} = F(x_k) over the plant's state vector (``get_state``/``set_state``:
MuJoCo's qpos and qvel plus any actuator state) give the transition
Jacobian Φ; its eigenvalues μ become continuous-time ones by λ = ln(μ)/T,
then ω_n = |λ| (rad/s), f = ω_n/2π (Hz) and ζ = −Re λ/|λ|.

Aliasing.  λ = ln(μ)/T is only defined up to 2πi/T: a mode above the
Nyquist rate π/T of the period (a fine flexible chain's highest modes at
the 2 ms control period) comes back as a false low-frequency mode.  A case
that sets ``resolve_aliasing`` (see :class:`scenarios.system.Linearization`)
is also linearised over *one physics step* (the controller, closed loop,
evaluated at every step: the continuous-time law, no hold), whose
eigenvalues are unaliased while ω·Δt < π, as an explicit spring chain's
stability limit ω·Δt < 2 keeps them; each eigenvalue of the control-period
map is then put on the branch ln(μ)/T + 2πik/T nearest to its partner
among those (:func:`unalias`, one-to-one).  The hold of the control period
is kept: only the branch is taken from the one-step map.  Cases without the
key are linearised exactly as before.

This is the "equivalent" of ``mujoco.mjd_transitionFD`` the project needs:
``mjd_transitionFD`` differentiates one MuJoCo step with ``ctrl`` held, so
an actuator law computed in Python every sub-step (the motors' back-EMF
damping, the oil column's stiffness) would be missing from it.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Mode:
    """One eigenvalue pair: natural frequency (rad/s, Hz) and damping ratio (-)."""

    omega_rad_s: float
    f_hz: float
    zeta: float

    def as_dict(self) -> dict:
        return {"omega_rad_s": self.omega_rad_s, "f_hz": self.f_hz, "zeta": self.zeta}


@dataclass(frozen=True)
class Eigen:
    """The continuous-time eigenvalues of one linearisation.

    Attributes
    ----------
    eigenvalues : ndarray of complex, shape (n,)
        λ = ln(μ)/T (1/s).
    modes : tuple of Mode
        Oscillatory pairs (Im λ > 0), sorted by frequency.
    real_poles_1_s : tuple of float
        Real eigenvalues (1/s), sorted by magnitude (rigid-body zeros
        included, as ≈0).
    """

    eigenvalues: np.ndarray
    modes: tuple[Mode, ...]
    real_poles_1_s: tuple[float, ...]


def transition_jacobian(plant, period_s: float, n_substeps: int, *, command: Sequence[float] | None = None,
                        sensors=None, controller=None, eps: float = 1e-6) -> np.ndarray:
    """Φ = ∂x_{k+1}/∂x_k of one control period by central differences.

    Exactly one of ``command`` (open loop, held) or ``sensors`` +
    ``controller`` (closed loop: the controller is reset and stepped once at
    each perturbed state, so its law must be static) is given.  ``eps`` is
    relative to max(1, |x_i|).  The plant's state is restored afterwards.
    """
    if (command is None) == (controller is None):
        raise ValueError("give either command (open loop) or sensors and controller (closed loop)")
    x0 = np.asarray(plant.get_state(), dtype=float).copy()
    n = len(x0)

    def advance(x: np.ndarray) -> np.ndarray:
        plant.set_state(x)
        if controller is not None:
            t = float(plant.data.time)
            meas = sensors.sample(t, plant.data)
            controller.reset(meas)
            u = controller.step(t, meas)
        else:
            u = tuple(float(v) for v in command)
        for _ in range(n_substeps):
            plant.step(u)
        return np.asarray(plant.get_state(), dtype=float)

    jac = np.empty((n, n))
    for i in range(n):
        h = eps * max(1.0, abs(x0[i]))
        xp, xm = x0.copy(), x0.copy()
        xp[i] += h
        xm[i] -= h
        jac[:, i] = (advance(xp) - advance(xm)) / (2.0 * h)
    plant.set_state(x0)
    return jac


def continuous_eigen(jacobian: np.ndarray, period_s: float, *, min_abs_mu: float = 1e-12,
                     oscillation_tol_rad_s: float = 1e-6) -> Eigen:
    """λ = ln(μ)/T of the discrete eigenvalues μ; oscillatory pairs and real poles."""
    mu = np.linalg.eigvals(jacobian)
    mu = mu[np.abs(mu) > min_abs_mu]
    lam = np.array([cmath.log(m) / period_s for m in mu])
    return _classify(lam, oscillation_tol_rad_s=oscillation_tol_rad_s)


def _classify(lam: np.ndarray, *, oscillation_tol_rad_s: float = 1e-6) -> Eigen:
    """Oscillatory pairs and real poles of continuous eigenvalues λ (1/s)."""
    modes = []
    real = []
    for value in lam:
        if value.imag > oscillation_tol_rad_s:
            w = abs(value)
            modes.append(Mode(float(w), float(w / (2.0 * math.pi)), float(-value.real / w)))
        elif abs(value.imag) <= oscillation_tol_rad_s:
            real.append(float(value.real))
    modes.sort(key=lambda m: m.omega_rad_s)
    real.sort(key=abs)
    return Eigen(lam, tuple(modes), tuple(real))


def unalias(eigenvalues: np.ndarray, period_s: float, reference: np.ndarray) -> np.ndarray:
    """``eigenvalues`` (λ = ln(μ)/T, principal branch) moved by 2πik/T onto their partners in ``reference``.

    ``reference``: the same system's unaliased continuous eigenvalues (1/s),
    one per entry of ``eigenvalues`` (e.g. of its one-physics-step map).
    The pairing is the one-to-one assignment of least total distance, where
    an entry's distance to a reference eigenvalue is that of its nearest
    branch; each entry then takes that branch.  Pairs stay conjugate.
    """
    import scipy.optimize

    lam = np.asarray(eigenvalues, dtype=complex)
    ref = np.asarray(reference, dtype=complex)
    if lam.shape != ref.shape:
        raise ValueError(f"reference must have one eigenvalue per eigenvalue, got {ref.shape} for {lam.shape}")
    if not (math.isfinite(period_s) and period_s > 0.0):
        raise ValueError(f"period_s must be finite and > 0, got {period_s!r}")
    step = 2.0 * math.pi / period_s
    # The branch of λ_i nearest to ref_j: shift Im λ_i by the multiple of 2π/T closest to Im(ref_j - λ_i).
    k = np.rint((ref.imag[None, :] - lam.imag[:, None]) / step)
    moved = lam[:, None] + 1j * step * k
    _, cols = scipy.optimize.linear_sum_assignment(np.abs(moved - ref[None, :]))
    return moved[np.arange(len(lam)), cols]


def eigen_of_case(name: str, *, closed_loop: bool, segments: int | None = None) -> Eigen:
    """Build linearisation case ``name`` (:func:`scenarios.registry.linearizations`) and linearise it.

    ``segments``: passed to the case's build (``build(closed_loop, segments=N)``) where it has a
    discretisation to choose; a case without one refuses it.
    """
    from scenarios.registry import linearizations

    cases = linearizations()
    if name not in cases:
        raise ValueError(f"unknown eig case {name!r}; known: {', '.join(cases)}")
    if segments is None:
        built = cases[name].build(closed_loop)
    else:
        try:
            built = cases[name].build(closed_loop, segments=segments)
        except TypeError as exc:
            if "segments" not in str(exc):
                raise
            raise ValueError(f"eig case {name!r} has no segments to choose (--segments {segments!r})") from None
    return eigen_of_built(built)


def eigen_of_built(built: dict) -> Eigen:
    """Linearise a built case (the dict of :class:`scenarios.system.Linearization`'s ``build``)."""
    from scenarios.loop import substeps

    plant = built["plant"]
    period = float(built["period_s"])
    n_sub = substeps(period, plant.model.opt.timestep)
    kw = dict(command=built.get("command"), sensors=built.get("sensors"), controller=built.get("controller"),
              eps=built.get("eps", 1e-6))
    jac = transition_jacobian(plant, period, n_sub, **kw)
    if not built.get("resolve_aliasing", False) or n_sub == 1:
        return continuous_eigen(jac, period)
    dt = float(plant.model.opt.timestep)
    reference = np.linalg.eigvals(transition_jacobian(plant, dt, 1, **kw))
    return _eigen_with_reference(jac, period, reference, dt)


def _eigen_with_reference(jacobian: np.ndarray, period_s: float, reference_mu: np.ndarray, reference_dt_s: float,
                          *, min_abs_mu: float = 1e-12) -> Eigen:
    """:func:`continuous_eigen` of ``jacobian`` with each λ on the branch of its partner in the reference map."""
    mu = np.linalg.eigvals(jacobian)
    keep = np.abs(mu) > min_abs_mu
    ref = np.asarray(reference_mu)
    ref = ref[np.abs(ref) > min_abs_mu]
    lam = np.array([cmath.log(m) / period_s for m in mu[keep]])
    ref_lam = np.array([cmath.log(m) / reference_dt_s for m in ref])
    if len(ref_lam) != len(lam):
        raise ValueError(f"the one-step map has {len(ref_lam)} eigenvalues, the period's {len(lam)}")
    return _classify(unalias(lam, period_s, ref_lam))


def _table(title: str, eig: Eigen) -> str:
    lines = [title, f"  {'omega (rad/s)':>14} {'f (Hz)':>10} {'zeta':>9}"]
    for m in eig.modes:
        lines.append(f"  {m.omega_rad_s:>14.5g} {m.f_hz:>10.5g} {m.zeta:>9.4f}")
    if eig.real_poles_1_s:
        lines.append("  real poles (1/s): " + ", ".join(f"{p:.5g}" for p in eig.real_poles_1_s))
    return "\n".join(lines)


def eig_command(args, parser) -> int:
    """The CLI's ``eig`` command (see :mod:`scenarios.cli`)."""
    try:
        seg = getattr(args, "segments", None)
        open_loop = eigen_of_case(args.name, closed_loop=False, segments=seg)
        closed = eigen_of_case(args.name, closed_loop=True, segments=seg) if args.closed_loop else None
    except ValueError as exc:
        parser.error(str(exc))
    if args.json:
        out = {"open_loop": [m.as_dict() for m in open_loop.modes],
               "open_loop_real_poles_1_s": list(open_loop.real_poles_1_s)}
        if closed is not None:
            out["closed_loop"] = [m.as_dict() for m in closed.modes]
            out["closed_loop_real_poles_1_s"] = list(closed.real_poles_1_s)
        from scenarios.output import dumps_json

        print(dumps_json(out))  # strict JSON: null for NaN/inf
    else:
        print(_table(f"{args.name}: open loop", open_loop))
        if closed is not None:
            print(_table(f"{args.name}: closed loop", closed))
    return 0
