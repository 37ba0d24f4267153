"""vdc.multirate: the two-rate split of the open chain equals the one-pass joint law."""

from __future__ import annotations

import numpy as np
import pytest

from vdc.multirate import Multirate, split_torques
from vdc.subsystems import open_chain as oc
from vdc.subsystems import rigid_body as rb


def test_split_equals_one_pass():
    rng = np.random.default_rng(3)
    n = 6
    rots = []
    for _ in range(n):
        a, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        rots.append(a * np.sign(np.linalg.det(a)))
    geo = oc.OpenChainGeometry(tuple(map(tuple, rng.uniform(-0.4, 0.4, (n, 3)))), tuple(r.tolist() for r in rots))
    u = geo.transforms(rng.uniform(-3, 3, n))
    qd, qd_r, qdd_r = rng.normal(size=(3, n))
    thetas = np.array([rb.theta_from_inertia(rng.uniform(1, 9), rng.uniform(-0.2, 0.2, 3), (0.3, 0.4, 0.5, 0, 0, 0))
                       for _ in range(n)])
    gains = np.array([np.diag(rng.uniform(10, 300, 6)) for _ in range(n)])
    g0 = np.array([0.0, 0.0, 9.81])
    zero_j = np.zeros((n, 4))
    tip = rng.normal(size=6) * 10.0
    tau, *_ = oc.chain_required_torques(u, qd, qd_r, qdd_r, g0, thetas, gains, zero_j, np.zeros(n), tip)
    tau_ff, *_ = oc.chain_required_torques(u, qd, qd_r, qdd_r, g0, thetas, 0.0 * gains, zero_j, np.zeros(n), tip)
    z6 = np.zeros(6)
    v, _ = oc.forward_velocities(u, qd, np.zeros(n), qd, z6, z6)
    v_r, _ = oc.forward_velocities(u, qd_r, qdd_r, qd, z6, z6)
    nets_fb = np.einsum("kij,kj->ki", gains, v_r - v)
    err = np.abs(split_torques(u, tau_ff, nets_fb, np.zeros(6)) - tau).max() / np.abs(tau).max()
    assert err < 1e-13, err  # measured ~1e-16


def test_schedule_and_bad_periods():
    m = Multirate(0.0025, 0.01)
    assert m.ratio == 4 and [m.is_slow(k) for k in range(6)] == [True, False, False, False, True, False]
    with pytest.raises(ValueError, match="whole multiple"):
        Multirate(0.003, 0.01)
    with pytest.raises(ValueError, match="fast_period_s must be a finite number > 0"):
        Multirate(0.0, 0.01)
