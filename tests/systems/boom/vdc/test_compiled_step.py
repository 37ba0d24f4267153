"""The VDC sample compiled by numba against the same function run as Python (one source, two paths).

The boom's sample (``graph_step``, written by :mod:`vdc.kernel` from
:data:`systems.boom.controllers.vdc.wiring.WIRING`) is plain Python; the
compiled path is that function (and every function it calls) compiled by
:mod:`vdc.jit`.  The check is equality of every
recorded float and of the valve command (``==``, NaN = NaN), sample by
sample:

* open loop, on the synthetic measurements of :mod:`systems.boom.controllers.vdc.bench_controller`
  (a path with a sine, a lagging quantised encoder, noisy gyros and
  pressures), for the gain sets × conditionings × option sets × observers,
  and the variants (no VPFs, integral action, no path inversion, a governed
  trajectory, the accelerometers, observers and trajectories outside the
  step);
* the adaptive controller with the load-aware observer (blocks closed, the
  observer re-designed and the reference re-tuned between the compiled
  parts) and every parameter group;
* closed loop, on the boom scenarios (the plant then sees the commands, so
  any difference would grow).

The observer's matrix-vector products are BLAS dgemv in both paths (numpy's
and, compiled, scipy's); where the two builds sum differently (not on the
pinned builds) the open-loop records are compared to 1e-9 of each signal's
scale and the closed loop is skipped.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("numba")

from hydraulics.params import HydraulicsParams  # noqa: E402
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry  # noqa: E402
from vdc import jit  # noqa: E402
from systems.boom.controllers.vdc.adaptive import GROUPS, AdaptationGains  # noqa: E402
from systems.boom.controllers.vdc.bench_controller import _measurements  # noqa: E402
from systems.boom.controllers.vdc.controller import RECORD_KEYS, VDCController  # noqa: E402
from systems.boom.controllers.vdc.gains import VDCOptions, get_gains  # noqa: E402
from systems.boom.controllers.vdc.observer import BoomObserver, ObserverConfig  # noqa: E402
from systems.boom.controllers.vdc.observer.load import LoadAwareObserver  # noqa: E402
from systems.boom.controllers.vdc.reference import GovernedTrajectory  # noqa: E402
from vdc.trajectory import CubicPath, Sine, SmoothPath, Trajectory  # noqa: E402

H = 0.002
BOOM, GEOM = BoomParams(), ClosedChainGeometry()
TRAJ = Trajectory(CubicPath.from_degrees(22.68, 50.0, 0.5, 3.0), Sine(math.radians(2.0), 1.0, 3.2))


def _observer(kind):
    if kind == "boom":
        return BoomObserver.from_params(BOOM, GEOM)
    if kind == "acc":
        return BoomObserver.from_params(BOOM, GEOM, config=ObserverConfig(use_accelerometers=True))
    if kind == "load":
        return LoadAwareObserver.from_params(BOOM, GEOM, sample_time_s=H,
                                             observer_config=ObserverConfig(use_accelerometers=True))
    return None


def _pair(*, gains="thesis", conditioning="thesis", options="default", observer="boom", trajectory=TRAJ, **kw):
    def make(compiled):
        return VDCController(BOOM, GEOM, ClosedChainBodies(), HydraulicsParams(), gains, trajectory,
                             _observer(observer), sample_time_s=H, conditioning=conditioning, options=options,
                             compiled=compiled, **kw)

    return make(False), make(True)


def _blas_agrees() -> bool:
    """Whether numba's ``np.dot`` (scipy's OpenBLAS) and numpy's agree bit for bit on the observer's matrices
    here.  They do with the pinned builds (constraints.txt) on the development CPU; where they do not
    (another BLAS build, e.g. .ci/lowest), the observer differs at round-off."""
    def dot(m, v, o):
        np.dot(m, v, o)

    nb_dot = jit.compiled(dot)
    obs = BoomObserver.from_params(BOOM, GEOM)
    rng = np.random.default_rng(0)
    o = np.empty(obs._m.shape[0])
    p = np.empty(obs._m.shape[0])
    for _ in range(20):
        v = rng.standard_normal(obs._m.shape[1])
        nb_dot(obs._m, v, o)
        dot(obs._m, v, p)
        if not np.array_equal(o, p):
            return False
    return True


EXACT = _blas_agrees()


def _same(a: float, b: float, scale: float = 0.0) -> bool:
    if a == b or (a != a and b != b):
        return True
    return not EXACT and abs(a - b) <= 1e-9 * max(scale, abs(a), abs(b), 1e-300)


def _run_side_by_side(py, cc, n=2500, seed=1, traj=TRAJ):
    meas = _measurements(n, traj, H, seed=seed)
    py.reset(meas[0])
    cc.reset(meas[0])
    assert cc.compiled and not py.compiled
    keys = py.record_keys
    assert cc.record_keys == keys
    scale = np.zeros(len(keys))
    for m in meas:
        (u_py,) = py.step(m.t_s, m)
        (u_cc,) = cc.step(m.t_s, m)
        rp, rc = py.record_array, cc.record_array
        scale = np.maximum(scale, np.where(rp == rp, np.abs(rp), 0.0))
        assert _same(u_py, u_cc, 10.0), m.t_s
        bad = [k for k, a, b, s in zip(keys, rp, rc, scale) if not _same(a, b, s)]
        assert not bad, (m.t_s, bad[:5])
    return py, cc


@pytest.mark.parametrize("observer", ["boom", "rigid"])
@pytest.mark.parametrize("options", ["default", "literal"])
@pytest.mark.parametrize("conditioning", ["thesis", "regularised"])
@pytest.mark.parametrize("gains", ["thesis", "tuned"])
def test_open_loop_bit_identical(gains, conditioning, options, observer):
    _run_side_by_side(*_pair(gains=gains, conditioning=conditioning, options=options, observer=observer))


def test_variants_bit_identical():
    """No VPFs; the static tip reference with integral action; the modal one without path inversion;
    a governed trajectory (theta_ref from the request) on a smooth path; the accelerometers."""
    _run_side_by_side(*_pair(gains="tuned", conditioning="regularised", options=VDCOptions(compute_vpf=False)),
                      n=1500)
    static_ix = dataclasses.replace(get_gains("tuned"), tip_reference="static", path_feedforward=False)
    _run_side_by_side(*_pair(gains=static_ix, conditioning="regularised"), n=1500)
    no_invert = dataclasses.replace(get_gains("tuned"), path_feedforward=False)
    _run_side_by_side(*_pair(gains=no_invert, conditioning="regularised"), n=1500)
    requested = Trajectory(SmoothPath(0.4, 0.85, 0.5, 3.0, order=5), Sine(math.radians(3.0), 1.0, 3.2))
    governed = GovernedTrajectory(requested, requested.with_sine_amplitude(math.radians(1.5)))
    for gains in ("thesis", "tuned"):
        _run_side_by_side(*_pair(gains=gains, conditioning="regularised", trajectory=governed), n=2000)
    _run_side_by_side(*_pair(gains="tuned", conditioning="regularised", observer="acc"), n=1500)


class _OutsideTrajectory:
    """A trajectory of no packed form: the controller samples it in Python and hands the values in."""

    def __init__(self, traj):
        self.traj = traj

    def evaluate(self, t_s):
        return self.traj.evaluate(t_s)


class _OtherObserver(BoomObserver):
    """A subclass may change update(): it runs outside the step."""


def test_outside_observer_and_trajectory_bit_identical():
    py, cc = _pair(gains="thesis", conditioning="regularised", trajectory=_OutsideTrajectory(TRAJ))
    _run_side_by_side(py, cc, n=1000)
    assert py._traj_outside and cc._traj_outside
    design = BoomObserver.from_params(BOOM, GEOM).design
    py, cc = _pair(gains="tuned", conditioning="regularised")
    py.observer, cc.observer = _OtherObserver(design), _OtherObserver(design)
    _run_side_by_side(py, cc, n=1000)
    assert cc._obs_outside
    ref, _ = _pair(gains="tuned", conditioning="regularised")
    ref.reset(_measurements(2, TRAJ, H)[0])
    assert not ref._obs_outside  # a BoomObserver runs inside the step (and gives the same floats)


ADAPT_TRAJ = Trajectory(CubicPath.from_degrees(22.68, 50.0, 1.5, 4.0))


@pytest.mark.parametrize("observer,groups", [("load", ("tip mass",)), ("load", GROUPS), ("boom", GROUPS)])
def test_adaptive_bit_identical(observer, groups):
    """The adaptive step: drives, projection and the estimates written into the model every sample; with the
    load-aware observer the blocks closed (and the fit, a re-design of the observer, a re-tune of the
    reference) between the compiled head and tail of a sample."""
    py, cc = _pair(gains="tuned", conditioning="regularised", observer=observer, trajectory=ADAPT_TRAJ,
                   adapt=True, adaptation_gains=AdaptationGains(groups=groups))
    n = 5000 if observer == "load" else 2000
    _run_side_by_side(py, cc, n=n, seed=2, traj=ADAPT_TRAJ)
    assert len(py.record_keys) == len(RECORD_KEYS) + 4 * 28 + (observer == "load")
    assert cc.adaptation.values == py.adaptation.values and cc.adaptation.raw_drives == py.adaptation.raw_drives
    if observer == "load":  # the events happened, alike
        assert cc.reference_retunes == py.reference_retunes == 1
        assert cc.observer.redesigns == py.observer.redesigns == 1


def test_record_array_is_the_record():
    py, cc = _pair(gains="tuned", conditioning="regularised")
    meas = _measurements(50, TRAJ, H)
    for c in (py, cc):
        c.reset(meas[0])
        assert c.record == {}  # nothing stepped yet
        for m in meas:
            c.step(m.t_s, m)
        assert c.record_keys == RECORD_KEYS
        assert c.record_array.tolist() == [c.record[k] for k in RECORD_KEYS]


def test_subsystems_show_the_running_state():
    """The subsystems' vectors are views into the controller's: they advance with the compiled step."""
    _, cc = _pair(gains="tuned", conditioning="regularised", adapt=True, observer="boom")
    meas = _measurements(600, TRAJ, H)
    cc.reset(meas[0])
    for m in meas:
        cc.step(m.t_s, m)
    assert np.shares_memory(cc.flex.s, cc.S) and np.shares_memory(cc.observer.s, cc.S)
    assert cc.flex.m_tip == cc.adaptation.values[cc.adaptation.i_tip_m]
    est = cc.observer.estimate  # the observer object itself was not stepped; its state was
    assert est is not None and cc.observer.state[0] != meas[0].theta_rad


def test_a_second_reset_starts_over():
    for c in _pair(gains="tuned", conditioning="regularised"):
        meas = _measurements(300, TRAJ, H)
        c.reset(meas[0])
        first = [c.step(m.t_s, m)[0] for m in meas]
        c.reset(meas[0])
        assert [c.step(m.t_s, m)[0] for m in meas] == first


def test_what_runs(monkeypatch):
    meas = _measurements(5, TRAJ, H)
    with pytest.raises(ValueError, match="compiled must be"):
        VDCController(BOOM, GEOM, ClosedChainBodies(), HydraulicsParams(), "tuned", TRAJ, None, compiled="yes")
    py, cc = _pair(gains="tuned", conditioning="regularised", adapt=True)
    for c, expected in ((py, False), (cc, True)):
        c.reset(meas[0])
        assert c.compiled is expected and c.compiled_reason is None
    monkeypatch.setattr(jit, "available", lambda: False)
    cc.compiled_request = "auto"
    cc.reset(meas[0])
    assert not cc.compiled and "numba" in cc.compiled_reason
    assert cc.step(meas[1].t_s, meas[1])  # and the Python path runs
    cc.compiled_request = True
    with pytest.raises(ValueError, match="numba"):
        cc.reset(meas[0])


def test_other_measurement_shapes():
    from systems.boom.measurements import Measurements

    _, cc = _pair(gains="tuned", conditioning="regularised", observer="rigid")
    m = _measurements(3, TRAJ, H)[0]
    two = Measurements(m.t_s, m.theta_rad, m.gyro_rad_s[:2], m.accel_m_s2[:2], m.p_a_pa, m.p_b_pa, m.p_s_pa)
    cc.reset(two)
    assert cc.compiled and cc.step(two.t_s, two)  # the rigid stand-in reads no IMU


@pytest.mark.parametrize("scenario,duration_s", [("measurement1", 6.0), ("measurement2", 14.0)])
def test_closed_loop_bit_identical(scenario, duration_s):
    if not EXACT:
        pytest.skip("the two BLAS builds sum differently here: the observer differs at round-off (see _blas_agrees)")
    from scenarios.loop import Simulation
    from scenarios.registry import SCENARIOS
    from scenarios.runner import RunConfig
    from systems.boom.controllers import VDCSettings

    logs = []
    for compiled in (False, "auto"):
        config = RunConfig(scenario, controller="vdc", write=False, record=False,
                           settings=VDCSettings(compiled=compiled))
        setup = SCENARIOS[scenario].setup(config)
        log = Simulation(setup.plant, setup.sensors, setup.controller).run(duration_s)
        assert setup.controller.compiled is (compiled == "auto")
        logs.append(log)
    a, b = logs
    assert np.array_equal(a.commands, b.commands)
    assert np.array_equal(a.truth, b.truth)
    assert list(a.controller) == list(b.controller)
    for key in a.controller:
        assert np.array_equal(a.controller[key], b.controller[key], equal_nan=True), key


@pytest.mark.parametrize("adapt", [False, True])
def test_metrics_say_which_step_ran(tmp_path, adapt):
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import VDCSettings

    for compiled, expected in (("auto", "compiled"), (False, "python")):
        result = run(RunConfig("measurement1", controller="vdc", duration_s=0.05, out_dir=tmp_path / f"r{compiled}",
                               record=False, progress=False, settings=VDCSettings(adapt=adapt, compiled=compiled)))
        assert result.metrics["controller_step"] == expected
