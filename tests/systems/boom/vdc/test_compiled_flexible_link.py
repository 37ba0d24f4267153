"""systems.boom.controllers.vdc.compiled: the numba flexible-link kernel against FlexibleLinkController, bit for bit.

The Python controller and ``flex_step`` run side by side on the same
realistic inputs (θ_d a smooth 0.4 → 0.9 rad path plus a 1 Hz sine, θ a
lagged noisy copy quantised to the encoder step, a decaying tip oscillation
plus noise from the "observer", observer θ/θ̇); every one of the 30 outputs
must be ``==`` at every sample, and after the run the kernel's state vector
must equal ``pack_flex`` of the Python object.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hydraulics.params import HydraulicsParams
from systems.boom.params import BoomParams, ClosedChainGeometry
from systems.boom.controllers.vdc.controller import THETA_MARGIN_RAD
from systems.boom.controllers.vdc.flexible_link import FlexibleLinkController, FlexibleLinkOutput
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, get_conditioning, get_gains, get_options
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics

numba = pytest.importorskip("numba")

from systems.boom.controllers.vdc.compiled import _flexible_link as K  # noqa: E402
from systems.boom.controllers.vdc.compiled import flexible_link as P  # noqa: E402
from systems.boom.controllers.vdc.compiled._flexible_link import flex_desired_tip, flex_step  # noqa: E402
from systems.boom.controllers.vdc.compiled.flexible_link import FLEX_OUT, pack_flex  # noqa: E402

BOOM = BoomParams()
GEOM = ClosedChainGeometry()
KIN = ClosedChainKinematics(GEOM, HydraulicsParams().cylinder)
TH_RANGE = (KIN.theta_min - THETA_MARGIN_RAD, KIN.theta_max + THETA_MARGIN_RAD)  # as VDCController
DT = 0.002
N_SAMPLES = 3000
ENCODER_STEP = 1.57e-4

CONDITIONINGS = {
    "thesis": get_conditioning("thesis"),
    "regularised": get_conditioning("regularised"),
    # the branches the two named sets leave out
    "deriv_accel": SignalConditioning(tip_accel="derivative", root_filter_hz=6.0),
    "mixed": SignalConditioning(tip_rates="observer", desired_tip_rates="derivative", tip_accel="backward",
                                section_rates="derivative", root_filter_hz=10.0, root_filter_zeta=0.5),
}


def _flex(gains="thesis", cond="thesis", opts="default") -> FlexibleLinkController:
    return FlexibleLinkController(BOOM, GEOM, get_gains(gains), sample_time_s=DT, conditioning=CONDITIONINGS[cond],
                                  options=get_options(opts), theta_range_rad=TH_RANGE)


def _path(t):
    """θ_d, θ̇_d, θ̈_d: quintic 0.4 → 0.9 rad over [0.5, 4.5] s plus a 1 Hz sine of 0.03 rad."""
    t0, T, a, b = 0.5, 4.0, 0.4, 0.5
    u = np.clip((t - t0) / T, 0.0, 1.0)
    inside = ((t > t0) & (t < t0 + T)).astype(float)
    q = 10 * u**3 - 15 * u**4 + 6 * u**5
    dq = (30 * u**2 - 60 * u**3 + 30 * u**4) / T * inside
    ddq = (60 * u - 180 * u**2 + 120 * u**3) / T**2 * inside
    w = 2 * math.pi
    return (a + b * q + 0.03 * np.sin(w * t), b * dq + 0.03 * w * np.cos(w * t),
            b * ddq - 0.03 * w * w * np.sin(w * t))


def _inputs(n=N_SAMPLES, seed=0):
    rng = np.random.default_rng(seed)
    t = DT * np.arange(n)
    th_d, thd_d, thdd_d = _path(t)
    th_true, thd_true, _ = _path(t - 0.03)  # the boom lags the path
    th = np.round((th_true + 2e-4 * rng.standard_normal(n)) / ENCODER_STEP) * ENCODER_STEP
    thd = thd_true + 5e-3 * rng.standard_normal(n)
    wf = 2 * math.pi * 2.2
    env = np.exp(-t / 1.5)
    osc, dosc = env * np.sin(wf * t), env * (wf * np.cos(wf * t) - np.sin(wf * t) / 1.5)
    y_t = -0.19 * np.cos(th_true) + 0.03 * osc + 2e-4 * rng.standard_normal(n)
    phi_t = -0.06 * np.cos(th_true) + 0.01 * osc + 1e-4 * rng.standard_normal(n)
    y_t_dot = 0.19 * np.sin(th_true) * thd_true + 0.03 * dosc + 5e-3 * rng.standard_normal(n)
    phi_t_dot = 0.06 * np.sin(th_true) * thd_true + 0.01 * dosc + 2e-3 * rng.standard_normal(n)
    th_obs = th_true + 5e-5 * rng.standard_normal(n)
    thd_obs = thd_true + 1e-3 * rng.standard_normal(n)
    wd = 2 * math.pi * 1.7
    tip_dyn = np.stack([0.01 * np.sin(wd * t), 0.01 * wd * np.cos(wd * t), -0.01 * wd**2 * np.sin(wd * t),
                        0.003 * np.sin(wd * t), 0.003 * wd * np.cos(wd * t), -0.003 * wd**2 * np.sin(wd * t)], 1)
    return dict(th_d=th_d, thd_d=thd_d, thdd_d=thdd_d, th=th, thd=thd, y_t=y_t, phi_t=phi_t, y_t_dot=y_t_dot,
                phi_t_dot=phi_t_dot, th_obs=th_obs, thd_obs=thd_obs, tip_dyn=tip_dyn)


INPUTS = _inputs()


def _py_step(flex, x, k, use_dyn, use_tip):
    args = (x["th_d"][k], x["thd_d"][k], x["th"][k], x["thd"][k], x["y_t"][k], x["phi_t"][k], x["y_t_dot"][k],
            x["phi_t_dot"][k], x["thdd_d"][k])
    dyn = tuple(float(v) for v in x["tip_dyn"][k]) if use_dyn else None
    if use_tip:
        return flex.step(*args, x["th_obs"][k], x["thd_obs"][k], dyn)
    return flex.step(*args, tip_dyn=dyn)


def _k_step(p, s, x, k, use_dyn, use_tip, out):
    th, thd = x["th"][k], x["thd"][k]
    d = x["tip_dyn"][k]
    flex_step(p, s, x["th_d"][k], x["thd_d"][k], th, thd, x["y_t"][k], x["phi_t"][k], x["y_t_dot"][k],
              x["phi_t_dot"][k], x["thdd_d"][k], x["th_obs"][k] if use_tip else th,
              x["thd_obs"][k] if use_tip else thd, use_dyn, d[0], d[1], d[2], d[3], d[4], d[5], out)


def _compare(flex, x, *, use_dyn, use_tip, start=0, stop=N_SAMPLES, p=None, s=None, on_step=None):
    """Run both from the object's current state over samples [start, stop); assert == everywhere."""
    if p is None:
        p, s = pack_flex(flex)
    out = np.full(32, np.nan)
    py = np.empty((stop - start, 30))
    ke = np.empty((stop - start, 30))
    for r, k in enumerate(range(start, stop)):
        if on_step is not None:
            on_step(k, flex, p)
        py[r] = _py_step(flex, x, k, use_dyn, use_tip)
        _k_step(p, s, x, k, use_dyn, use_tip, out)
        ke[r] = out[:30]
    assert np.isnan(out[30:]).all()  # writes out[0:30] only
    assert np.isfinite(py).all()
    bad = np.argwhere(py != ke)
    if bad.size:
        r, c = bad[0]
        raise AssertionError(f"{bad.shape[0]} differences; first at sample {start + r}, {FLEX_OUT[c]}: "
                             f"python {py[r, c]!r} kernel {ke[r, c]!r}")
    p2, s2 = pack_flex(flex)
    np.testing.assert_array_equal(s, s2)  # the whole state, bit for bit
    np.testing.assert_array_equal(p, p2)
    return py


def test_layout_constants_agree():
    names = [n for n in dir(K) if n.isupper() and isinstance(getattr(K, n), int)]
    assert len(names) > 50
    for n in names:
        if hasattr(P, n):
            assert getattr(P, n) == getattr(K, n), n
    assert K.DERIV == P.DERIV_SLOTS
    for n in ("P_HDR", "P_OFF_DM", "S_REC", "S_LP_M", "S_REC_PRIMED", "TAB_HDR", "ACC_BACKWARD", "N_OUT"):
        assert getattr(P, n) == getattr(K, n)


def test_flex_out_names():
    assert FLEX_OUT == FlexibleLinkOutput._fields
    assert len(FLEX_OUT) == 30


def test_pack_sizes():
    flex = _flex()
    p, s = pack_flex(flex)
    assert p.dtype == s.dtype == np.float64 and p.ndim == s.ndim == 1
    m = len(flex.table.y)
    assert p.size == P.P_HDR + P.TAB_HDR + 4 * m
    assert s.size == P.flex_state_size(flex.recursion.n) == P.S_REC + 22 * (flex.recursion.n + 1) + 7


@pytest.mark.parametrize("use_tip", [False, True], ids=["tipNone", "tipObs"])
@pytest.mark.parametrize("use_dyn", [False, True], ids=["dynNone", "dyn"])
@pytest.mark.parametrize("opts", ["default", "literal"])
@pytest.mark.parametrize("cond", list(CONDITIONINGS))
@pytest.mark.parametrize("gains", ["thesis", "tuned"])
def test_step_bit_identical(gains, cond, opts, use_dyn, use_tip):
    flex = _flex(gains, cond, opts)
    _compare(flex, INPUTS, use_dyn=use_dyn, use_tip=use_tip)


@pytest.mark.parametrize("cond", ["thesis", "regularised", "deriv_accel"])
def test_pack_mid_run(cond):
    """Pack after 1000 Python-only samples, then run both on."""
    flex = _flex("tuned", cond, "default")
    for k in range(1000):
        _py_step(flex, INPUTS, k, True, True)
    _compare(flex, INPUTS, use_dyn=True, use_tip=True, start=1000, stop=N_SAMPLES)


@pytest.mark.parametrize("cond", ["thesis", "regularised"])
def test_pack_after_reset(cond):
    """reset(θ, y_t, φ_t) mid-run (as VDCController.reset), and a plain reset()."""
    flex = _flex("thesis", cond, "default")
    for k in range(500):
        _py_step(flex, INPUTS, k, False, False)
    flex.reset(INPUTS["th"][500], INPUTS["y_t"][500], INPUTS["phi_t"][500])
    _compare(flex, INPUTS, use_dyn=False, use_tip=False, start=500, stop=2000)
    flex.reset()
    _compare(flex, INPUTS, use_dyn=False, use_tip=True, start=2000, stop=N_SAMPLES)


@pytest.mark.parametrize("cond", ["thesis", "regularised"])
def test_table_dm_and_tip_mass_changes(cond):
    """enable_load_adaptation, a changed m_tip at pack time, and m_tip/I_tip changing mid-run (p[P_M_TIP])."""
    flex = _flex("tuned", cond, "default")
    flex.enable_load_adaptation(BOOM, GEOM)
    flex.m_tip = flex.m_tip0 + 25.0
    flex.i_tip *= 1.1

    def adapt(k, fl, p):
        if k % 400 == 399:
            fl.m_tip += 3.0 * math.sin(k)
            fl.i_tip *= 1.01
            p[P.P_M_TIP] = fl.m_tip
            p[P.P_I_TIP] = fl.i_tip

    p, s = pack_flex(flex)
    assert p[P.P_HAS_DM] == 1.0 and p[P.P_OFF_DM] > 0
    _compare(flex, INPUTS, use_dyn=True, use_tip=True, p=p, s=s, on_step=adapt)


@pytest.mark.parametrize("dm", [False, True])
def test_desired_tip_and_table_clamping(dm):
    flex = _flex()
    if dm:
        flex.enable_load_adaptation(BOOM, GEOM)
        flex.m_tip = flex.m_tip0 - 12.5
    p, s = pack_flex(flex)
    t = flex.table
    top = t.theta0 + t.step * (t.n - 1)
    ths = np.concatenate([np.linspace(t.theta0 - 0.5, top + 0.5, 4001), t.theta0 + t.step * np.arange(t.n),
                          [t.theta0, top, top - 1e-12, top + 1e-12, np.nextafter(t.theta0, -1.0), -math.inf, 10.0]])
    for th in ths:
        assert flex_desired_tip(p, s, th) == flex.desired_tip(float(th)), th
    with pytest.raises(ValueError):
        flex.desired_tip(math.nan)
    with pytest.raises(ValueError):
        flex_desired_tip(p, s, math.nan)
    with pytest.raises(OverflowError):
        flex.desired_tip(math.inf)
    with pytest.raises(OverflowError):
        flex_desired_tip(p, s, math.inf)


def test_has_tip_dyn_as_float():
    flex = _flex("tuned", "regularised")
    p, s = pack_flex(flex)
    out = np.empty(30)
    x = INPUTS
    for k in range(200):
        ref = _py_step(flex, x, k, True, True)
        d = x["tip_dyn"][k]
        flex_step(p, s, x["th_d"][k], x["thd_d"][k], x["th"][k], x["thd"][k], x["y_t"][k], x["phi_t"][k],
                  x["y_t_dot"][k], x["phi_t_dot"][k], x["thdd_d"][k], x["th_obs"][k], x["thd_obs"][k], 1.0,
                  d[0], d[1], d[2], d[3], d[4], d[5], out)
        assert tuple(out) == tuple(ref)


def test_pack_refuses_k_v():
    flex = FlexibleLinkController(BOOM, GEOM, dataclasses.replace(get_gains("thesis"), k_v=2.0), sample_time_s=DT,
                                  theta_range_rad=TH_RANGE)
    with pytest.raises(NotImplementedError, match="k_v"):
        pack_flex(flex)
    with pytest.raises(NotImplementedError, match="k_v"):
        pack_flex(FlexibleLinkController(BOOM, GEOM, VDCGains(k_v=1e-3), theta_range_rad=TH_RANGE))
