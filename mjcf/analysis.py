"""Linear and static analysis of compiled MuJoCo models (pure functions).

Used by the hinge tuning, the boom-vs-FEM comparison and the tests.  Every
function addresses joints by name.

Two kinds of modal analysis live here:

* :func:`linear_modes` reads the joint springs and ``mj_fullM``: the matrices
  the hinge tuning itself solved for, so it reproduces the tuning targets by
  construction (a consistency check, not a measurement);
* :func:`continuous_modes`, :func:`step_modes` and
  :func:`free_response_eigenvalue` measure MuJoCo's dynamics independently
  of the tuning: finite differences of its inverse dynamics
  (``mjd_inverseFD``: the continuous-time linearisation), of one integrator
  step (``mjd_transitionFD``: the discrete map the simulation actually runs,
  eigenvalues μ → λ = ln(μ)/Δt, which shows the integrator's frequency and
  damping shift) and a simulated free response of one mode shape (Prony fit).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.linalg


def dof_indices(model: mujoco.MjModel, joint_names: Sequence[str]) -> np.ndarray:
    """DOF addresses of the named 1-DOF joints, shape (n,)."""
    out = []
    for name in joint_names:
        joint = model.joint(name)
        out.append(int(model.jnt_dofadr[joint.id]))
    return np.asarray(out, dtype=int)


def qpos_indices(model: mujoco.MjModel, joint_names: Sequence[str]) -> np.ndarray:
    """qpos addresses of the named 1-DOF joints, shape (n,)."""
    return np.asarray([int(model.jnt_qposadr[model.joint(n).id]) for n in joint_names], dtype=int)


def mass_matrix(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Dense joint-space inertia (armature included) at ``data.qpos``, (nv, nv)."""
    mujoco.mj_forward(model, data)
    dense = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, dense)
    return dense


@dataclass(frozen=True)
class LinearModes:
    """Undamped modes of a joint subset about a configuration.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (n,)
        Natural frequencies, ascending (Hz).
    shapes : ndarray, shape (n, n)
        Mass-normalised mode shapes in joint coordinates (columns) (rad).
    mass : ndarray, shape (n, n)
        Joint-space inertia of the subset (kg m²).
    stiffness : ndarray, shape (n, n)
        Joint stiffness of the subset (N m/rad).
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray

    @property
    def omega_rad_s(self) -> np.ndarray:
        return 2.0 * np.pi * self.frequencies_hz

    def damping_ratios(self, damping: np.ndarray) -> np.ndarray:
        """Modal damping ratios φᵀDφ / (2ω) for a joint damping matrix D (n, n)."""
        modal = np.einsum("ij,ik,kj->j", self.shapes, damping, self.shapes)
        return modal / (2.0 * self.omega_rad_s)


def linear_modes(model: mujoco.MjModel, data: mujoco.MjData, joint_names: Sequence[str]) -> LinearModes:
    """Modes of the named hinge joints with all other DOFs held fixed.

    The stiffness is the joints' linear spring coefficient; gravity (geometric)
    stiffness is left out, as in the FE modal analysis.  These are the
    matrices the hinge tuning solved for: on a tuned chain the matched modes
    come back by construction.  To measure MuJoCo, use
    :func:`continuous_modes` / :func:`step_modes`.
    """
    dofs = dof_indices(model, joint_names)
    full = mass_matrix(model, data)
    mass = full[np.ix_(dofs, dofs)]
    stiff = np.diag([float(model.jnt_stiffness[model.joint(n).id]) for n in joint_names])
    eigvals, shapes = scipy.linalg.eigh(stiff, mass)
    return LinearModes(np.sqrt(np.maximum(eigvals, 0.0)) / (2.0 * np.pi), shapes, mass, stiff)


def max_frequency_rad_s(model: mujoco.MjModel, data: mujoco.MjData, joint_names: Sequence[str]) -> float:
    """Highest natural frequency of the named spring joints (rad/s)."""
    return float(linear_modes(model, data, joint_names).omega_rad_s[-1])


def solve_static_hinges(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    joint_names: Sequence[str],
    *,
    tol_rad: float = 1e-12,
    max_iter: int = 200,
    max_step_rad: float = 0.5,
) -> int:
    """Put the named spring joints at static equilibrium, in place.

    The loads are everything MuJoCo's smooth dynamics applies at zero
    velocity: joint springs, gravity and any ``qfrc_applied`` /
    ``xfrc_applied`` (e.g. an extra tip force).  All other joints keep their
    ``data.qpos``.  Solves ``qfrc_smooth(q) = 0`` restricted to the named
    DOFs (= ``K (q - q_spring) + qfrc_bias(q) - applied = 0``) by Newton
    iterations with a finite-differenced Jacobian.  Returns the iteration
    count.  Constraint forces (e.g. a loop-closing equality) are not
    included: only call this for joints whose statics does not involve them.
    A Newton step is limited to ``max_step_rad`` per joint.  Raises
    ``RuntimeError`` if the iteration fails (no traceback-worthy
    ``LinAlgError``).
    """
    dofs = dof_indices(model, joint_names)
    qadr = qpos_indices(model, joint_names)
    data.qvel[:] = 0.0

    def residual() -> np.ndarray:
        mujoco.mj_forward(model, data)
        return -data.qfrc_smooth[dofs].copy()

    r = residual()
    eps = 1e-7
    for it in range(max_iter):
        base = data.qpos[qadr].copy()
        jac = np.empty((len(dofs), len(dofs)))
        for j, a in enumerate(qadr):  # n is small: forward differences are cheap
            data.qpos[a] = base[j] + eps
            jac[:, j] = (residual() - r) / eps
            data.qpos[a] = base[j]
        try:
            step = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            raise RuntimeError(
                f"static solve: singular stiffness after {it} iterations (|r|={np.max(np.abs(r)):.3e}); "
                "the load is outside the range this equilibrium can be found from"
            ) from None
        largest = float(np.max(np.abs(step)))
        if largest > max_step_rad:  # damped Newton: far from equilibrium, do not jump across it
            step *= max_step_rad / largest
        data.qpos[qadr] = base + step
        r = residual()
        if np.max(np.abs(step)) < tol_rad:
            return it + 1
    raise RuntimeError(f"static solve did not converge in {max_iter} iterations (|r|={np.max(np.abs(r)):.3e})")


def linear_static_hinges(
    model: mujoco.MjModel, data: mujoco.MjData, joint_names: Sequence[str]
) -> np.ndarray:
    """Linear static hinge deflection K⁻¹(-gravity) about ``data.qpos``, shape (n,) (rad)."""
    dofs = dof_indices(model, joint_names)
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    k = np.array([float(model.jnt_stiffness[model.joint(n).id]) for n in joint_names])
    return -data.qfrc_bias[dofs] / k


def site_jacobian_z(model: mujoco.MjModel, data: mujoco.MjData, site: str, dofs: np.ndarray) -> np.ndarray:
    """World-z row of the translational Jacobian of ``site`` for the given DOFs, (n,) (m/rad)."""
    mujoco.mj_forward(model, data)
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, model.site(site).id)
    return jacp[2, dofs].copy()


# --------------------------------------------------------------------------
# Modes measured from MuJoCo's own dynamics (independent of the tuning)


@dataclass(frozen=True)
class DampedModes:
    """Oscillatory eigenvalue pairs of a linearisation, continuous time.

    λ = -ζ ω ± i ω sqrt(1 - ζ²): ω = |λ| is the undamped natural frequency
    (for proportional damping exactly the one of the undamped model) and
    ζ = -Re λ / |λ|.

    Attributes
    ----------
    eigenvalues : ndarray of complex, shape (n,)
        λ with Im λ > 0, ascending |λ| (1/s).
    real_poles_1_s : ndarray, shape (m,)
        The real eigenvalues (overdamped or rigid), ascending magnitude (1/s).
    """

    eigenvalues: np.ndarray
    real_poles_1_s: np.ndarray

    @property
    def omega_rad_s(self) -> np.ndarray:
        return np.abs(self.eigenvalues)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies |λ|/2π (Hz)."""
        return self.omega_rad_s / (2.0 * np.pi)

    @property
    def damping_ratios(self) -> np.ndarray:
        """-Re λ / |λ| (-)."""
        return -self.eigenvalues.real / self.omega_rad_s


def _damped_modes(lam: np.ndarray, *, oscillation_tol_rad_s: float = 1e-9) -> DampedModes:
    lam = np.asarray(lam, dtype=complex)
    osc = lam[lam.imag > oscillation_tol_rad_s]
    real = lam[np.abs(lam.imag) <= oscillation_tol_rad_s].real
    return DampedModes(osc[np.argsort(np.abs(osc))], real[np.argsort(np.abs(real))])


@dataclass(frozen=True)
class ContinuousLinearization:
    """M q̈ + D q̇ + K q = 0 of MuJoCo's dynamics about ``data``'s state (all DOFs).

    From ``mjd_inverseFD`` (central differences of ``mj_inverse`` with
    ``qacc = 0``): M = ∂f/∂q̈ (inertia with every armature), D = ∂f/∂q̇
    (joint and tendon damping), K = ∂f/∂q (springs, plus gravity's geometric
    stiffness where gravity is on).  Nothing is read from the tuning.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray

    def state_matrix(self) -> np.ndarray:
        """A (2 nv, 2 nv) of ẋ = A x, x = (q, q̇)."""
        n = self.mass.shape[0]
        minv_k = np.linalg.solve(self.mass, self.stiffness)
        minv_d = np.linalg.solve(self.mass, self.damping)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_d]])

    def modes(self) -> DampedModes:
        return _damped_modes(np.linalg.eigvals(self.state_matrix()))

    def undamped_shapes(self) -> tuple[np.ndarray, np.ndarray]:
        """ω (rad/s, ascending) and mass-normalised shapes (columns) of K φ = ω² M φ."""
        k = 0.5 * (self.stiffness + self.stiffness.T)
        m = 0.5 * (self.mass + self.mass.T)
        lam, phi = scipy.linalg.eigh(k, m)
        return np.sqrt(np.maximum(lam, 0.0)), phi


def continuous_linearization(model: mujoco.MjModel, data: mujoco.MjData, *, eps: float = 1e-6) -> ContinuousLinearization:
    """:class:`ContinuousLinearization` at ``data.qpos``/``data.qvel`` (``data`` is left as it was)."""
    saved = data.qacc.copy()
    data.qacc[:] = 0.0
    n = model.nv
    dfdq, dfdv, dfda = (np.zeros((n, n)) for _ in range(3))
    mujoco.mjd_inverseFD(model, data, eps, False, dfdq, dfdv, dfda, None, None, None, None)
    data.qacc[:] = saved
    mujoco.mj_forward(model, data)
    # mjd_* matrices are transposed w.r.t. the control convention: [i, j] = ∂f_j/∂x_i.
    return ContinuousLinearization(dfda.T.copy(), dfdv.T.copy(), dfdq.T.copy())


def continuous_modes(model: mujoco.MjModel, data: mujoco.MjData, *, eps: float = 1e-6) -> DampedModes:
    """Continuous-time modes of MuJoCo's dynamics (:func:`continuous_linearization`)."""
    return continuous_linearization(model, data, eps=eps).modes()


def transition_matrix(model: mujoco.MjModel, data: mujoco.MjData, *, eps: float = 1e-6) -> np.ndarray:
    """A = ∂x_{k+1}/∂x_k of one ``mj_step`` (``mjd_transitionFD``, centred), (2 nv + na)²."""
    n = 2 * model.nv + model.na
    a = np.zeros((n, n))
    mujoco.mjd_transitionFD(model, data, eps, True, a, None, None, None)
    return a


def step_modes(model: mujoco.MjModel, data: mujoco.MjData, *, eps: float = 1e-6) -> DampedModes:
    """Modes of the discrete map one ``mj_step`` applies (the integrator included).

    The eigenvalues μ of :func:`transition_matrix` become continuous ones by
    λ = ln(μ)/Δt; comparing them with :func:`continuous_modes` shows how the
    integrator (its step and scheme) shifts frequency and damping.
    """
    mu = np.linalg.eigvals(transition_matrix(model, data, eps=eps)).astype(complex)
    mu = mu[np.abs(mu) > 1e-300]
    return _damped_modes(np.log(mu) / float(model.opt.timestep))


def prony_eigenvalue(samples: np.ndarray, dt_s: float) -> complex:
    """λ (Im > 0) of a sampled single damped oscillation (rows: time, columns: channels).

    Second-order Prony: y_{k+1} = p1 y_k - p2 y_{k-1} by least squares over
    every channel, μ the root of μ² - p1 μ + p2 with Im > 0, λ = ln(μ)/dt.
    Exact for a pure damped mode of a linear sampled system.
    """
    y = np.asarray(samples, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    a = np.column_stack([y[1:-1].ravel(), -y[:-2].ravel()])
    (p1, p2), *_ = np.linalg.lstsq(a, y[2:].ravel(), rcond=None)
    roots = np.roots([1.0, -p1, p2])
    mu = complex(roots[np.argmax(np.imag(roots))])
    return complex(np.log(mu) / dt_s)


def free_response_eigenvalue(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    shape: np.ndarray,
    omega_guess_rad_s: float,
    *,
    amplitude_rad: float = 1e-5,
    periods: float = 5.0,
    samples_per_period: int = 24,
) -> complex:
    """λ of a mode measured by simulation: release the DOFs in ``shape`` and fit the response.

    The state ``data.qpos`` (+ ``amplitude_rad`` · shape / max|shape|, small
    enough to stay linear), ``qvel = 0`` is stepped with ``mj_step`` for
    ``periods`` periods of ``omega_guess_rad_s``; the generalised
    coordinates, sampled every ``m`` steps (about ``samples_per_period`` per
    period), are fitted by :func:`prony_eigenvalue`.  For a mode shape of a
    proportionally damped model the response stays in that mode, so the fit
    returns the mode's eigenvalue under the integrator.  ``data`` is left at
    the end of the run.  Only for models whose qpos is their DOF vector
    (hinges and slides: nq = nv).
    """
    if model.nq != model.nv or np.shape(shape) != (model.nv,):
        raise ValueError(f"free_response_eigenvalue needs nq = nv and a shape of length nv={model.nv}")
    dt = float(model.opt.timestep)
    period = 2.0 * np.pi / omega_guess_rad_s
    m = max(1, int(round(period / (samples_per_period * dt))))
    n_samples = int(np.ceil(periods * period / (m * dt))) + 1
    q0 = data.qpos.copy()
    shape = np.asarray(shape, dtype=float)
    data.qpos[:] = q0 + amplitude_rad * shape / np.max(np.abs(shape))
    data.qvel[:] = 0.0
    data.time = 0.0
    out = np.empty((n_samples, model.nq))
    out[0] = data.qpos - q0
    for k in range(1, n_samples):
        mujoco.mj_step(model, data, nstep=m)
        out[k] = data.qpos - q0
    return prony_eigenvalue(out, m * dt)
