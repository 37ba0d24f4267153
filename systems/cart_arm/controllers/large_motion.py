"""What seed 004's models leave out of a large maneuver: the q-dependent kinetic terms and the axial loads.

:class:`LargeMotionTerms` (one arm, derived by hand) and :class:`ExactKinetic` (both
variants, by quadrature of the kinetic energy with its Lagrange force in closed form),
added to the model's M̄(ξ) and f(ξ, ξ̇) by :func:`systems.cart_arm.controllers.shaping.shaped_reference`
when it inverts the model along a reference.
"""

from __future__ import annotations

import math

import numpy as np

from systems.cart_arm.controllers.model import CartArmModel


class LargeMotionTerms:
    """What seed 004's one-arm model (eq. 4-6) leaves out and a 60° maneuver at ~1 rad/s needs.

    Its M̄(ξ) keeps only the angle-dependent entries, so the kinetic energy's terms linear and
    quadratic in q are missing: with v = ẏ e_y + θ̇ × (x e_1 + w e_2) + ẇ e_2,

        T ⊃ −ẏ θ̇ sin θ1 hᵀq + ½ θ̇² qᵀ m q        (h = ∫ρΨ, m = ∫ρΨΨᵀ, eq. A4-A8)

    whose ∂T/∂q cancels the −ẏ θ̇ sin θ1 h that d/dt(M̄_qy ẏ) of the model alone leaves (a
    spurious modal force of ~1 m/s² times h at the maneuver's peak).  The axial load of the
    rotating, axially accelerated arm adds the geometric stiffness

        K_g = θ̇1² ∫ ½ρ(L² − x²) Ψ'Ψ'ᵀ dx − (ÿ sin θ1) ∫ ρ(L − x) Ψ'Ψ'ᵀ dx

    (centrifugal tension, and the compression of a root accelerating along the arm).  The
    articulated model's counterparts (the forearm on a moving, rotating elbow) are
    :class:`ExactKinetic`'s.
    """

    def __init__(self, model: CartArmModel) -> None:
        arm = model.arms[0]
        x, wq = np.polynomial.legendre.leggauss(24)
        length = arm.length_m
        x = 0.5 * length * (x + 1.0)
        wq = 0.5 * length * wq
        d1 = arm.shapes(x, derivative=1).T  # (n_modes, len(x))
        rho = arm.mass_per_length_kg_m
        self.k_centrifugal = (d1 * (wq * 0.5 * rho * (length**2 - x**2))) @ d1.T
        self.k_axial = (d1 * (wq * rho * (length - x))) @ d1.T
        self.h = np.asarray(arm.h_kg, dtype=float)
        self.m = np.asarray(arm.m_kg, dtype=float)
        self.flex = model.flex_slice(0)
        self.n = model.n

    def __call__(self, xi: np.ndarray, xd: np.ndarray, acc_y: float) -> tuple[np.ndarray, np.ndarray]:
        """(ΔM (n, n), Δf (n)) at (ξ, ξ̇) with the cart acceleration ``acc_y`` (m/s²), one arm."""
        s = self.flex
        q, qd = xi[s], xd[s]
        th, yd, thd = xi[1], xd[0], xd[1]
        sn, cs = math.sin(th), math.cos(th)
        hq, hqd = float(self.h @ q), float(self.h @ qd)
        mq = self.m @ q
        dm = np.zeros((self.n, self.n))
        dm[0, 1] = dm[1, 0] = -sn * hq
        dm[1, 1] = float(q @ mq)
        df = np.zeros(self.n)
        df[0] = thd * thd * cs * hq + thd * sn * hqd
        df[1] = yd * sn * hqd - 2.0 * thd * float(qd @ mq)
        k_g = thd * thd * self.k_centrifugal - acc_y * sn * self.k_axial
        df[s] = -yd * thd * sn * self.h + thd * thd * mq - k_g @ q
        return dm, df


class ExactKinetic:
    """The q-dependent part of the kinetic energy that eq. 12's M̄(ξ) leaves out, by quadrature.

    Each arm's points in the world (seed 004 Fig. 1, the model's coordinates: θ2 from arm 1's
    rigid axis)::

        r1(x) = y e_y + x e1 + w1(x) n1,            e1 = (cos θ1, sin θ1)
        r2(s) = r1(L) + s e2 + w2(s) n2,            e2 at β = θ1 + θ2

    with w = Ψᵀq, so ṙ = J(ξ) ξ̇ and M(ξ) = Σ ρ w_k J_kᵀJ_k (Gauss-Legendre) plus the elbow
    mass.  :meth:`__call__` returns ΔM = M(ξ) − M(ξ with q = 0) and its Lagrange force
    Δf = ½ ξ̇ᵀ ∂ΔM/∂ξ ξ̇ − (∂ΔM/∂ξ · ξ̇) ξ̇: the whole of M's, −Σ ρ w_k J_kᵀ a_k with a_k the
    points' velocity-product accelerations (r̈ at ξ̈ = 0, in closed form)

        a1(x) = −(x θ̇1² + 2 ẇ1 θ̇1) e1 − w1 θ̇1² n1,
        a2(s) = a1(L) − (s β̇² + 2 ẇ2 β̇) e2 − w2 β̇² n2,

    less that of M(ξ, q = 0) (eq. 12's arm terms; central differences in the angles, the only
    coordinates it depends on).  For one arm this is :class:`LargeMotionTerms`' kinetic part,
    derived independently (a test), and the closed form equals central differences of the
    quadrature (a test; ~10× faster, what makes an articulated reference take seconds).

    ``geometric_stiffness`` adds each arm's axial-load stiffness as :class:`LargeMotionTerms`
    does for one arm, K_g = Ω² K_c − a_ax K_a, with Ω the arm's absolute rate (θ̇1; β̇) and a_ax
    its root's acceleration along the arm (ÿ sin θ1; ÿ sin β + L θ̈1 sin θ2 − L θ̇1² cos θ2, the
    rigid elbow's), and on arm 1 the forearm's pull at its tip, a tension
    N = −m2 a_c2·e1 − m_e a_e·e1 uniform along the arm (K_g += N ∫Ψ'Ψ'ᵀ), with the rigid
    forearm's centre accelerating at a_c2·e1 = ÿ sin θ1 − L θ̇1² − (L2/2)(β̈ sin θ2 + β̇² cos θ2):
    ~0.7 N at 1 rad/s, three times the arm's own centrifugal tension at the root.
    """

    def __init__(self, model: CartArmModel, elbow_mass_kg: float = 0.0, points: int = 16,
                 geometric_stiffness: bool = True) -> None:
        x, w = np.polynomial.legendre.leggauss(points)
        self.model = model
        self.n = model.n
        self.arms = []
        self.k_centrifugal, self.k_axial, self.k_uniform = [], [], []
        for i, arm in enumerate(model.arms):
            length = arm.length_m
            xs = 0.5 * length * (x + 1.0)
            wq = 0.5 * length * w
            rho = arm.mass_per_length_kg_m
            self.arms.append((xs, wq * rho, arm.shapes(xs).T, np.asarray(arm.tip, dtype=float),
                              model.flex_slice(i), length))
            d1 = arm.shapes(xs, derivative=1).T
            self.k_centrifugal.append((d1 * (wq * 0.5 * rho * (length**2 - xs**2))) @ d1.T)
            self.k_axial.append((d1 * (wq * rho * (length - xs))) @ d1.T)
            self.k_uniform.append((d1 * wq) @ d1.T)
        self.elbow_mass_kg = float(elbow_mass_kg)
        self.geometric_stiffness = bool(geometric_stiffness)

    def _points(self, xi: np.ndarray, xd: np.ndarray | None = None):
        """(J (P, 2, n), weights (P,), velocity-product accelerations (P, 2) or None) of every mass point."""
        n = self.n
        th1 = xi[1]
        e1 = np.array([math.cos(th1), math.sin(th1)])
        n1 = np.array([-e1[1], e1[0]])
        xs, wr, psi, tip, s1, length = self.arms[0]
        q1 = xi[s1]
        w1 = psi.T @ q1  # (points,)
        jac = np.zeros((len(xs), 2, n))
        jac[:, :, 0] = (0.0, 1.0)
        jac[:, :, 1] = xs[:, None] * n1 - w1[:, None] * e1
        jac[:, :, s1] = psi.T[:, None, :] * n1[None, :, None]
        js, ws = [jac], [wr]
        # The elbow: r1(L).
        w1l = float(tip @ q1)
        je = np.zeros((2, n))
        je[:, 0] = (0.0, 1.0)
        je[:, 1] = length * n1 - w1l * e1
        je[:, s1] = np.outer(n1, tip)
        if self.elbow_mass_kg:
            js.append(je[None])
            ws.append(np.array([self.elbow_mass_kg]))
        accs = None
        if xd is not None:
            t1 = xd[1]
            wd1 = psi.T @ xd[s1]
            a1 = -(xs * t1 * t1 + 2.0 * wd1 * t1)[:, None] * e1 - (w1 * t1 * t1)[:, None] * n1
            a1l = -(length * t1 * t1 + 2.0 * float(tip @ xd[s1]) * t1) * e1 - w1l * t1 * t1 * n1
            accs = [a1] + ([a1l[None]] if self.elbow_mass_kg else [])
        if len(self.arms) > 1:
            a2 = th1 + xi[2]
            e2 = np.array([math.cos(a2), math.sin(a2)])
            n2 = np.array([-e2[1], e2[0]])
            xs2, wr2, psi2, _, s2, _ = self.arms[1]
            w2 = psi2.T @ xi[s2]
            j2 = np.repeat(je[None], len(xs2), axis=0)
            rot = xs2[:, None] * n2 - w2[:, None] * e2
            j2[:, :, 1] += rot
            j2[:, :, 2] += rot
            j2[:, :, s2] += psi2.T[:, None, :] * n2[None, :, None]
            js.append(j2)
            ws.append(wr2)
            if xd is not None:
                b = xd[1] + xd[2]
                wd2 = psi2.T @ xd[s2]
                accs.append(a1l[None] - (xs2 * b * b + 2.0 * wd2 * b)[:, None] * e2 - (w2 * b * b)[:, None] * n2)
        return (np.concatenate(js), np.concatenate(ws), None if accs is None else np.concatenate(accs))

    def mass(self, xi: np.ndarray) -> np.ndarray:
        """M(ξ) of the arms (and the elbow mass) (SI)."""
        jac, w, _ = self._points(xi)
        flat = jac.reshape(-1, self.n)
        return (flat * np.repeat(w, 2)[:, None]).T @ flat

    def delta_mass(self, xi: np.ndarray) -> np.ndarray:
        rigid = xi.copy()
        rigid[self.model.n_rigid:] = 0.0
        return self.mass(xi) - self.mass(rigid)

    def __call__(self, xi: np.ndarray, xd: np.ndarray, acc=0.0) -> tuple[np.ndarray, np.ndarray]:
        """(ΔM (n, n), Δf (n)) at (ξ, ξ̇); ``acc``: the rigid accelerations (y m/s², θ rad/s²; a float: ÿ alone)."""
        xi = np.asarray(xi, dtype=float)
        xd = np.asarray(xd, dtype=float)
        jac, w, a = self._points(xi, xd)
        force = -np.einsum("p,pij,pi->j", w, jac, a)
        rigid = xi.copy()
        rigid[self.model.n_rigid:] = 0.0
        m0 = self.mass(rigid)
        dm = self.mass(xi) - m0
        h = 1e-6
        mdot = np.zeros((self.n, self.n))
        for k in range(1, self.model.n_rigid):  # M(q = 0) depends on the angles only
            e = np.zeros(self.n)
            e[k] = h
            d = (self.mass(rigid + e) - self.mass(rigid - e)) / (2.0 * h)
            force[k] -= 0.5 * float(xd @ d @ xd)
            mdot += d * xd[k]
        force += mdot @ xd
        if self.geometric_stiffness:
            acc = np.atleast_1d(np.asarray(acc, dtype=float))
            ydd = float(acc[0])
            th1 = xi[1]
            s1 = self.model.flex_slice(0)
            kg = xd[1] ** 2 * self.k_centrifugal[0] - ydd * math.sin(th1) * self.k_axial[0]
            force[s1] -= kg @ xi[s1]
            if len(self.arms) > 1:
                s2 = self.model.flex_slice(1)
                th2, beta = xi[2], xi[1] + xi[2]
                t1dd = float(acc[1]) if acc.size > 1 else 0.0
                length = self.arms[0][5]
                a_ax = ydd * math.sin(beta) + length * t1dd * math.sin(th2) - length * xd[1] ** 2 * math.cos(th2)
                bd = xd[1] + xd[2]
                bdd = t1dd + (float(acc[2]) if acc.size > 2 else 0.0)
                kg2 = bd**2 * self.k_centrifugal[1] - a_ax * self.k_axial[1]
                force[s2] -= kg2 @ xi[s2]
                # The forearm's pull on arm 1's tip (rigid forearm, its centre at L2/2; the elbow mass).
                length2 = self.arms[1][5]
                m2 = float(np.sum(self.arms[1][1]))
                a_e = ydd * math.sin(th1) - length * xd[1] ** 2
                a_c2 = a_e - 0.5 * length2 * (bdd * math.sin(th2) + bd**2 * math.cos(th2))
                tension = -m2 * a_c2 - self.elbow_mass_kg * a_e
                force[s1] -= tension * (self.k_uniform[0] @ xi[s1])
        return dm, force
