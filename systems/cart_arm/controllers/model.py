"""Assumed-modes model of the flexible arm(s) on a cart (seed 004 eq. 1-16, A1-A8).

Plain numpy; no MuJoCo.  Generalised coordinates (SI)::

    one arm     ξ = (y, θ1, q1ᵀ)ᵀ                     (seed 004 eq. 1)
    articulated ξ = (y, θ1, θ2, q1ᵀ, q2ᵀ)ᵀ            (seed 004 eq. 10)

``y`` (m) is the cart position along the track, ``θ1`` (rad) the hub angle of
arm 1 relative to the cart, ``θ2`` (rad) the elbow angle of the forearm
relative to arm 1's *undeformed* axis (the x1-y1 frame of seed 004 Fig. 3),
``q`` (m) the modal coordinates of the deflection ``w(x, t) = Ψ(x)ᵀ q(t)``
(seed 004 eq. A3) with the exact clamped-free Euler-Bernoulli
eigenfunctions normalised to ``∫₀ᴸ Ψ_i² dx = L`` (so ``m_ij = ρ L δ_ij``
and ``κ_ij = ρ L ω_i² δ_ij``, seed 004 eq. 4-5).

The elbow hinge sits on arm 1's deformed tip, so its potentiometer (and
MuJoCo's elbow joint) reads the angle to the tip *tangent*, θ2_hinge; the
two are related by ``θ2 = θ2_hinge + ψ1'(L)ᵀ q1``
(:meth:`CartArmModel.theta2_from_hinge`).  In the paper's θ2 the forearm's
orientation is exactly θ1 + θ2 and the wire drive acts on the rigid
coordinates only, which keeps eq. 16-25 in their form.

Geometry: at θ1 = 0 the arm is perpendicular to the track (the cart moves
along the arm's normal n1 = (−sin θ1, cos θ1)), which is what the paper's
``ρ L² cos θ1 / 2`` coupling of ẏ and θ̇1 requires.  The deflection ``w`` is
positive along +n (toward +θ), so the surface strain of a gauge is
``ε = + h Ψ''(x_g)ᵀ q`` (seed 004 eq. 8) and is positive when the arm bends
toward +θ, as :class:`systems.cart_arm.measurements.CartArmMeasurements`
states.

The kinetic energy is the one of seed 004 eq. A1/A6 (velocity of a beam
point = cart velocity + rigid rotation of the *undeformed* axis + deflection
rate; the ``θ̇ × w`` term, second order in the deflection, is omitted as in
the paper), which gives an inertia matrix that depends on the angles only::

    M(ξ) = M₀ + Σ_k cos(a_k · ξ) M_k

with ``a_k`` = θ1 (one arm) and θ1, θ1+θ2, θ2 (articulated).  The nonlinear
force of eq. 6 / 14 is then, exactly, ``f = −Ṁ ξ̇ + ∂T/∂ξ`` =
``Σ_k sin(a_k·ξ) [ (a_k·ξ̇) M_k ξ̇ − ½ a_k (ξ̇ᵀ M_k ξ̇) ]``.

Corrections to the OCR'd equations (all derived from A1/A6, see
``tests/control/test_cart_arm_model.py`` for the checks)
-------------------------------------------------------------------------
1. Sign of q: the paper measures the deflection with the opposite sign
   (``−ẏ_1`` in A1/A6), so its ``−h1 cθ1``, ``−P1`` (eq. 4) and the signs
   of ``h`` in eq. 6/14 and of ``L̃`` (eq. 17) flip here.  Only the sign of
   every q column/row changes; nothing else.
2. A4 reads ``2T = ẏ² + ...``: the cart term is ``m ẏ²``.
3. Eq. 4 ``ρL Î1`` is ``m_ij = ρ ∫ Ψ_i Ψ_j dx = ρ L δ_ij`` (normalisation).
4. Eq. 7: the last term is ``−I_m N_g² θ̈`` (the OCR has θ).  For the cart,
   θ = y / r, the torque acts through the pulley, and the consistent forms
   are ``I_m N_g² / r²`` (mass) and ``(K_t K_b / R + C_v) N_g² / r²``
   (damping) for the y equation and ``B = N_g K_t / (R r)`` (N/V); the
   paper's "I_m N_g² / r", "/ r" and "N_g K_t r / R" (eq. 9, 16) are
   dimensionally inconsistent.
5. Articulated (eq. 12): the paper's matrix is the correct inertia matrix
   in the coordinates (y, θ1, φ = θ1 + θ2, q1, q2) — the forearm angle
   relative to the *cart*, which is the output angle of the second motor
   that sits on the cart and drives the forearm through a wire (1:1) — with
   the cosines written in the relative elbow angle θ2 = φ − θ1: its
   ``4 I1`` (= I1 + ρL·L²), ``ρ L³ cθ2 / 2``, ``I2``, ``3 ρ L² cθ1 / 2``,
   ``ρ L² c(θ1+θ2) / 2``, ``−L h2 cθ2`` and ``−ρ L² ψ1(L) cθ2 / 2`` all
   follow from A6 in those coordinates.  The OCR'd matrix is garbled in
   the flexible rows: the q1 row is ``−(h1 + ρ L ψ1(L)) cθ1``,
   ``−(P1 + ρ L² ψ1(L))``, ``−ρ L² ψ1(L) cθ2 / 2``,
   ``ρ L (Î1 + ψ1(L) ψ1(L)ᵀ)`` (the paper splits it over two rows), the q2
   row is ``−h2 c(θ1+θ2)``, ``−L h2 cθ2``, ``−P2``,
   ``cθ2 h2 ψ1(L)ᵀ``, ``ρ L Î2`` (the OCR has ``−ρ L Î1`` where ``−P2``
   belongs).  This module works in the relative angle θ2 (the potentiometer
   and MuJoCo's elbow hinge); ``paper_coordinates_matrix`` maps to the
   paper's coordinates and the test compares with the corrected eq. 12.
6. Eq. 14: the f of the paper is garbled (e.g. ``ρ L³ sθ2 θ̇2² / 2`` where
   dimensions need ``ρ L² ... L``, missing ``ρ L`` factors on the ψ1(L)
   terms); f here is computed exactly from M(ξ) (formula above), which
   reproduces eq. 6 for one arm.
7. A8: ``ρ L² c(θ1+θ2) ÿ`` is ``ρ L² c(θ1+θ2) φ̇ ẏ`` and ``−2 L c θ2 h2``
   has a missing ``θ̇1``/``φ̇`` pairing; both follow from item 5.

The second motor (articulated) drives the forearm either through the wire
(``elbow_drive="wire"``, the paper and :mod:`systems.cart_arm.params`: the motor's
output angle is ψ = n_w (θ1 + θ2) = n_w φ, n_w = ``CartArmParams.elbow_ratio``
motor-output rad per rad of the forearm's absolute angle φ) or directly at
the elbow hinge (``elbow_drive="joint"``: ψ = n_w θ2, the reaction acting on
arm 1).  The motor's reflected inertia, back-EMF damping and torque then
enter along the drive vector d = ∂ψ/∂ξ (``M̄ += I_m N_g² d dᵀ``,
``C̄ += c d dᵀ``, ``B = N_g K_t / R · d``), which is the paper's eq. 16 for
the wire drive with n_w = 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from systems.cart_arm.params import CartArmParams, DCMotorParams, FlexibleArmParams

__all__ = [
    "ArmModes",
    "CartArmModel",
    "ELBOW_DRIVES",
    "arm_modes",
    "build_model",
    "clamped_free_roots",
    "mode_shapes",
    "modal_frequencies",
    "paper_coordinates_matrix",
]

ELBOW_DRIVES = ("wire", "joint")

_QUAD_POINTS = 200


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def clamped_free_roots(n_modes: int) -> np.ndarray:
    """Roots λ_i = β_i L of ``1 + cos λ cosh λ = 0`` (clamped-free beam).

    Parameters
    ----------
    n_modes : int
        Number of roots (≥ 1).

    Returns
    -------
    numpy.ndarray
        λ_1 = 1.8751, λ_2 = 4.6941, ... (-).
    """
    if not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise ValueError(f"n_modes must be a positive integer, got {n_modes!r}")

    def g(lam: float) -> float:
        return math.cos(lam) + 1.0 / math.cosh(lam)

    roots = []
    for i in range(1, n_modes + 1):
        c = (i - 0.5) * math.pi
        roots.append(brentq(g, c - 0.5 * math.pi + 1e-9, c + 0.5))
    return np.array(roots)


def mode_shapes(x_m: np.ndarray, length_m: float, roots: np.ndarray, *, derivative: int = 0) -> np.ndarray:
    """Clamped-free eigenfunctions Ψ_i(x) (or their x-derivatives).

    ``Ψ = cosh βx − cos βx − σ (sinh βx − sin βx)``,
    ``σ = (cosh λ + cos λ) / (sinh λ + sin λ)``, normalised to
    ``∫₀ᴸ Ψ² dx = L`` (Ψ(L) = ±2).  Evaluated in an overflow-free form.

    Parameters
    ----------
    x_m : array_like
        Positions from the clamp (m), 0 ≤ x ≤ L.
    length_m : float
        L (m).
    roots : numpy.ndarray
        λ_i from :func:`clamped_free_roots`.
    derivative : int, keyword-only
        0..3: Ψ, Ψ' (1/m), Ψ'' (1/m²), Ψ''' (1/m³).

    Returns
    -------
    numpy.ndarray
        Shape ``x.shape + (n,)``.
    """
    if derivative not in (0, 1, 2, 3):
        raise ValueError(f"derivative must be 0..3, got {derivative!r}")
    if not length_m > 0.0:
        raise ValueError(f"length_m must be positive, got {length_m!r}")
    x = np.asarray(x_m, dtype=float)[..., None]
    lam = np.asarray(roots, dtype=float)
    beta = lam / length_m
    sh, ch, s, c = np.sinh(lam), np.cosh(lam), np.sin(lam), np.cos(lam)
    sigma = (ch + c) / (sh + s)
    one_m_sigma = (-np.exp(-lam) + s - c) / (sh + s)
    z = beta * x
    ez, emz = np.exp(z - 0.0), np.exp(-z)
    a = 0.5 * (one_m_sigma * ez + (1.0 + sigma) * emz)  # cosh z − σ sinh z
    b = 0.5 * (one_m_sigma * ez - (1.0 + sigma) * emz)  # sinh z − σ cosh z
    sz, cz = np.sin(z), np.cos(z)
    if derivative == 0:
        out = a - cz + sigma * sz
    elif derivative == 1:
        out = beta * (b + sz + sigma * cz)
    elif derivative == 2:
        out = beta**2 * (a + cz - sigma * sz)
    else:
        out = beta**3 * (b - sz - sigma * cz)
    return out


def modal_frequencies(arm: FlexibleArmParams, n_modes: int) -> np.ndarray:
    """Clamped-free natural frequencies ω_i = λ_i² √(EI / (ρ L⁴)) (rad/s)."""
    lam = clamped_free_roots(n_modes)
    return lam**2 * math.sqrt(arm.bending_stiffness_n_m2 / (arm.mass_per_length_kg_m * arm.length_m**4))


@dataclass(frozen=True)
class ArmModes:
    """Modal integrals of one clamped-free arm (seed 004 eq. A4-A8).

    Attributes
    ----------
    length_m, mass_per_length_kg_m, bending_stiffness_n_m2 : float
        L (m), ρ (kg/m), EI (N m²).
    roots : numpy.ndarray
        λ_i = β_i L (-).
    omega_rad_s : numpy.ndarray
        ω_i (rad/s), clamped-free.
    i_rot_kg_m2 : float
        I = ∫ ρ x² dx = ρ L³ / 3 (kg m²).
    h_kg : numpy.ndarray
        h_i = ∫ ρ Ψ_i dx (kg).
    p_kg_m : numpy.ndarray
        P_i = ∫ ρ x Ψ_i dx (kg m).
    m_kg : numpy.ndarray
        m_ij = ∫ ρ Ψ_i Ψ_j dx (kg), = ρ L δ_ij.
    kappa_n_m : numpy.ndarray
        κ_ij = ∫ EI Ψ_i'' Ψ_j'' dx (N/m), = ρ L ω_i² δ_ij.
    tip : numpy.ndarray
        ψ_i(L) (-).
    tip_slope_per_m : numpy.ndarray
        ψ_i'(L) (1/m).
    gauge_positions_m : tuple of float
        Strain-gauge positions (m).
    strain_matrix : numpy.ndarray
        c_ε = h [Ψ_j''(x_g)] (1/m), ε = c_ε q (seed 004 eq. 8 without c_s).
    damping_ratios : numpy.ndarray
        Structural modal damping ζ_i (-).
    """

    length_m: float
    mass_per_length_kg_m: float
    bending_stiffness_n_m2: float
    roots: np.ndarray
    omega_rad_s: np.ndarray
    i_rot_kg_m2: float
    h_kg: np.ndarray
    p_kg_m: np.ndarray
    m_kg: np.ndarray
    kappa_n_m: np.ndarray
    tip: np.ndarray
    tip_slope_per_m: np.ndarray
    gauge_positions_m: tuple[float, ...]
    strain_matrix: np.ndarray
    damping_ratios: np.ndarray

    @property
    def n_modes(self) -> int:
        """Number of assumed modes n."""
        return int(self.roots.size)

    @property
    def mass_kg(self) -> float:
        """ρ L (kg)."""
        return self.mass_per_length_kg_m * self.length_m

    def shapes(self, x_m: np.ndarray, *, derivative: int = 0) -> np.ndarray:
        """Ψ(x) (or a derivative) of this arm; see :func:`mode_shapes`."""
        return mode_shapes(x_m, self.length_m, self.roots, derivative=derivative)


def arm_modes(arm: FlexibleArmParams, n_modes: int = 2) -> ArmModes:
    """Modal integrals of ``arm`` with ``n_modes`` exact clamped-free modes.

    h and P use the closed forms ``∫Ψ = 2σ/β`` and ``∫xΨ = 2/β²``; m and κ
    are integrated (Gauss-Legendre) so that orthogonality is computed, not
    assumed.

    Raises
    ------
    ValueError
        If a beam property is not positive or a gauge lies outside [0, L].
    """
    L, rho, ei = arm.length_m, arm.mass_per_length_kg_m, arm.bending_stiffness_n_m2
    for name, v in (("length_m", L), ("mass_per_length_kg_m", rho), ("bending_stiffness_n_m2", ei),
                    ("half_thickness_m", arm.half_thickness_m)):
        if not (v > 0.0 and math.isfinite(v)):
            raise ValueError(f"arm.{name} must be positive and finite, got {v!r}")
    for xg in arm.gauge_positions_m:
        if not 0.0 <= xg <= L:
            raise ValueError(f"gauge position {xg!r} m outside the arm [0, {L}] m")
    lam = clamped_free_roots(n_modes)
    beta = lam / L
    sigma = (np.cosh(lam) + np.cos(lam)) / (np.sinh(lam) + np.sin(lam))
    xg_, wg_ = np.polynomial.legendre.leggauss(_QUAD_POINTS)
    x = 0.5 * L * (xg_ + 1.0)
    w = 0.5 * L * wg_
    psi = mode_shapes(x, L, lam)
    psi2 = mode_shapes(x, L, lam, derivative=2)
    m = rho * (psi * w[:, None]).T @ psi
    kappa = ei * (psi2 * w[:, None]).T @ psi2
    zeta = np.zeros(n_modes)
    dr = tuple(arm.damping_ratios)
    zeta[: min(n_modes, len(dr))] = dr[:n_modes]
    gauges = tuple(float(v) for v in arm.gauge_positions_m)
    strain = arm.half_thickness_m * mode_shapes(np.array(gauges), L, lam, derivative=2).reshape(len(gauges), n_modes)
    return ArmModes(
        length_m=L,
        mass_per_length_kg_m=rho,
        bending_stiffness_n_m2=ei,
        roots=_frozen(lam),
        omega_rad_s=_frozen(lam**2 * math.sqrt(ei / (rho * L**4))),
        i_rot_kg_m2=rho * L**3 / 3.0,
        h_kg=_frozen(rho * 2.0 * sigma / beta),
        p_kg_m=_frozen(rho * 2.0 / beta**2),
        m_kg=_frozen(m),
        kappa_n_m=_frozen(kappa),
        tip=_frozen(mode_shapes(np.array([L]), L, lam)[0]),
        tip_slope_per_m=_frozen(mode_shapes(np.array([L]), L, lam, derivative=1)[0]),
        gauge_positions_m=gauges,
        strain_matrix=_frozen(strain),
        damping_ratios=_frozen(zeta),
    )


def _motor_gains(motor: DCMotorParams, scale: float) -> tuple[float, float, float]:
    """(reflected inertia, damping, input gain) of seed 004 eq. 7 at the output.

    ``scale`` converts the output coordinate to the gear output angle
    (1 for a rotation, 1/r for the cart: the /r² and /r of the corrected
    eq. 9).
    """
    n2 = motor.gear_ratio**2
    inertia = motor.rotor_inertia_kg_m2 * n2 * scale**2
    damping = (motor.torque_constant_n_m_a * motor.back_emf_v_s_rad / motor.resistance_ohm
               + motor.viscous_drag_n_m_s_rad) * n2 * scale**2
    gain = motor.gear_ratio * motor.torque_constant_n_m_a / motor.resistance_ohm * scale
    return inertia, damping, gain


@dataclass(frozen=True)
class CartArmModel:
    """Nonlinear assumed-modes model ``M̄ ξ̈ + C̄ ξ̇ + K ξ = B E_a + f`` (seed 004 eq. 9 / 16).

    Build with :func:`build_model`.  All matrices SI, in the coordinates of
    the module docstring.

    Attributes
    ----------
    articulated : bool
    arms : tuple of ArmModes
        Arm 1 (and the forearm).
    names : tuple of str
        Coordinate names (``"y"``, ``"theta1"``, ``"theta2"``, ``"q1_1"``, ...).
    n_rigid : int
        2 (one arm) or 3 (articulated).
    m0 : numpy.ndarray
        Constant part of M̄ (beam + cart + motors).
    mk : tuple of numpy.ndarray
        M_k, the coefficients of cos(a_k · ξ).
    ak : tuple of numpy.ndarray
        a_k, the angle combinations.
    motor_inertia : numpy.ndarray
        The motor part of M̄ (already in ``m0``).
    c_bar : numpy.ndarray
        C̄ (motor back-EMF + viscous drag, structural modal damping).
    k : numpy.ndarray
        K (eq. 5 / 13).
    b : numpy.ndarray
        B (n × motors): generalised force per volt.
    voltage_limits_v : tuple of float
        Saturation of each motor (V).
    elbow_drive : str
        ``"wire"`` or ``"joint"`` (articulated only).
    """

    articulated: bool
    arms: tuple[ArmModes, ...]
    names: tuple[str, ...]
    n_rigid: int
    m0: np.ndarray
    mk: tuple[np.ndarray, ...]
    ak: tuple[np.ndarray, ...]
    motor_inertia: np.ndarray
    c_bar: np.ndarray
    k: np.ndarray
    b: np.ndarray
    voltage_limits_v: tuple[float, ...]
    elbow_drive: str = "wire"
    _flex_slices: tuple[slice, ...] = field(default=(), repr=False)

    # ------------------------------------------------------------------ sizes
    @property
    def n(self) -> int:
        """Number of generalised coordinates."""
        return len(self.names)

    @property
    def n_inputs(self) -> int:
        """Number of motors (2 or 3)."""
        return self.b.shape[1]

    @property
    def n_flex(self) -> int:
        """Number of modal coordinates."""
        return self.n - self.n_rigid

    def flex_slice(self, arm: int) -> slice:
        """Slice of ξ holding the modal coordinates of ``arm`` (0 or 1)."""
        if arm not in range(len(self.arms)):
            raise ValueError(f"arm must be 0..{len(self.arms) - 1}, got {arm!r}")
        return self._flex_slices[arm]

    # --------------------------------------------------------------- dynamics
    def _check(self, v: np.ndarray, name: str) -> np.ndarray:
        v = np.asarray(v, dtype=float)
        if v.shape != (self.n,):
            raise ValueError(f"{name} must have shape ({self.n},), got {v.shape}")
        return v

    def mass_matrix(self, xi: np.ndarray, *, motors: bool = True) -> np.ndarray:
        """M̄(ξ) (eq. 9 / 16), or the beam+cart M(ξ) of eq. 4 / 12 with ``motors=False``."""
        xi = self._check(xi, "xi")
        m = self.m0.copy()
        for a, mk in zip(self.ak, self.mk):
            m += math.cos(float(a @ xi)) * mk
        if not motors:
            m -= self.motor_inertia
        return m

    def nonlinear_force(self, xi: np.ndarray, xi_dot: np.ndarray) -> np.ndarray:
        """f(ξ, ξ̇) of eq. 6 / 14 (N, N m, N): ``−Ṁ ξ̇ + ∂T/∂ξ``, exact for this M."""
        xi = self._check(xi, "xi")
        xd = self._check(xi_dot, "xi_dot")
        f = np.zeros(self.n)
        for a, mk in zip(self.ak, self.mk):
            mx = mk @ xd
            f += math.sin(float(a @ xi)) * (float(a @ xd) * mx - 0.5 * a * float(xd @ mx))
        return f

    def accelerations(self, xi: np.ndarray, xi_dot: np.ndarray, e_a: np.ndarray) -> np.ndarray:
        """ξ̈ of eq. 9 / 16 for the motor voltages ``e_a`` (V)."""
        e_a = np.asarray(e_a, dtype=float)
        if e_a.shape != (self.n_inputs,):
            raise ValueError(f"e_a must have shape ({self.n_inputs},), got {e_a.shape}")
        rhs = self.b @ e_a + self.nonlinear_force(xi, xi_dot) - self.c_bar @ xi_dot - self.k @ xi
        return np.linalg.solve(self.mass_matrix(xi), rhs)

    def kinetic_energy(self, xi: np.ndarray, xi_dot: np.ndarray, *, motors: bool = False) -> float:
        """T = ½ ξ̇ᵀ M ξ̇ (J) (beam and cart; motors' rotors with ``motors=True``)."""
        xd = self._check(xi_dot, "xi_dot")
        return 0.5 * float(xd @ self.mass_matrix(xi, motors=motors) @ xd)

    def linearization(self) -> tuple[np.ndarray, np.ndarray]:
        """First-order (A, B) at ξ = ξ̇ = 0, state x = (ξ, ξ̇)."""
        n = self.n
        m_inv = np.linalg.inv(self.mass_matrix(np.zeros(n)))
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -m_inv @ self.k
        a[n:, n:] = -m_inv @ self.c_bar
        b = np.zeros((2 * n, self.n_inputs))
        b[n:] = m_inv @ self.b
        return a, b

    # ---------------------------------------------------------------- outputs
    def strain(self, xi: np.ndarray, arm: int) -> np.ndarray:
        """Gauge strains ε = c_ε q of ``arm`` (-) (seed 004 eq. 8 / 15 without c_s)."""
        xi = self._check(xi, "xi")
        return self.arms[arm].strain_matrix @ xi[self.flex_slice(arm)]

    def theta2_from_hinge(self, theta2_hinge_rad: float, q1_m: np.ndarray) -> float:
        """θ2 of this model (to arm 1's undeformed axis) from the elbow hinge angle (rad).

        ``θ2 = θ2_hinge + ψ1'(L)ᵀ q1`` (module docstring).
        """
        if not self.articulated:
            raise ValueError("theta2_from_hinge needs the articulated model")
        return float(theta2_hinge_rad) + float(self.arms[0].tip_slope_per_m @ np.asarray(q1_m, dtype=float))

    def tip_deflection(self, xi: np.ndarray, arm: int) -> float:
        """w(L) = ψ(L)ᵀ q of ``arm`` (m), relative to its undeformed axis."""
        xi = self._check(xi, "xi")
        return float(self.arms[arm].tip @ xi[self.flex_slice(arm)])


def build_model(params: CartArmParams, *, n_modes: int = 2, elbow_drive: str = "wire") -> CartArmModel:
    """The model of seed 004 eq. 3-16 for ``params``.

    Parameters
    ----------
    params : systems.cart_arm.params.CartArmParams
        One arm or articulated (``params.articulated``).
    n_modes : int, keyword-only
        Assumed modes per arm (the paper: 2).
    elbow_drive : {"wire", "joint"}, keyword-only
        How the second motor drives the elbow (module docstring).

    Returns
    -------
    CartArmModel
    """
    if not isinstance(params, CartArmParams):
        raise ValueError(f"params must be a CartArmParams, got {type(params).__name__}")
    if elbow_drive not in ELBOW_DRIVES:
        raise ValueError(f"elbow_drive must be one of {ELBOW_DRIVES}, got {elbow_drive!r}")
    r = params.pulley_radius_m
    if not r > 0.0:
        raise ValueError(f"pulley_radius_m must be positive, got {r!r}")
    m_cart = params.total_cart_mass_kg
    if not m_cart > 0.0:
        raise ValueError(f"total cart mass must be positive, got {m_cart!r}")
    arm1 = arm_modes(params.arm, n_modes)
    arms = (arm1,)
    nr = 2
    if params.articulated:
        arms = (arm1, arm_modes(params.forearm, n_modes))
        nr = 3
        if not params.elbow_ratio > 0.0:
            raise ValueError(f"elbow_ratio must be positive, got {params.elbow_ratio!r}")
        if params.elbow_mass_kg < 0.0:
            raise ValueError(f"elbow_mass_kg must be ≥ 0, got {params.elbow_mass_kg!r}")
    n = nr + sum(a.n_modes for a in arms)
    slices = []
    start = nr
    for a in arms:
        slices.append(slice(start, start + a.n_modes))
        start += a.n_modes
    iy, i1 = 0, 1

    def unit(i: int) -> np.ndarray:
        e = np.zeros(n)
        e[i] = 1.0
        return e

    def sym(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.outer(u, v) + np.outer(v, u)

    s1 = slices[0]
    m0 = np.zeros((n, n))
    m0[iy, iy] = m_cart + arm1.mass_kg
    # arm 1 about the hub: I1 θ̇1² + 2 θ̇1 P1ᵀ q̇1 + q̇1ᵀ m1 q̇1 (A4)
    m0[i1, i1] += arm1.i_rot_kg_m2
    m0[i1, s1] += arm1.p_kg_m
    m0[s1, i1] += arm1.p_kg_m
    m0[s1, s1] += arm1.m_kg
    b1 = 0.5 * arm1.mass_per_length_kg_m * arm1.length_m**2  # ρ L² / 2
    w1 = np.zeros(n)
    w1[i1] = b1
    w1[s1] = arm1.h_kg
    names = ["y", "theta1"] + [f"q1_{j + 1}" for j in range(arm1.n_modes)]
    if not params.articulated:
        mk = (sym(unit(iy), w1),)
        ak = (unit(i1),)
    else:
        i2 = 2
        arm2 = arms[1]
        s2 = slices[1]
        names = ["y", "theta1", "theta2"] + [f"q1_{j + 1}" for j in range(arm1.n_modes)] + [
            f"q2_{j + 1}" for j in range(arm2.n_modes)]
        mu = arm2.mass_kg + params.elbow_mass_kg  # what translates with the elbow
        L1 = arm1.length_m
        u = np.zeros(n)  # elbow normal velocity u = L θ̇1 + ψ1(L)ᵀ q̇1
        u[i1] = L1
        u[s1] = arm1.tip
        om = unit(i1) + unit(i2)  # forearm angular velocity Ω = θ̇1 + θ̇2
        b2 = 0.5 * arm2.mass_per_length_kg_m * arm2.length_m**2
        rvec = b2 * om  # forearm moment vector b2 Ω + h2ᵀ q̇2
        rvec[s2] = arm2.h_kg
        m0[iy, iy] += mu
        m0 += mu * np.outer(u, u)
        # forearm about the elbow: I2 Ω² + 2 Ω P2ᵀ q̇2 + q̇2ᵀ m2 q̇2
        m0 += arm2.i_rot_kg_m2 * np.outer(om, om)
        p2 = np.zeros(n)
        p2[s2] = arm2.p_kg_m
        m0 += sym(om, p2)
        m0[s2, s2] += arm2.m_kg
        g = w1 + mu * u
        mk = (sym(unit(iy), g), sym(unit(iy), rvec), sym(u, rvec))
        ak = (unit(i1), unit(i1) + unit(i2), unit(i2))
    # motors (corrected eq. 7, 9, 16)
    motors = [(params.cart_motor, 1.0 / r, unit(iy)), (params.arm_motor, 1.0, unit(i1))]
    if params.articulated:
        nw = params.elbow_ratio
        d2 = nw * unit(2) if elbow_drive == "joint" else nw * (unit(1) + unit(2))
        motors.append((params.forearm_motor, 1.0, d2))
    m_mot = np.zeros((n, n))
    c_bar = np.zeros((n, n))
    b = np.zeros((n, len(motors)))
    limits = []
    for j, (motor, scale, d) in enumerate(motors):
        for nm, v in (("torque_constant_n_m_a", motor.torque_constant_n_m_a),
                      ("resistance_ohm", motor.resistance_ohm), ("gear_ratio", motor.gear_ratio),
                      ("voltage_limit_v", motor.voltage_limit_v)):
            if not v > 0.0:
                raise ValueError(f"motor {j} {nm} must be positive, got {v!r}")
        inertia, damping, gain = _motor_gains(motor, scale)
        m_mot += inertia * np.outer(d, d)
        c_bar += damping * np.outer(d, d)
        b[:, j] = gain * d
        limits.append(float(motor.voltage_limit_v))
    m0 = m0 + m_mot
    k = np.zeros((n, n))
    for a, sl in zip(arms, slices):
        k[sl, sl] = a.kappa_n_m
        c_bar[sl, sl] += np.diag(2.0 * a.damping_ratios * a.omega_rad_s * np.diag(a.m_kg))
    return CartArmModel(
        articulated=bool(params.articulated),
        arms=arms,
        names=tuple(names),
        n_rigid=nr,
        m0=_frozen(m0),
        mk=tuple(_frozen(x) for x in mk),
        ak=tuple(_frozen(x) for x in ak),
        motor_inertia=_frozen(m_mot),
        c_bar=_frozen(c_bar),
        k=_frozen(k),
        b=_frozen(b),
        voltage_limits_v=tuple(limits),
        elbow_drive=elbow_drive,
        _flex_slices=tuple(slices),
    )


def paper_coordinates_matrix(model: CartArmModel) -> np.ndarray:
    """S with ξ = S ξ_paper: the paper's coordinates (sign of q flipped; φ = θ1 + θ2).

    One arm: ξ_paper = (y, θ1, −q1).  Articulated: (y, θ1, φ, −q1, −q2)
    with φ = θ1 + θ2 the forearm angle relative to the cart (module
    docstring, correction 5).  A matrix X in ξ becomes Sᵀ X S in the
    paper's coordinates; a gain G on (ξ, ξ̇) becomes G blkdiag(S, S).
    """
    s = np.eye(model.n)
    s[model.n_rigid:, model.n_rigid:] *= -1.0
    if model.articulated:
        s[2, 1] = -1.0  # θ2 = φ − θ1
    return s
