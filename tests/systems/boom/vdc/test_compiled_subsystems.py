"""Each subsystem's per-sample function compiled by numba against the same function run as Python.

The whole step is compared in ``test_compiled_step.py``; here every function
that it calls is compared on its own (``==``, NaN = NaN, sample by sample
over a few thousand samples), so that a difference is found where it arises:
the trajectories and the reference generator, the filters, the flexible link
(every conditioning), the closed chain (random configurations and forces,
the degenerate load distribution, NaN/inf), the actuator (regressors on and
off, saturation, NaN) and the observer (every configuration); and the
machinery of :mod:`vdc.jit`.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from hydraulics.params import HydraulicsParams  # noqa: E402
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry  # noqa: E402
from vdc import jit  # noqa: E402
from systems.boom.controllers.vdc.actuator import ActuatorController, actuator_step  # noqa: E402
from systems.boom.controllers.vdc.closed_chain import (  # noqa: E402
    ClosedChainModel, chain_actual, chain_params, chain_required, chain_vpfs, load_distribution,
)
from systems.boom.controllers.vdc.flexible_link import FlexibleLinkController, flex_desired_tip, flex_step  # noqa: E402
from systems.boom.controllers.vdc.gains import CONDITIONING_SETS, get_gains  # noqa: E402
from systems.boom.controllers.vdc.kinematics import (  # noqa: E402
    ClosedChainKinematics, chain_frame_angles, chain_state, chain_transforms,
)
from systems.boom.controllers.vdc.observer import BoomObserver, ObserverConfig  # noqa: E402
from systems.boom.controllers.vdc.observer.runtime import observer_update  # noqa: E402
from systems.boom.controllers.vdc.reference import FirstModeModel, ReferenceGenerator, reference_step  # noqa: E402
from vdc.filters import DERIVATIVE_SLOTS, derivative_update, gma_update, lowpass_update  # noqa: E402
from vdc.planar import gravity_in_frame  # noqa: E402
from vdc.trajectory import (  # noqa: E402
    CubicPath, Sine, SmoothPath, Trajectory, pack_trajectory, path_derivatives, trajectory_evaluate,
)

BOOM, GEOM = BoomParams(), ClosedChainGeometry()
H = 0.002


def same(a, b) -> bool:
    """Equal floats (NaN = NaN), elementwise through tuples, namedtuples and arrays."""
    if isinstance(a, (tuple, list, np.ndarray)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b or (a != a and b != b)


def both(fn, *args):
    """``fn(*args)`` compiled and as Python, on copies of the array arguments; asserts that the results and
    the arrays written agree, returns the Python result."""
    cargs = [a.copy() if isinstance(a, np.ndarray) else a for a in args]
    r_py = fn(*args)
    r_cc = jit.compiled(fn)(*cargs)
    assert same(r_py, r_cc), (fn.__name__, r_py, r_cc)
    for a, b in zip(args, cargs):
        if isinstance(a, np.ndarray):
            assert same(a, b), fn.__name__
    return r_py


TIMES = [float(t) for t in np.arange(0.0, 16.0, 0.004)] + [1.0, 11.0, 12.0, 13.0]  # and the exact corners
PATHS = {
    "cubic": CubicPath(0.4, 0.9, 1.0, 11.0),
    "cubic-v": CubicPath(0.4, 0.9, 1.0, 11.0, v0_rad_s=0.01, vf_rad_s=-0.02),
    "smooth3": SmoothPath(0.4, 0.9, 1.0, 11.0, order=3),
    "smooth5": SmoothPath(0.4, 0.9, 1.0, 11.0, order=5),
    "smooth7": SmoothPath(0.9, 0.4, 1.0, 11.0, order=7),
}
SINES = {"none": None, "sine": Sine(math.radians(2.0), 1.0, 12.0), "bare": Sine(-0.01, 2.5, 12.0, ramp_periods=0.0)}


@pytest.mark.parametrize("sine", list(SINES))
@pytest.mark.parametrize("path", list(PATHS))
def test_trajectories(path, sine):
    traj = Trajectory(PATHS[path], SINES[sine])
    tp = pack_trajectory(traj)
    te, pd = jit.compiled(trajectory_evaluate), jit.compiled(path_derivatives)
    for t in TIMES:
        assert te(tp, t) == trajectory_evaluate(tp, t) == traj.evaluate(t), t
        assert pd(tp, t) == path_derivatives(tp, t) == tuple(traj.path.derivatives(t, 5)), t


@pytest.mark.parametrize("invert", [True, False])
def test_reference_generator(invert):
    mode = FirstModeModel.from_boom(BOOM, GEOM, damping_ratio=0.3)
    traj = Trajectory(PATHS["smooth7"], SINES["sine"])
    ref = ReferenceGenerator(traj, mode, sample_time_s=H, invert_path=invert)
    s_cc = ref.s.copy()
    step = jit.compiled(reference_step)
    for t in TIMES[:4000]:
        assert step(ref.p, s_cc, ref.tp, t) == tuple(ref.step(t)), t
    assert same(s_cc, ref.s)


@pytest.mark.filterwarnings("ignore:invalid value:RuntimeWarning")  # NaN/inf samples, as Python floats would
def test_filters():
    rng = np.random.default_rng(3)
    s = np.zeros(DERIVATIVE_SLOTS + 2 + 5)
    for x in rng.normal(size=3000):
        both(derivative_update, s, 0, 1.0 / (35 * H), float(x))
        both(gma_update, s, DERIVATIVE_SLOTS, 0.04, 0.96, float(x))
        both(lowpass_update, s, DERIVATIVE_SLOTS + 2, 0.1, 0.2, 0.1, -1.2, 0.6, float(x))
    for x in (math.nan, math.inf, -math.inf, 0.0):
        both(derivative_update, s, 0, 1.0 / (35 * H), x)
        both(gma_update, s, DERIVATIVE_SLOTS, 0.04, 0.96, x)


@pytest.mark.parametrize("conditioning", list(CONDITIONING_SETS))
@pytest.mark.parametrize("gains", ["thesis", "tuned"])
def test_flexible_link(gains, conditioning):
    link = FlexibleLinkController(BOOM, GEOM, get_gains(gains), sample_time_s=H,
                                  conditioning=CONDITIONING_SETS[conditioning],
                                  theta_range_rad=(math.radians(0.0), math.radians(90.0)))
    link.enable_load_adaptation(BOOM, GEOM)
    link.reset(0.4, 0.01, 0.002)
    p, s = link.p, link.s
    s_cc = s.copy()
    step = jit.compiled(flex_step)
    rng = np.random.default_rng(5)
    traj = Trajectory(PATHS["cubic"], SINES["sine"])
    for k in range(2500):
        t = 0.5 + k * H
        th_d, thd_d, thdd_d = traj.evaluate(t)
        th = th_d - 0.01 + 1e-4 * rng.standard_normal()
        args = (th_d, thd_d, th, thd_d, -0.19 + 0.01 * rng.standard_normal(), -0.05, 0.01 * rng.standard_normal(),
                0.0, thdd_d, th + 1e-3, thd_d, k % 3 == 0, 1e-3, 2e-3, 3e-3, 1e-4, 2e-4, 3e-4)
        if k % 500 == 0:
            p[6] = 60.0 + k / 100.0  # the adapted tip mass (P_M_TIP) moves the desired sag
        assert same(step(p, s_cc, *args), flex_step(p, s, *args)), k
        assert same(s_cc, s), k
        assert jit.compiled(flex_desired_tip)(p, th) == flex_desired_tip(p, th)


@pytest.mark.filterwarnings("ignore:invalid value:RuntimeWarning")  # NaN/inf inputs
def test_closed_chain():
    kin = ClosedChainKinematics(GEOM, HydraulicsParams().cylinder)
    chain = ClosedChainModel(kin, ClosedChainBodies(), k_b1=(1.0, 2.0, 3.0), k_b22=(5.0, 0.0, 7.0))
    rng = np.random.default_rng(7)

    def sample(p, th, thd, thdd, qd_r, qdd_r, fx, fy, mz, fe):
        cp = chain_params(p)
        st = chain_state(th, cp.phi_q, cp.l1, cp.l2, cp.x0, cp.lsq, cp.l1l2, cp.dsq)
        tr = chain_transforms(st, cp.l1, cp.b11_t1, cp.tcc_b3)
        ang = chain_frame_angles(st, cp.b1_angle, cp.b3_angle)
        cf_r, fs_r, v_r, v = chain_required(cp, st, thd, qd_r, qdd_r, (fx, fy, mz), tr, ang)
        cf, fs = chain_actual(cp, st, thd, thdd, (fx * fe, fy, mz), tr, ang)
        return st, cf_r, fs_r, v_r, v, cf, fs, chain_vpfs(v_r, v, cf_r, cf)

    for k in range(3000):
        th = float(rng.uniform(kin.theta_min - 0.3, kin.theta_max + 0.3))
        fx, fy, mz = (float(v) for v in rng.normal(0.0, [3e3, 3e3, 1e3]))
        if k % 10 == 0:
            fx = 0.0  # β = ±π/2
        if k % 17 == 0:
            fx = fy = 0.0  # β = 0
        args = (chain.p, th, *(float(v) for v in rng.normal(0.0, [0.3, 1.0, 0.3, 1.0])), fx, fy, mz, 0.9)
        both(sample, *args)
    both(load_distribution, (1.0, 2.0, 0.0), 0.0)  # |sin γ| below SIN_GAMMA_MIN: (1/2, 1/2)
    both(sample, chain.p, 0.6, math.nan, 0.0, 0.1, math.inf, 1.0, 2.0, 3.0, 1.0)
    with pytest.raises(ValueError, match="singular"):
        jit.compiled(sample)(chain.p, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


@pytest.mark.parametrize("track", [False, True])
@pytest.mark.parametrize("conditioning", ["thesis", "regularised"])
def test_actuator(conditioning, track):
    act = ActuatorController(HydraulicsParams(), get_gains("tuned"), sample_time_s=H,
                             conditioning=CONDITIONING_SETS[conditioning])
    act.track_regressors = track
    rng = np.random.default_rng(11)
    for k in range(3000):
        args = (float(rng.normal(2e4, 2e4)), float(rng.normal(0.0, 0.05)), float(rng.normal(0.0, 0.05)),
                float(rng.uniform(-0.02, 0.32)), *(float(v) for v in rng.uniform(-5e5, 2.2e7, 3)))
        if k == 1000:
            args = (math.nan,) + args[1:]
        if k % 400 == 0:  # saturated both ways
            args = (1e7 * (-1) ** (k // 400),) + args[1:]
        both(actuator_step, act.p, act.s, *args)


@pytest.mark.parametrize("config", [None, ObserverConfig(use_accelerometers=True),
                                    ObserverConfig.with_tip_load_estimation(), ObserverConfig(axial_gravity=False),
                                    ObserverConfig(gyro_bias=False)],
                         ids=["default", "accelerometers", "tip-load", "no-axial-gravity", "no-gyro-bias"])
def test_observer(config):
    from systems.boom.controllers.vdc.bench_controller import _measurements

    obs = BoomObserver.from_params(BOOM, GEOM, config=config)
    traj = Trajectory(PATHS["cubic"], SINES["sine"])
    meas = _measurements(2500, traj, H, seed=4)
    obs.reset(meas[0])
    out_py, out_cc = np.zeros(obs._out.size), np.zeros(obs._out.size)
    s_cc = obs.s.copy()
    update = jit.compiled(observer_update)
    for m in meas:
        gyro, acc = obs._inputs(m)
        update(obs.p, s_cc, m.theta_rad, gyro, acc, out_cc)
        observer_update(obs.p, obs.s, m.theta_rad, gyro, acc, out_py)
        assert same(out_py, out_cc) and same(obs.s[:obs._nx], s_cc[:obs._nx]), m.t_s


# ---------------------------------------------------------------------------
# jit
# ---------------------------------------------------------------------------
def _graph_step():
    from systems.boom.controllers.vdc.wiring import WIRING
    from vdc.kernel import build

    return build(WIRING).graph_step


def test_compiled_once_and_the_call_tree():
    fn = _graph_step()
    assert jit.compiled(fn) is jit.compiled(fn)
    files = {f.__code__.co_filename.rsplit("/", 1)[-1] for f in jit.call_tree(fn)}
    for name in ("boom_kernel.py", "step.py", "flexible_link.py", "beam_recursion.py", "closed_chain.py",
                 "valve_cylinder.py",
                 "adaptive.py", "runtime.py", "load.py", "reference.py", "filters.py", "trajectory.py", "planar.py",
                 "friction.py", "adaptation.py"):
        assert name in files, name


def test_the_cache_is_stamped_with_every_source_of_the_call_tree(monkeypatch):
    """numba's cache knows only the defining file; the stamp covers every file of the call tree (and jit.py, how
    they are compiled), so an edit to a callee recompiles its callers."""
    fn = _graph_step()
    disp = jit.compiled(fn)
    stamp = disp._cache._cache_file._source_stamp
    assert stamp[1] == jit._tree_stamp(fn)
    assert len(stamp[1]) == len({f.__code__.co_filename for f in jit.call_tree(fn)} | {jit.__file__})
    # an edited callee: another stamp
    import vdc.filters

    path, original = vdc.filters.__file__, jit._file_hash
    monkeypatch.setattr(jit, "_file_hash", lambda p: b"edited" if p == path else original(p))
    assert jit._tree_stamp(fn) != stamp[1]


def _gravities(a):
    return gravity_in_frame(a), gravity_in_frame(a, g=2.0)


def test_keyword_only_parameters_become_positional():
    assert jit.compiled(_gravities)(0.3) == _gravities(0.3)

    def g(a, *, b):
        return a + b

    with pytest.raises(TypeError, match="keyword-only"):
        jit._positional(g)
