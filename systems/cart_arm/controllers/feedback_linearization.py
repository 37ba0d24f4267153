"""Transformation and feedback linearization of seed 004 eq. 17-25.

The transformation ``ξ = L̃ η`` (eq. 17) keeps the rigid coordinates and
adds a constant combination of the modal coordinates to them::

    L̃ = [[I, X],      γ0 = ξ_rigid − X q   (the new "rigid" coordinates)
         [0, I]]      γ1 = q

The columns (X; I) of the modal coordinates are chosen orthogonal to the
range of every angle-dependent inertia term M_k of
:class:`systems.cart_arm.controllers.model.CartArmModel` (``M_k L_f = 0``), so that
``M̃ = L̃ᵀ M̄ L̃`` has a constant flexible block M̃11 and a constant coupling
M̃01: the nonlinearity is confined to M̃00 (eq. 18 and the sentence after
it).

* One arm: ``X = −hᵀ / (ρ L² / 2)``, i.e. γ0 = (y, θ1 + 2 hᵀ q / (ρ L²)).
  The paper's ``L̃ = [[1,0,0],[0,1,h1],[0,0,ρL²Î/2]]`` is the same
  transformation with the modal columns scaled by ρL²/2 (and the paper's
  sign of q); the scaling is immaterial, unit columns are used here.
* Articulated: with the exact inertia (``systems.cart_arm.controllers.model``
  correction 5) the ranges of the cos θ1, cos(θ1+θ2) and cos θ2 terms span
  four directions and an *invertible* L̃ can satisfy only three of them.
  The OCR'd L̃ of the paper (entries ``3ρL[h11Ψ12(L) − h12Ψ11(L)]/2`` and
  ``3ρL²[h1i − ρLΨ1i(L)/2]/2``, a zero last row) is the fourth condition
  enforced on the arm-1 modes: the arm-1 modal columns are restricted to the
  direction orthogonal to ``v = h1 − (ρL/2) ψ1(L)``, which makes L̃
  singular.  Here L̃ stays invertible and satisfies the other three:
  for the arm-1 modes ``X_θ1 = −ψ1(L)ᵀ / L`` and ``X_θ2 = +ψ1(L)ᵀ / L``
  (γ0's θ1 entry is the angle of the hub-elbow chord, θ1 + θ2 unchanged),
  for the forearm modes ``X_θ2 = −h2ᵀ / (ρL²/2)``; the one remaining
  nonlinearity, ``(cos θ1 − 1) L vᵀ`` in the cart row of M̃01, is kept
  state dependent in eq. 21-24 (it would vanish
  only if h1 = ρLψ1(L)/2).

Eq. 21-23 are implemented with the state-dependent M̃01 (for one arm it is
constant and eq. 23 is algebraically eq. 24).  With the voltage of eq. 23
the rigid part follows eq. 22 *exactly*; the flexible part obeys eq. 25,
whose nonlinear remainder ``f_N + f̃1`` (plus, articulated,
``−(M̃01(θ) − M̃01(0))ᵀ γ̈0``) the paper drops for the design:
:meth:`FeedbackLinearization.eq25_remainder` returns it.  The linear model
of eq. 22 + 25 (remainder dropped) is
:meth:`FeedbackLinearization.linear_state_space`; it is the Jacobian
linearization of eq. 9 / 16 at the origin (same eigenvalues; the test
checks the similarity).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from systems.cart_arm.controllers.model import CartArmModel

__all__ = ["FeedbackLinearization", "StateSpace", "build_feedback_linearization", "transformation"]

_TOL = 1e-9


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _range(mk: np.ndarray) -> np.ndarray:
    w, v = np.linalg.eigh(mk)
    keep = np.abs(w) > _TOL * max(1.0, float(np.max(np.abs(w))))
    return v[:, keep]


def transformation(model: CartArmModel) -> tuple[np.ndarray, tuple[int, ...]]:
    """L̃ of seed 004 eq. 17 (module docstring) and the inertia terms left in M̃01.

    Returns
    -------
    l_tilde : numpy.ndarray
        (n, n), ξ = L̃ η, ``[[I, X], [0, I]]``.
    residual_terms : tuple of int
        Indices k of the M_k whose range could not be removed from the
        modal columns (empty for one arm; (0,) — the cos θ1 cart/arm-1 term —
        articulated).
    """
    n, nr = model.n, model.n_rigid
    e_y = np.zeros((n, 1))
    e_y[0, 0] = 1.0
    ranges = [_range(mk) for mk in model.mk]

    def solve(keep: list[int]) -> tuple[np.ndarray, float]:
        cons = np.hstack([e_y] + [ranges[k] for k in keep])  # (n, c): consᵀ (X; I) = 0
        cr, cf = cons[:nr].T, cons[nr:].T
        x, *_ = np.linalg.lstsq(cr, -cf, rcond=None)
        return x, float(np.max(np.abs(cr @ x + cf), initial=0.0))

    keep = list(range(len(model.mk)))
    x, res = solve(keep)
    residual: tuple[int, ...] = ()
    if res > 1e-8:
        for drop in range(len(model.mk)):
            trial = [k for k in keep if k != drop]
            x, res = solve(trial)
            if res <= 1e-8:
                residual = (drop,)
                break
        else:  # pragma: no cover - not reached for the seed-004 models
            raise ValueError("no invertible transformation localises the nonlinear inertia terms")
    l_tilde = np.eye(n)
    l_tilde[:nr, nr:] = x
    return l_tilde, residual


@dataclass(frozen=True)
class StateSpace:
    """A first-order linear model ``ẋ = A x + B u``, ``y = C x``.

    Attributes
    ----------
    a, b, c : numpy.ndarray
    state_names, output_names : tuple of str
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    state_names: tuple[str, ...]
    output_names: tuple[str, ...]

    def poles(self) -> np.ndarray:
        """Eigenvalues of A (rad/s), sorted by magnitude."""
        ev = np.linalg.eigvals(self.a)
        return ev[np.lexsort((ev.imag, np.abs(ev)))]


@dataclass(frozen=True)
class FeedbackLinearization:
    """The feedback linearization of seed 004 eq. 17-25 for one model.

    Build with :func:`build_feedback_linearization`.  Block names follow the
    paper: index 0 = rigid (γ0, ``n_rigid``), 1 = flexible (γ1).

    Attributes
    ----------
    model : CartArmModel
    l_tilde, l_inv : numpy.ndarray
        L̃ (eq. 17) and its inverse.
    x01 : numpy.ndarray
        L̃01 = X (n_rigid × n_flex).
    residual_terms : tuple of int
        Inertia terms left state dependent in M̃01 (see :func:`transformation`).
    m11 : numpy.ndarray
        M̃11 (constant).
    c_tilde, k_tilde : numpy.ndarray
        C̃ = L̃ᵀ C̄ L̃, K̃ = L̃ᵀ K L̃ (constant).
    b0 : numpy.ndarray
        B0, the rigid rows of B (n_rigid × motors).
    m01_0, mhat00, bhat0, chat00, chat01, khat00, khat01 : numpy.ndarray
        The matrices of eq. 22 (M̂00 = M̃_e at ξ = 0, etc.).
    """

    model: CartArmModel
    l_tilde: np.ndarray
    l_inv: np.ndarray
    x01: np.ndarray
    residual_terms: tuple[int, ...]
    m11: np.ndarray
    c_tilde: np.ndarray
    k_tilde: np.ndarray
    b0: np.ndarray
    m01_0: np.ndarray
    mhat00: np.ndarray
    bhat0: np.ndarray
    chat00: np.ndarray
    chat01: np.ndarray
    khat00: np.ndarray
    khat01: np.ndarray

    # ------------------------------------------------------------- pieces
    def transformed_mass(self, xi: np.ndarray) -> np.ndarray:
        """M̃(ξ) = L̃ᵀ M̄(ξ) L̃ (eq. 18)."""
        return self.l_tilde.T @ self.model.mass_matrix(xi) @ self.l_tilde

    def _hats(self, m01: np.ndarray) -> tuple[np.ndarray, ...]:
        nr = self.model.n_rigid
        w = m01 @ np.linalg.inv(self.m11)
        ct, kt = self.c_tilde, self.k_tilde
        chat00 = ct[:nr, :nr] - w @ ct[:nr, nr:].T
        chat01 = ct[:nr, nr:] - w @ ct[nr:, nr:]
        khat00 = kt[:nr, :nr] - w @ kt[:nr, nr:].T
        khat01 = kt[:nr, nr:] - w @ kt[nr:, nr:]
        bhat0 = self.b0 - w @ self.x01.T @ self.b0
        return w, chat00, chat01, khat00, khat01, bhat0

    def _split(self, xi: np.ndarray, xi_dot: np.ndarray) -> tuple[np.ndarray, ...]:
        nr = self.model.n_rigid
        eta = self.l_inv @ xi
        eta_dot = self.l_inv @ xi_dot
        return eta[:nr], eta[nr:], eta_dot[:nr], eta_dot[nr:]

    def rigid_acceleration(self, xi: np.ndarray, xi_dot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """γ̈0 prescribed by the linear eq. 22 for the modified input U."""
        g0, g1, g0d, g1d = self._split(xi, xi_dot)
        rhs = (self.bhat0 @ u - self.chat00 @ g0d - self.chat01 @ g1d
               - self.khat00 @ g0 - self.khat01 @ g1)
        return np.linalg.solve(self.mhat00, rhs)

    def voltage(self, xi: np.ndarray, xi_dot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """E_a(t) of eq. 23 (V) that makes eq. 21 equal to eq. 22.

        Parameters
        ----------
        xi, xi_dot : numpy.ndarray
            ξ, ξ̇ (SI).
        u : numpy.ndarray
            Modified input U (V) of eq. 22.
        """
        xi = np.asarray(xi, dtype=float)
        xi_dot = np.asarray(xi_dot, dtype=float)
        u = np.asarray(u, dtype=float)
        if u.shape != (self.model.n_inputs,):
            raise ValueError(f"u must have shape ({self.model.n_inputs},), got {u.shape}")
        nr = self.model.n_rigid
        mt = self.transformed_mass(xi)
        m00, m01 = mt[:nr, :nr], mt[:nr, nr:]
        w, chat00, chat01, khat00, khat01, bhat0 = self._hats(m01)
        m_e = m00 - w @ m01.T
        ft = self.l_tilde.T @ self.model.nonlinear_force(xi, xi_dot)
        g0, g1, g0d, g1d = self._split(xi, xi_dot)
        a0 = self.rigid_acceleration(xi, xi_dot, u)
        rhs = (m_e @ a0 + chat00 @ g0d + chat01 @ g1d + khat00 @ g0 + khat01 @ g1
               - (ft[:nr] - w @ ft[nr:]))
        return np.linalg.solve(bhat0, rhs)

    def _hub_schur(self, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(S, W) of M̄(ξ) in ξ: S = M̄rr − M̄rq M̄qq⁻¹ M̄qr, W = M̄rq M̄qq⁻¹."""
        nr = self.model.n_rigid
        m = self.model.mass_matrix(xi)
        w = np.linalg.solve(m[nr:, nr:], m[nr:, :nr]).T  # M̄qq symmetric
        return m[:nr, :nr] - w @ m[nr:, :nr], w

    def hub_acceleration(self, xi: np.ndarray, xi_dot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """ξ̈_r that the linear model of eq. 22 + 25 (at ξ = 0, in ξ) gives for U."""
        nr = self.model.n_rigid
        c, k, b = self.model.c_bar, self.model.k, self.model.b
        s0, w0 = self._hub_schur(np.zeros(self.model.n))
        rhs = b[:nr] @ u - (c[:nr] - w0 @ c[nr:]) @ xi_dot - (k[:nr] - w0 @ k[nr:]) @ xi
        return np.linalg.solve(s0, rhs)

    def voltage_collocated(self, xi: np.ndarray, xi_dot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """E_a that makes the *hub* (collocated) accelerations configuration independent (V).

        The remedy for the off-origin instability of eq. 23: the same
        inversion as eq. 21-23, but in ξ (L̃ = I) instead of η = L̃⁻¹ ξ.
        Eliminating ξ̈_q with the modal rows (B acts on the rigid rows only)
        gives, exactly,

        ``S(θ) ξ̈_r + (C̄r − W C̄q) ξ̇ + (Kr − W Kq) ξ = Br E_a + fr − W fq``

        with ``W = M̄rq M̄qq⁻¹``, ``S = M̄rr − W M̄qr``; E_a is chosen so that
        ξ̈_r equals :meth:`hub_acceleration` (the origin's linear model).  At
        ξ = 0 this is E_a = U, so the linearisation there — and the design
        of eq. 26 — is that of eq. 23.  Off the origin its zero dynamics (the
        arms under prescribed hub motion) are stable, whereas eq. 23's
        non-collocated output destabilises the articulated loop (θ2 ≠ 0); the
        argument: docs/cart_arm.md (controllers/feedback_linearization.py, "Why the collocated
        inversion is stable").
        """
        xi = np.asarray(xi, dtype=float)
        xi_dot = np.asarray(xi_dot, dtype=float)
        u = np.asarray(u, dtype=float)
        if u.shape != (self.model.n_inputs,):
            raise ValueError(f"u must have shape ({self.model.n_inputs},), got {u.shape}")
        nr = self.model.n_rigid
        c, k, b = self.model.c_bar, self.model.k, self.model.b
        s, w = self._hub_schur(xi)
        f = self.model.nonlinear_force(xi, xi_dot)
        a0 = self.hub_acceleration(xi, xi_dot, u)
        rhs = (s @ a0 + (c[:nr] - w @ c[nr:]) @ xi_dot + (k[:nr] - w @ k[nr:]) @ xi
               - (f[:nr] - w @ f[nr:]))
        return np.linalg.solve(b[:nr], rhs)

    def voltage_eq24(self, xi: np.ndarray, xi_dot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """E_a(t) in the arranged form of eq. 24 (only valid when M̃01 is constant).

        ``E_a = U + B̂0⁻¹ {−(f̃0 − M̃01 M̃11⁻¹ f̃1) + M̂_e M̂00⁻¹ [B̂0 U − Ĉ00 γ̇0
        − Ĉ01 γ̇1 − K̂00 γ0 − K̂01 γ1]}`` with ``M̂_e = M̃_e − M̂00``.

        Raises
        ------
        ValueError
            If the transformation left a state-dependent M̃01 (articulated).
        """
        if self.residual_terms:
            raise ValueError(f"eq. 24 needs a constant M̃01; terms {self.residual_terms} remain")
        nr = self.model.n_rigid
        mt = self.transformed_mass(xi)
        w = self.m01_0 @ np.linalg.inv(self.m11)
        m_hat_e = mt[:nr, :nr] - w @ mt[:nr, nr:].T - self.mhat00
        ft = self.l_tilde.T @ self.model.nonlinear_force(xi, xi_dot)
        g0, g1, g0d, g1d = self._split(xi, xi_dot)
        lin = (self.bhat0 @ u - self.chat00 @ g0d - self.chat01 @ g1d
               - self.khat00 @ g0 - self.khat01 @ g1)
        corr = -(ft[:nr] - w @ ft[nr:]) + m_hat_e @ np.linalg.solve(self.mhat00, lin)
        return np.asarray(u, dtype=float) + np.linalg.solve(self.bhat0, corr)

    def eq25_remainder(self, xi: np.ndarray, xi_dot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The nonlinear right-hand side of eq. 25 that the linear design drops.

        ``f_N + f̃1 − (M̃01(ξ) − M̃01(0))ᵀ γ̈0`` with
        ``f_N = L̃01ᵀ B0 (E_a − U)`` (N, the units of the modal equations).
        """
        nr = self.model.n_rigid
        e_a = self.voltage(xi, xi_dot, u)
        ft = self.l_tilde.T @ self.model.nonlinear_force(xi, xi_dot)
        m01 = self.transformed_mass(xi)[:nr, nr:]
        a0 = self.rigid_acceleration(xi, xi_dot, u)
        f_n = self.x01.T @ self.b0 @ (e_a - np.asarray(u, dtype=float))
        return f_n + ft[nr:] - (m01 - self.m01_0).T @ a0

    # ------------------------------------------------------- linear model
    def second_order_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M, C, K, B) of eq. 22 + 25 in η, the nonlinear remainder dropped."""
        nr, n = self.model.n_rigid, self.model.n
        ct, kt = self.c_tilde, self.k_tilde
        m = np.zeros((n, n))
        m[:nr, :nr] = self.mhat00
        m[nr:, :nr] = self.m01_0.T
        m[nr:, nr:] = self.m11
        c = np.vstack([np.hstack([self.chat00, self.chat01]), ct[nr:]])
        k = np.vstack([np.hstack([self.khat00, self.khat01]), kt[nr:]])
        b = np.vstack([self.bhat0, self.x01.T @ self.b0])
        return m, c, k, b

    def linear_state_space(self, *, coordinates: str = "xi") -> StateSpace:
        """First-order form of eq. 22 + 25 (remainder dropped).

        Parameters
        ----------
        coordinates : {"xi", "eta"}, keyword-only
            State (ξ, ξ̇) (the default; the gain of eq. 26 acts on it) or
            (η, η̇).  The output C picks the measured states: ξ (from the
            potentiometers and, through c_ε⁻¹, the strain gauges) and the
            rigid rates ξ̇_r (tachometers).
        """
        if coordinates not in ("xi", "eta"):
            raise ValueError(f"coordinates must be 'xi' or 'eta', got {coordinates!r}")
        n, nr = self.model.n, self.model.n_rigid
        m, c, k, b = self.second_order_matrices()
        mi = np.linalg.inv(m)
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -mi @ k
        a[n:, n:] = -mi @ c
        bb = np.zeros((2 * n, b.shape[1]))
        bb[n:] = mi @ b
        names = self.model.names
        cm = np.zeros((n + nr, 2 * n))
        cm[:n, :n] = np.eye(n)
        cm[n:, n:n + nr] = np.eye(nr)
        outs = tuple(names) + tuple(f"{s}_dot" for s in names[:nr])
        if coordinates == "xi":
            t = np.kron(np.eye(2), self.l_tilde)
            a = t @ a @ np.linalg.inv(t)
            bb = t @ bb
            states = tuple(names) + tuple(f"{s}_dot" for s in names)
        else:
            cm = cm @ np.kron(np.eye(2), self.l_tilde)
            states = tuple(f"eta_{s}" for s in names) + tuple(f"eta_{s}_dot" for s in names)
        return StateSpace(_frozen(a), _frozen(bb), _frozen(cm), states, outs)


def build_feedback_linearization(model: CartArmModel) -> FeedbackLinearization:
    """Assemble eq. 17-22 for ``model`` (constant matrices at ξ = 0)."""
    if not isinstance(model, CartArmModel):
        raise ValueError(f"model must be a CartArmModel, got {type(model).__name__}")
    l_tilde, residual = transformation(model)
    nr, n = model.n_rigid, model.n
    l_inv = np.linalg.inv(l_tilde)
    mt0 = l_tilde.T @ model.mass_matrix(np.zeros(n)) @ l_tilde
    ct = l_tilde.T @ model.c_bar @ l_tilde
    kt = l_tilde.T @ model.k @ l_tilde
    m11 = mt0[nr:, nr:]
    m01 = mt0[:nr, nr:]
    b0 = model.b[:nr]
    if np.any(np.abs(model.b[nr:]) > 0.0):
        raise ValueError("B must act on the rigid coordinates only")
    w = m01 @ np.linalg.inv(m11)
    x01 = l_tilde[:nr, nr:]
    return FeedbackLinearization(
        model=model,
        l_tilde=_frozen(l_tilde),
        l_inv=_frozen(l_inv),
        x01=_frozen(x01),
        residual_terms=residual,
        m11=_frozen(m11),
        c_tilde=_frozen(ct),
        k_tilde=_frozen(kt),
        b0=_frozen(b0),
        m01_0=_frozen(m01),
        mhat00=_frozen(mt0[:nr, :nr] - w @ m01.T),
        bhat0=_frozen(b0 - w @ x01.T @ b0),
        chat00=_frozen(ct[:nr, :nr] - w @ ct[:nr, nr:].T),
        chat01=_frozen(ct[:nr, nr:] - w @ ct[nr:, nr:]),
        khat00=_frozen(kt[:nr, :nr] - w @ kt[:nr, nr:].T),
        khat01=_frozen(kt[:nr, nr:] - w @ kt[nr:, nr:]),
    )
