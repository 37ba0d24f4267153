"""The compiled VDC step (:mod:`systems.boom.controllers.vdc.compiled`) against the Python step it copies.

The kernel is the Python arithmetic operation by operation (the subsystem
kernels have their own tests, ``test_compiled_*.py``), so the check is
equality of every recorded float and of the valve command (``==``,
NaN = NaN), sample by sample:

* open loop, on the synthetic measurements of :mod:`systems.boom.controllers.vdc.bench_controller`
  (a path with a sine, a lagging quantised encoder, noisy gyros and
  pressures), for the gain sets × conditionings × option sets × observers
  × tip-reference modes;
* closed loop, on the boom scenarios (the plant then sees the commands,
  so any difference would grow).

The observer's matrix-vector product is BLAS in both (numpy's ``matmul``
and numba's ``np.dot``); ``test_compiled_observer.py`` checks that they
agree on this machine.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("numba")

from hydraulics.params import HydraulicsParams  # noqa: E402
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry  # noqa: E402
from systems.boom.controllers.vdc.bench_controller import _measurements  # noqa: E402
from systems.boom.controllers.vdc.compiled import step as compiled_step  # noqa: E402
from systems.boom.controllers.vdc.controller import RECORD_KEYS, VDCController  # noqa: E402
from systems.boom.controllers.vdc.gains import get_gains  # noqa: E402
from systems.boom.controllers.vdc.observer import BoomObserver  # noqa: E402
from systems.boom.controllers.vdc.reference import GovernedTrajectory  # noqa: E402
from vdc.trajectory import CubicPath, Sine, SmoothPath, Trajectory  # noqa: E402

H = 0.002
TRAJ = Trajectory(CubicPath.from_degrees(22.68, 50.0, 0.5, 3.0), Sine(math.radians(2.0), 1.0, 3.2))


def _pair(*, gains="thesis", conditioning="thesis", options="default", observer="boom", trajectory=TRAJ):
    boom, geom = BoomParams(), ClosedChainGeometry()

    def make(compiled):
        obs = BoomObserver.from_params(boom, geom) if observer == "boom" else None
        return VDCController(boom, geom, ClosedChainBodies(), HydraulicsParams(), gains, trajectory, obs,
                             sample_time_s=H, conditioning=conditioning, options=options, compiled=compiled)

    return make(False), make(True)


def _blas_agrees() -> bool:
    """Whether numba's ``np.dot`` (scipy's OpenBLAS) and numpy's ``matmul`` agree bit for bit on the observer's
    matrices here (test_compiled_observer.py checks the same).  They do with the pinned builds
    (constraints.txt) on the development CPU; where they do not (another BLAS build, e.g. .ci/lowest), the
    observer differs at round-off and the open-loop records are compared to 1e-9 of each signal's scale
    instead, and the closed loop (where a round-off can flip an encoder count) is not compared."""
    import numba

    @numba.njit
    def dot(m, v, o):
        np.dot(m, v, o)

    obs = BoomObserver.from_params(BoomParams(), ClosedChainGeometry())
    rng = np.random.default_rng(0)
    o = np.empty(obs._m.shape[0])
    for _ in range(20):
        v = rng.standard_normal(obs._m.shape[1])
        dot(obs._m, v, o)
        if not np.array_equal(o, obs._m @ v):
            return False
    return True


EXACT = _blas_agrees()


def _same(a: float, b: float, scale: float = 0.0) -> bool:
    if a == b or (a != a and b != b):
        return True
    return not EXACT and abs(a - b) <= 1e-9 * max(scale, abs(a), abs(b), 1e-300)


def _run_side_by_side(py, cc, n=2500, seed=1):
    meas = _measurements(n, TRAJ, H, seed=seed)
    py.reset(meas[0])
    cc.reset(meas[0])
    assert cc.compiled and not py.compiled
    scale = dict.fromkeys(RECORD_KEYS, 0.0)
    for m in meas:
        (u_py,) = py.step(m.t_s, m)
        (u_cc,) = cc.step(m.t_s, m)
        rp, rc = py.record, cc.record
        for k in RECORD_KEYS:
            scale[k] = max(scale[k], abs(float(rp[k])) if rp[k] == rp[k] else 0.0)
        assert _same(u_py, u_cc, 10.0), m.t_s
        bad = [k for k in RECORD_KEYS if not _same(float(rp[k]), rc[k], scale[k])]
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
    a governed trajectory (theta_ref from the request) on a smooth path."""
    from systems.boom.controllers.vdc.gains import VDCOptions

    _run_side_by_side(*_pair(gains="tuned", conditioning="regularised", options=VDCOptions(compute_vpf=False)))
    static_ix = dataclasses.replace(get_gains("tuned"), tip_reference="static", path_feedforward=False)
    _run_side_by_side(*_pair(gains=static_ix, conditioning="regularised"), n=1500)
    no_invert = dataclasses.replace(get_gains("tuned"), path_feedforward=False)
    _run_side_by_side(*_pair(gains=no_invert, conditioning="regularised"), n=1500)
    requested = Trajectory(SmoothPath(0.4, 0.85, 0.5, 3.0, order=5), Sine(math.radians(3.0), 1.0, 3.2))
    governed = GovernedTrajectory(requested, requested.with_sine_amplitude(math.radians(1.5)))
    for gains in ("thesis", "tuned"):
        _run_side_by_side(*_pair(gains=gains, conditioning="regularised", trajectory=governed), n=2000)


def test_record_array_is_the_record():
    py, cc = _pair(gains="tuned", conditioning="regularised")
    meas = _measurements(50, TRAJ, H)
    cc.reset(meas[0])
    assert cc.record == {}  # nothing stepped yet, as the Python step
    for m in meas:
        cc.step(m.t_s, m)
    assert cc.record_keys == RECORD_KEYS
    assert cc.record_array.tolist() == [cc.record[k] for k in RECORD_KEYS]
    assert py.record_array is None


def test_a_second_reset_starts_over():
    py, cc = _pair(gains="tuned", conditioning="regularised")
    meas = _measurements(300, TRAJ, H)
    cc.reset(meas[0])
    first = [cc.step(m.t_s, m)[0] for m in meas]
    cc.reset(meas[0])
    assert [cc.step(m.t_s, m)[0] for m in meas] == first


def test_unsupported_configurations():
    boom, geom = BoomParams(), ClosedChainGeometry()
    meas = _measurements(5, TRAJ, H)

    def ctrl(compiled, **kw):
        return VDCController(boom, geom, ClosedChainBodies(), HydraulicsParams(), "tuned", TRAJ,
                             BoomObserver.from_params(boom, geom), conditioning="regularised", compiled=compiled,
                             **kw)

    auto = ctrl("auto", adapt=True)
    auto.reset(meas[0])
    assert not auto.compiled and "adaptive" in auto.compiled_reason
    with pytest.raises(ValueError, match="adaptive"):
        ctrl(True, adapt=True).reset(meas[0])
    with pytest.raises(ValueError, match="compiled must be"):
        ctrl("yes")

    class OtherObserver(BoomObserver):
        pass

    other = VDCController(boom, geom, ClosedChainBodies(), HydraulicsParams(), "tuned", TRAJ,
                          OtherObserver(BoomObserver.from_params(boom, geom).design), compiled="auto")
    other.reset(meas[0])
    assert not other.compiled and "OtherObserver" in other.compiled_reason
    assert other.step(meas[1].t_s, meas[1])  # and the Python step runs


def test_other_measurement_shapes_run_in_python():
    from systems.boom.measurements import Measurements

    py, cc = _pair(gains="tuned", conditioning="regularised", observer="rigid")
    m = _measurements(3, TRAJ, H)[0]
    two = Measurements(m.t_s, m.theta_rad, m.gyro_rad_s[:2], m.accel_m_s2[:2], m.p_a_pa, m.p_b_pa, m.p_s_pa)
    cc.compiled_request = "auto"
    cc.reset(two)
    assert not cc.compiled and "three IMUs" in cc.compiled_reason
    assert cc.step(two.t_s, two)


def test_sources_digest_is_current():
    """A changed subsystem kernel must come with a new digest in systems/boom/controllers/vdc/compiled/_step.py (numba's cache does
    not see changes in the files a cached function calls into)."""
    from systems.boom.controllers.vdc.compiled import _step

    assert _step.SOURCES_DIGEST == compiled_step.sources_digest(), (
        "update SOURCES_DIGEST in systems/boom/controllers/vdc/compiled/_step.py to `python -m systems.boom.controllers.vdc.compiled.step --digest`")


def test_reference_digest_is_current():
    """The Python step's sources are those this file's equality tests checked the kernel against: after an
    edit to one of them, rerun these tests and put `python -m systems.boom.controllers.vdc.compiled.step --digest` in
    systems/boom/controllers/vdc/compiled/step.py (until then "auto" runs the Python step, see the next test)."""
    assert compiled_step.REFERENCE_DIGEST == compiled_step.reference_digest()


def test_an_edited_python_step_runs_in_python(monkeypatch):
    monkeypatch.setattr(compiled_step, "REFERENCE_DIGEST", "not the sources")
    py, cc = _pair(gains="tuned", conditioning="regularised")
    meas = _measurements(5, TRAJ, H)
    cc.compiled_request = "auto"
    cc.reset(meas[0])
    assert not cc.compiled and "sources differ" in cc.compiled_reason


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


@pytest.mark.parametrize("adapt,expected", [(False, "compiled"), (True, "python (the adaptive controller")])
def test_metrics_say_which_step_ran(tmp_path, adapt, expected):
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import VDCSettings

    result = run(RunConfig("measurement1", controller="vdc", duration_s=0.05, out_dir=tmp_path / "r", record=False,
                           progress=False, settings=VDCSettings(adapt=adapt)))
    assert result.metrics["controller_step"].startswith(expected)
