"""vdc.subsystems.closed_chain (thesis Sec. 5.3-5.5): the cylinder force and the ground's force against hand
statics of a massless chain, and the load split's independence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vdc.planar import PlanarTransform
from vdc.subsystems.closed_chain import NetForces, chain_state, chain_transforms, distribute_forces

L1, L2, X0, PHI_Q = 0.62, 0.55, 0.45, -2.6  # arms (m), pin-to-pin length at zero stroke (m), Φ_q (rad)
ZERO = (0.0, 0.0, 0.0)


def _state(theta):
    return chain_state(theta, PHI_Q, L1, L2, X0, L1 * L1 + L2 * L2, L1 * L2, L1 * L1 - L2 * L2)


@pytest.mark.parametrize("theta", [0.4, 0.9, 1.5])
def test_cylinder_force_is_the_moment_about_the_pivot_over_its_lever(theta):
    """Massless links: the cylinder is a two-force member, so f_c e at the rod eye balances the moment of
    ^Tcc F about the pivot, f_c = M / (r_eye × e); the ground takes the whole load at {Bcc} (by hand, in
    {Bcc} axes: the pivot at the origin, the base pin at (−L1, 0), the eye at L2 (cos q, sin q))."""
    st = _state(theta)
    tr = chain_transforms(st, L1, PlanarTransform(1.0, 0.0, L2, 0.0), PlanarTransform(1.0, 0.0, 0.0, 0.0))
    q = st.q
    eye = (L2 * math.cos(q), L2 * math.sin(q))
    d = (eye[0] + L1, eye[1])
    e = (d[0] / math.hypot(*d), d[1] / math.hypot(*d))
    assert math.hypot(*d) == pytest.approx(st.c, rel=1e-14)  # the chain's own pin-to-pin length
    rng = np.random.default_rng(int(theta * 10))
    for _ in range(10):
        f = tuple(float(x) for x in rng.normal(0.0, [2000.0, 2000.0, 500.0]))  # in {Tcc} = {B11} axes
        cf = distribute_forces(tr, st.q2, f, NetForces(ZERO, ZERO, ZERO, ZERO))
        fw = (math.cos(q) * f[0] - math.sin(q) * f[1], math.sin(q) * f[0] + math.cos(q) * f[1])
        m = f[2] + eye[0] * fw[1] - eye[1] * fw[0]
        f_c = m / (eye[0] * e[1] - eye[1] * e[0])
        assert cf.f_c == pytest.approx(f_c, rel=1e-13)  # measured 2.5e-14
        assert cf.bcc == pytest.approx((fw[0], fw[1], m), rel=1e-14, abs=1e-11)  # measured 1.5e-15 of |F|


def test_the_split_changes_eta_only():
    """Statically determinate: any α1 + α2 = 1 gives the same forces (only η differs), thesis Sec. 5.4."""
    st = _state(0.8)
    tr = chain_transforms(st, L1, PlanarTransform(1.0, 0.0, L2, 0.0), PlanarTransform(0.9, 0.1, 0.3, 0.02))
    fs = NetForces((10.0, 500.0, 30.0), (5.0, 60.0, 12.0), (1.0, 25.0, 4.0), (0.5, 22.0, -3.0))
    f = (300.0, -1500.0, 250.0)
    a = distribute_forces(tr, st.q2, f, fs)
    b = distribute_forces(tr, st.q2, f, fs, alphas=(0.3, 0.7))
    assert b.f_c == pytest.approx(a.f_c, rel=1e-12) and b.bcc == pytest.approx(a.bcc, rel=1e-12)
    assert max(abs(x - y) for x, y in zip(a.eta, b.eta)) > 1.0
