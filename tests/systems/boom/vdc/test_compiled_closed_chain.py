"""The numba closed chain (:mod:`systems.boom.controllers.vdc.compiled._closed_chain`) against the Python objects, side by side.

Same arithmetic in the same order, so every output is required to be
bit-identical (compared as int64 bit patterns, which also separates +0.0
from -0.0), over random samples of realistic size: θ over the kinematic
range (and the controller's 20° clamp margin beyond it), θ̇, θ̈, q̇_r, q̈_r
and the root loads f_B, m_B of the size seen in ``measurement2``
(|θ̇| < 0.13 rad/s, |f_B| < 5.2 kN, |m_B| < 17 kN m; the samples go to
several times that).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from hydraulics.params import HydraulicsParams  # noqa: E402
from systems.boom.params.geometry import ClosedChainGeometry  # noqa: E402
from systems.boom.params.rigid import ClosedChainBodies  # noqa: E402
from systems.boom.controllers.vdc.closed_chain import ClosedChainModel, chain_vpfs  # noqa: E402
from systems.boom.controllers.vdc.compiled import _closed_chain as cc  # noqa: E402
from systems.boom.controllers.vdc.compiled.closed_chain import CHAIN_OUT, P_LEN, pack_chain  # noqa: E402
from systems.boom.controllers.vdc.controller import THETA_MARGIN_RAD  # noqa: E402
from systems.boom.controllers.vdc.gains import get_gains  # noqa: E402
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics  # noqa: E402
from vdc.planar import transform_force  # noqa: E402

N_SAMPLES = 2500

# A K_A set that is not zero (both gain sets have K_A = 0, Table 6.4), so that the K term is exercised too.
_K_TEST = {"k_b1": (10.0, 20.0, 3.0), "k_b11": (100.0, 200.0, 30.0),
           "k_b21": (50.0, 75.0, 5.0), "k_b22": (1.0e3, 2.0e3, 40.0)}


def _build(gain_set):
    """kin, chain as :class:`systems.boom.controllers.vdc.controller.VDCController.__init__` builds them."""
    geometry = ClosedChainGeometry()
    bodies = ClosedChainBodies()
    hydraulics_params = HydraulicsParams()
    kin = ClosedChainKinematics(geometry, hydraulics_params.cylinder)
    if isinstance(gain_set, dict):
        k = gain_set
    else:
        g = get_gains(gain_set)
        k = {"k_b1": g.k_b1, "k_b11": g.k_b11, "k_b21": g.k_b21, "k_b22": g.k_b22}
    chain = ClosedChainModel(kin, bodies, **k)
    return kin, chain


def _python_step(kin, chain, th, thd, thdd, qd_r, qdd_r, f_b, m_b, f_b_est, m_b_est, compute_vpf):
    """The closed-chain lines of :meth:`VDCController.step`, verbatim; values in CHAIN_OUT order."""
    st = kin.state(th)
    tcc_b3 = kin.tcc_b3
    f_tcc_r = transform_force(tcc_b3, (0.0, f_b, m_b))
    tr = kin.transforms(st)
    ang = kin.frame_angles(st)
    cf_r, _, v_r, v = chain.required(st, thd, qd_r, qdd_r, f_tcc_r, transforms=tr, angles=ang)
    f_cr = cf_r.f_c
    if compute_vpf:
        f_tcc = transform_force(tcc_b3, (0.0, f_b_est, m_b_est))
        cf, _ = chain.actual(st, thd, thdd, f_tcc, transforms=tr, angles=ang)
        vp = chain_vpfs(v_r, v, cf_r, cf)
        f_c_model = cf.f_c
    else:
        vp = (0.0,) * 9
        f_c_model = 0.0
    eta = cf_r.eta
    return (f_cr, cf_r.alpha1, cf_r.alpha2, eta[0], eta[1], eta[2], f_tcc_r[0], f_tcc_r[1], f_tcc_r[2],
            f_c_model) + tuple(vp)


def _samples(kin, n, seed):
    """n rows (th, thd, thdd, qd_r, qdd_r, f_b, m_b, f_b_est, m_b_est)."""
    rng = np.random.default_rng(seed)
    lo, hi = kin.theta_min, kin.theta_max
    th = rng.uniform(lo, hi, n)
    # a tenth in the controller's clamp margin beyond the stroke, and the two ends exactly
    k = n // 10
    th[:k] = rng.uniform(lo - THETA_MARGIN_RAD, hi + THETA_MARGIN_RAD, k)
    th[k], th[k + 1] = lo, hi
    cols = [th,
            rng.normal(0.0, 0.15, n),  # θ̇ (rad/s)
            rng.normal(0.0, 3.0, n),  # θ̈ estimate (rad/s², a derivative of a derivative: noisy)
            rng.normal(0.0, 0.15, n),  # q̇_r
            rng.normal(0.0, 2.0, n),  # q̈_r
            rng.uniform(-6.0e3, 6.0e3, n),  # f_B (N)
            rng.uniform(-2.0e4, 2.0e4, n),  # m_B (N m)
            rng.uniform(-6.0e3, 6.0e3, n),  # f̂_B
            rng.uniform(-2.0e4, 2.0e4, n)]  # m̂_B
    a = np.column_stack(cols)
    # special rows: at rest, zero loads (load distribution's β = 0 branch), loads of one sign only
    a[k + 2, 1:] = 0.0
    a[k + 3, 5:] = 0.0
    a[k + 4, 6] = 0.0
    a[k + 4, 8] = 0.0
    a[k + 5, 5] = 0.0
    a[k + 5, 7] = 0.0
    a[k + 6, 1] = a[k + 6, 3]  # θ̇ = θ̇_r: zero velocity errors
    return a


def _bits(x):
    return np.asarray(x, dtype=np.float64).view(np.int64)


@pytest.fixture(scope="module", params=["thesis", "tuned", "k_test"])
def setup(request):
    kin, chain = _build(_K_TEST if request.param == "k_test" else request.param)
    return request.param, kin, chain, pack_chain(kin, chain)


def test_pack_layout(setup):
    _, kin, chain, p = setup
    assert p.shape == (P_LEN,) and p.dtype == np.float64
    assert len(CHAIN_OUT) == cc.N_OUT == 19
    assert CHAIN_OUT[cc.O_F_CR] == "f_cr" and CHAIN_OUT[cc.O_F_C_MODEL] == "f_c_model"
    assert CHAIN_OUT[cc.O_VPF] == "vpf_bcc" and CHAIN_OUT[cc.O_ETA] == "eta_x" and CHAIN_OUT[cc.O_F_TCC] == "f_tcc_x"


def test_stateless_chain(setup):
    """The chain has no time state: its slots are parameters only, the kinematics is frozen."""
    _, kin, chain, _ = setup
    assert set(ClosedChainModel.__slots__) == {"kin", "bodies", "theta_b1", "theta_b11", "theta_b21",
                                                "theta_b22", "k_b1", "k_b11", "k_b21", "k_b22", "_k_any"}
    before = pack_chain(kin, chain).copy()
    _python_step(kin, chain, 0.6, 0.1, 0.5, 0.1, 0.2, 1e3, 5e3, 1e3, 5e3, True)
    assert _bits(pack_chain(kin, chain)).tolist() == _bits(before).tolist()


def test_kin_state_bit_identical(setup):
    _, kin, _, p = setup
    ths = _samples(kin, N_SAMPLES, 1)[:, 0]
    for th in ths:
        st = kin.state(float(th))
        full = cc.chain_state(p, float(th))
        assert _bits(full).tolist() == _bits(tuple(st)).tolist(), th
        x, kx, d2x = cc.kin_state(p, float(th))
        assert _bits((x, kx, d2x)).tolist() == _bits((st.x, st.dx_dq, st.d2x_dq2)).tolist()


def test_kin_state_singular_raises(setup):
    _, kin, _, p = setup
    with pytest.raises(ValueError):
        cc.kin_state(p, -kin.phi_q + 0.01)  # q > 0
    with pytest.raises(ValueError):
        cc.kin_state(p, -kin.phi_q - math.pi - 0.01)  # q < -π


@pytest.mark.parametrize("compute_vpf", [True, False])
def test_chain_step_bit_identical(setup, compute_vpf):
    name, kin, chain, p = setup
    rows = _samples(kin, N_SAMPLES, 2 if compute_vpf else 3)
    out = np.full(len(CHAIN_OUT) + 3, np.nan)
    n_bad = {}
    for row in rows:
        args = tuple(float(v) for v in row)
        th, thd, thdd, qd_r, qdd_r, f_b, m_b, f_b_est, m_b_est = args
        ref = _python_step(kin, chain, *args, compute_vpf)
        out[:] = np.nan
        cc.chain_step(p, th, thd, thdd, qd_r, qdd_r, f_b, m_b, f_b_est, m_b_est, compute_vpf, out)
        got = out[:len(CHAIN_OUT)]
        assert np.all(np.isnan(out[len(CHAIN_OUT):])), "wrote past CHAIN_OUT"
        diff = _bits(got) != _bits(ref)
        for j in np.flatnonzero(diff):
            n_bad[CHAIN_OUT[j]] = n_bad.get(CHAIN_OUT[j], 0) + 1
        assert np.all(np.isfinite(got))
    assert not n_bad, f"{name}, compute_vpf={compute_vpf}: not bit-identical: {n_bad}"


def test_chain_step_alpha_sum_and_vpf_identities(setup):
    """Sanity of the kernel on its own: α1 + α2 = 1, f_cr the same for any split, p_Tcc = p_T1 + p_T2."""
    _, kin, _, p = setup
    out = np.empty(len(CHAIN_OUT))
    ix = {n: i for i, n in enumerate(CHAIN_OUT)}
    for row in _samples(kin, 200, 4):
        cc.chain_step(p, *(float(v) for v in row), True, out)
        assert abs(out[ix["alpha1"]] + out[ix["alpha2"]] - 1.0) < 1e-12
        scale = 1.0 + abs(out[ix["vpf_t1"]]) + abs(out[ix["vpf_t2"]])
        assert abs(out[ix["vpf_tcc"]] - out[ix["vpf_t1"]] - out[ix["vpf_t2"]]) < 1e-9 * scale
