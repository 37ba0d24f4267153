"""systems.boom.controllers.vdc.compiled: the numba actuator step is the Python ActuatorController.step, float for float."""

from __future__ import annotations

import dataclasses
import math
import zlib

import numpy as np
import pytest

pytest.importorskip("numba")

from hydraulics.params import HydraulicsParams  # noqa: E402
from systems.boom.params.constants import SAMPLE_TIME_S  # noqa: E402
from systems.boom.controllers.vdc.actuator import ActuatorController  # noqa: E402
from systems.boom.controllers.vdc.compiled._actuator import actuator_step  # noqa: E402
from systems.boom.controllers.vdc.compiled.actuator import (  # noqa: E402
    ACT_N, ACT_OUT, P_LEN, P_U_MAX, S_LEN, pack_actuator, unpack_actuator_state,
)
from systems.boom.controllers.vdc.gains import SignalConditioning, get_conditioning, get_gains, get_options  # noqa: E402

N = 3000
NO_FILTERS = SignalConditioning(gma_p_s=False, gma_p_a=False, gma_p_b=False, gma_f_p=False, gma_f_pr=False,
                                gma_xdot_r=False, gma_xdot=False)
SOME_FILTERS = SignalConditioning(gma_p_s=False, gma_f_p=False, gma_xdot_r=False, gma_alpha=0.1)


def _build(conditioning, gains, options) -> ActuatorController:
    """As :class:`systems.boom.controllers.vdc.controller.VDCController` builds it."""
    return ActuatorController(HydraulicsParams(), get_gains(gains), sample_time_s=SAMPLE_TIME_S,
                              conditioning=get_conditioning(conditioning), options=get_options(options))


def _signals(n: int, seed: int) -> np.ndarray:
    """Rows (f_cr, xdot_r, xdot, x, p_a, p_b, p_s): smooth + noise, with stretches that saturate the valve."""
    n_req, n = n, max(n, N)  # the stretches below are placed for N samples; shorter runs take the start
    rng = np.random.default_rng(seed)
    t = np.arange(n) * SAMPLE_TIME_S
    f_cr = 3e4 * np.sin(2 * np.pi * 0.4 * t) * np.cos(2 * np.pi * 0.07 * t) + 300.0 * rng.standard_normal(n)
    xdot = 0.05 * np.sin(2 * np.pi * 0.3 * t + 0.4) + 2e-3 * rng.standard_normal(n)
    xdot[100:140] = 0.0  # exact standstill (the dx == 0 branch of the friction state)
    xdot_r = xdot + 0.01 * np.sin(2 * np.pi * 1.1 * t) + 1e-3 * rng.standard_normal(n)
    x = 0.15 + 0.14 * np.sin(2 * np.pi * 0.13 * t)
    x[400:420] = -0.003  # beyond the stroke ends (clipped in the effective lengths)
    x[900:920] = 0.302
    p_a = 8e6 + 6e6 * np.sin(2 * np.pi * 0.25 * t) + 5e4 * rng.standard_normal(n)
    p_b = 6e6 - 5e6 * np.sin(2 * np.pi * 0.21 * t + 1.0) + 5e4 * rng.standard_normal(n)
    p_s = 19e6 + 1e6 * np.sin(2 * np.pi * 0.05 * t) + 5e4 * rng.standard_normal(n)
    # saturation: a force demand far from the measured piston force, and pressures at / beyond the rails
    f_cr[1200:1500] += 2.5e5
    f_cr[2000:2200] -= 2.5e5
    xdot_r[1300:1450] += 0.25  # a required-velocity step (K_x term) well beyond what the valve delivers
    xdot_r[2050:2150] -= 0.25
    p_a[1600:1700] = 20.5e6 + 1e4 * rng.standard_normal(100)
    p_b[1650:1750] = -1e4 + 1e4 * rng.standard_normal(100)
    p_s[2500:2550] = 2e5  # supply below the return pressure
    return np.column_stack([f_cr, xdot_r, xdot, x, p_a, p_b, np.clip(p_s, 0.0, None)])[:n_req]


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Bit-identical (signed zeros too), NaN where NaN."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    nan = np.isnan(a)
    return bool(np.array_equal(nan, np.isnan(b)) and np.array_equal(a[~nan].view(np.int64), b[~nan].view(np.int64)))


def _side_by_side(act: ActuatorController, sig: np.ndarray) -> tuple[int, np.ndarray]:
    p, s = pack_actuator(act)
    assert p.shape == (P_LEN,) and s.shape == (S_LEN,) and p.dtype == s.dtype == np.float64
    out = np.empty(ACT_N)
    n_sat = 0
    for k, row in enumerate(sig):
        args = tuple(float(v) for v in row)
        ref = act.step(*args)
        u = actuator_step(p, s, *args, out)
        assert len(ref) == ACT_N and ref._fields == ACT_OUT
        if not _same(out, np.array(ref, dtype=float)) or not _same([u], [ref.u]):
            bad = [name for name, a, b in zip(ACT_OUT, out, ref) if not _same([a], [b])]
            raise AssertionError(f"sample {k}: {bad} differ: {[(out[ACT_OUT.index(b)], getattr(ref, b)) for b in bad]}")
        n_sat += ref.saturated > 0.0
    _, s_py = pack_actuator(act)
    assert _same(s, s_py), "kernel state differs from the Python object's"
    return n_sat, s


@pytest.mark.parametrize("options", ["default", "literal"])
@pytest.mark.parametrize("gains", ["thesis", "tuned"])
@pytest.mark.parametrize("conditioning", ["thesis", "regularised"])
def test_bit_identical_fresh(conditioning, gains, options):
    act = _build(conditioning, gains, options)
    sig = _signals(N, seed=zlib.crc32(f"{conditioning}/{gains}/{options}".encode()))
    n_sat, _ = _side_by_side(act, sig)
    assert 50 < n_sat < N - 50  # both saturated and unsaturated stretches were exercised


@pytest.mark.parametrize("conditioning", ["thesis", "regularised"])
@pytest.mark.parametrize("gains", ["thesis", "tuned"])
def test_bit_identical_packed_mid_run(conditioning, gains):
    act = _build(conditioning, gains, "default")
    sig = _signals(N + 777, seed=11)
    for row in sig[:777]:
        act.step(*(float(v) for v in row))
    n_sat, _ = _side_by_side(act, sig[777:])
    assert n_sat > 0


@pytest.mark.parametrize("conditioning", [NO_FILTERS, SOME_FILTERS])
@pytest.mark.parametrize("friction", [True, False])
def test_bit_identical_other_branches(conditioning, friction):
    """GMA switches off / partly off, another α, friction compensation off."""
    options = dataclasses.replace(get_options("default"), friction_compensation=friction)
    act = _build(conditioning, "thesis", options)
    _side_by_side(act, _signals(N, seed=3))


def test_bit_identical_after_set_parameters_and_reset():
    act = _build("regularised", "tuned", "default")
    sig = _signals(N, seed=5)
    for row in sig[:300]:
        act.step(*(float(v) for v in row))
    act.set_parameters((550.0, 650.0, 10.0, -1700.0, -1900.0, 750.0, 850.0), 1.0 / 1.1e9,
                       act.flow_area_a * 1.01, act.flow_area_b * 0.99, (2.0e-8, 2.2e-8, 1.9e-8, 2.3e-8))
    _side_by_side(act, sig)
    act.reset()
    _side_by_side(act, sig[::-1].copy())


def test_nan_guard():
    act = _build("thesis", "thesis", "default")
    sig = _signals(50, seed=7)
    sig[20, 4] = math.nan  # a NaN pressure poisons the GMA of p_a and f_p: u = 0, saturated = 1
    _side_by_side(act, sig)
    p, s = pack_actuator(act)
    out = np.empty(ACT_N)
    actuator_step(p, s, *(float(v) for v in sig[0]), out)
    assert out[ACT_OUT.index("u")] == 0.0 and out[ACT_OUT.index("saturated")] == 1.0


def test_pack_layout_and_refusals():
    act = _build("thesis", "thesis", "default")
    p, s = pack_actuator(act)
    assert p[P_U_MAX] == act.vm.u_max == 10.0
    assert ACT_OUT[:4] == ("f_f", "f_pr", "f_pr_dot", "f_p") and ACT_OUT[12] == "u"
    # the state round-trips through unpack
    sig = _signals(200, seed=9)
    out = np.empty(ACT_N)
    for row in sig:
        actuator_step(p, s, *(float(v) for v in row), out)
    twin = _build("thesis", "thesis", "default")
    unpack_actuator_state(twin, s)
    assert _same(pack_actuator(twin)[1], s)
    act.track_regressors = True
    with pytest.raises(NotImplementedError):
        pack_actuator(act)

    class Sub(ActuatorController):
        __slots__ = ()

    with pytest.raises(NotImplementedError):
        pack_actuator(Sub(HydraulicsParams(), get_gains("thesis")))
