"""systems.boom.controllers.vdc.compiled: the numba observer update is the Python BoomObserver.update, float for float."""

from __future__ import annotations

import math

import numpy as np
import pytest

numba = pytest.importorskip("numba")

from systems.boom.params import BoomParams, ClosedChainGeometry  # noqa: E402
from systems.boom.params.constants import ENCODER_RESOLUTION_RAD, SAMPLE_TIME_S  # noqa: E402
from fem.constants import GRAVITY_M_S2
from systems.boom.controllers.vdc.compiled._observer import observer_update  # noqa: E402
from systems.boom.controllers.vdc.compiled.observer import (  # noqa: E402
    OBS_N, OBS_OUT, P_S_LEN, estimate_from_out, pack_observer, unpack_observer_state,
)
from systems.boom.controllers.vdc.controller import tip_from_estimate  # noqa: E402
from systems.boom.measurements import Measurements  # noqa: E402
from systems.boom.controllers.vdc.observer import BoomObserver, ObserverConfig  # noqa: E402
from vdc.trajectory import CubicPath, Sine, Trajectory  # noqa: E402

N = 3000
CONFIGS = {
    "default": None,
    "accelerometers": ObserverConfig(use_accelerometers=True),
    "with_tip_load_estimation": ObserverConfig.with_tip_load_estimation(),
    "no_axial_gravity": ObserverConfig(axial_gravity=False),  # one gravity input (nu = 1)
    "no_gyro_bias": ObserverConfig(gyro_bias=False),
}
_OBS: dict[str, BoomObserver] = {}


def _observer(name: str) -> BoomObserver:
    """``BoomObserver.from_params(BoomParams(), ClosedChainGeometry())``, one design per config (reset refreshes it)."""
    if name not in _OBS:
        _OBS[name] = BoomObserver.from_params(BoomParams(), ClosedChainGeometry(), config=CONFIGS[name])
    return _OBS[name]


def _measurements(n: int, seed: int = 1) -> list[Measurements]:
    """As :func:`systems.boom.controllers.vdc.bench_controller._measurements` (a cubic path with a sine on top, quantised encoder,
    noisy gyros and pressures), plus a first-mode-like 1.2 Hz wobble and noise on gyros and accelerometers."""
    rng = np.random.default_rng(seed)
    traj = Trajectory(CubicPath.from_degrees(22.68, 50.0, 1.0, 11.0), Sine(math.radians(2.0), 1.0, 12.0))
    enc = ENCODER_RESOLUTION_RAD
    g = GRAVITY_M_S2
    out = []
    for k in range(n):
        t = k * SAMPLE_TIME_S
        th, thd, thdd = traj.evaluate(t - 0.1)
        wob = 0.02 * math.sin(2 * math.pi * 1.2 * t)
        gyro = tuple(float(thd + (j + 1) / 3 * wob + 3e-3 * rng.standard_normal()) for j in range(3))
        acc = tuple(
            (float(g * math.sin(th) + 0.05 * rng.standard_normal()),
             float(g * math.cos(th) + 4.5 * (j + 1) / 3 * thdd + 2.0 * wob + 0.05 * rng.standard_normal()))
            for j in range(3)
        )
        p_a, p_b, p_s = (float(v) for v in np.array([60e5, 20e5, 200e5]) + 2.5e4 * rng.standard_normal(3))
        out.append(Measurements(t, enc * round(th / enc), gyro, acc, p_a, p_b, p_s, 0.0))
    return out


def _args(m: Measurements) -> tuple[float, ...]:
    (a0, a1), (a2, a3), (a4, a5) = m.accel_m_s2
    return (m.theta_rad, *m.gyro_rad_s, a0, a1, a2, a3, a4, a5)


def _py_out(est) -> np.ndarray:
    return np.array([est.tip_deflection_m, est.tip_slope_rad, est.tip_deflection_rate_m_s, est.tip_slope_rate_rad_s,
                     est.theta_rad, est.theta_rate_rad_s, est.theta_accel_rad_s2, *est.gyro_rad_s,
                     *est.gyro_bias_rad_s, est.tip_force_n])


@numba.njit(cache=True)
def _nb_dot(m, v, o):
    np.dot(m, v, o)


def _blas_agrees(obs: BoomObserver) -> bool:
    """Whether numba's np.dot (scipy's OpenBLAS dgemv) and numpy's np.matmul (numpy's OpenBLAS) agree bit for bit
    on this observer's matrices (they do with the builds and CPU this was written on: OpenBLAS 0.3.30 / 0.3.31,
    Haswell kernels; another CPU or build may pick dgemv kernels that sum in another order)."""
    rng = np.random.default_rng(0)
    for m in (obs._m, obs._aux):
        if m is None:
            continue
        o = np.empty(m.shape[0])
        for _ in range(20):
            v = rng.standard_normal(m.shape[1]) * 10.0 ** rng.uniform(-4, 1, m.shape[1])
            _nb_dot(m, v, o)
            if not np.array_equal(o, m @ v):
                return False
    return True


#: Fallback tolerance (only where the two BLAS builds disagree, see _blas_agrees), relative to each output's
#: largest magnitude over the run.  Measured with a plain summation loop in place of dgemv (another summation
#: order): at most 1.1e-11 of that scale over these runs (all five configurations, 3000 samples; 8.9e-12 over
#: 20000 samples), 6e-10 abs at most (the tip force, N); the observer is stable, so round-off does not grow;
#: 5e-11 is ~4-5x the measured difference.
REL_TOL = 5e-11


def _bits(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)


def _side_by_side(obs: BoomObserver, meas: list[Measurements]) -> tuple[np.ndarray, np.ndarray]:
    """Run both; returns the two output histories (each row OBS_OUT) after asserting bit identity."""
    p, s = pack_observer(obs)
    assert s.shape == (int(p[P_S_LEN]),)
    out = np.empty(OBS_N)
    ref = np.empty((len(meas), OBS_N))
    got = np.empty((len(meas), OBS_N))
    for k, m in enumerate(meas):
        ref[k] = _py_out(obs.update(m))
        observer_update(p, s, *_args(m), out)
        got[k] = out
    nv = obs._v.size
    if _blas_agrees(obs):
        # Bit-identical: np.dot in numba and np.matmul in numpy both call OpenBLAS dgemv (the same kernel
        # here); the scalar arithmetic of _fill is copied operation by operation.
        bad = np.nonzero(np.any(_bits(got) != _bits(ref), axis=1))[0]
        assert bad.size == 0, (f"{bad.size} samples differ, first {bad[0]}: "
                               f"max abs {np.max(np.abs(got - ref)):.3e}")
        assert np.array_equal(_bits(s[:nv]), _bits(obs._v)), "kernel state differs from the Python observer's _v"
    else:  # pragma: no cover - depends on the BLAS builds
        scale = np.max(np.abs(ref), axis=0)
        err = np.abs(got - ref) / np.where(scale > 0.0, scale, 1.0)
        assert np.all(err <= REL_TOL), f"max difference {err.max():.3e} of the output's scale (> {REL_TOL:.0e})"
    return got, ref


@pytest.mark.parametrize("name", list(CONFIGS))
def test_bit_identical_after_reset(name):
    obs = _observer(name)
    meas = _measurements(N + 1, seed=2)
    obs.reset(meas[0])
    got, _ = _side_by_side(obs, meas[1:])
    assert np.all(np.isfinite(got))
    assert np.ptp(got[:, 0]) > 1e-4  # the tip estimate moved (the run exercised the dynamics)


@pytest.mark.parametrize("name", ["default", "with_tip_load_estimation"])
def test_bit_identical_packed_mid_run(name):
    obs = _observer(name)
    meas = _measurements(N + 500, seed=3)
    obs.reset(meas[0], at_rest=False)
    for m in meas[1:500]:
        obs.update(m)
    _side_by_side(obs, meas[500:])


def test_output_order_and_round_trip():
    obs = _observer("default")
    meas = _measurements(300, seed=4)
    obs.reset(meas[0])
    p, s = pack_observer(obs)
    out = np.empty(OBS_N)
    for m in meas[1:]:
        observer_update(p, s, *_args(m), out)
    assert OBS_OUT[:6] == ("tip_deflection_m", "tip_slope_rad", "tip_deflection_rate_m_s", "tip_slope_rate_rad_s",
                           "theta_rad", "theta_rate_rad_s")
    est = estimate_from_out(meas[-1].t_s, out)
    assert tip_from_estimate(est) == tuple(float(v) for v in out[:6])
    twin = BoomObserver(obs.design)  # a fresh object takes over the kernel's state and continues in Python
    unpack_observer_state(twin, p, s, meas[-1].t_s, out)
    assert twin.estimate == est and np.array_equal(twin._v, s[:twin._v.size])
    _side_by_side(twin, _measurements(200, seed=5))


def test_refusals():
    obs = BoomObserver.from_params(BoomParams(), ClosedChainGeometry())
    with pytest.raises(RuntimeError):
        pack_observer(obs)  # not reset
    two = BoomObserver.from_params(BoomParams(), ClosedChainGeometry(),
                                   config=ObserverConfig(imu_fractions=(0.5, 1.0)))
    two.reset(Measurements(0.0, 0.5, (0.0, 0.0), ((0.0, 9.8), (0.0, 9.8)), 0.0, 0.0, 0.0))
    with pytest.raises(NotImplementedError):
        pack_observer(two)

    class Sub(BoomObserver):
        __slots__ = ()

    sub = Sub(obs.design)
    sub.reset(_measurements(1)[0])
    with pytest.raises(NotImplementedError):
        pack_observer(sub)
