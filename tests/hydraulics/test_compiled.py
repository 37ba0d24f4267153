"""The compiled hydraulic step (hydraulics.compiled, numba) against the pure-Python reference, bit for bit."""

from __future__ import annotations

import dataclasses
import random

import numpy as np
import pytest

pytest.importorskip("numba")

from hydraulics import HydraulicActuator, make_step_function  # noqa: E402
from hydraulics.actuator import _build_core  # noqa: E402
from hydraulics.compiled import available, make_compiled_core  # noqa: E402
from hydraulics.params import HydraulicsParams  # noqa: E402


def _variants() -> dict[str, HydraulicsParams]:
    base = HydraulicsParams()
    return {
        "thesis": base,
        "no spool dynamics": dataclasses.replace(base, valve=dataclasses.replace(base.valve, spool_dynamics=False)),
        "leakage": dataclasses.replace(
            base, valve=dataclasses.replace(base.valve, valve_leakage_m3_per_s_pa=2e-13),
            cylinder=dataclasses.replace(base.cylinder, piston_leakage_m3_per_s_pa=1e-13)),
        # a pump limit that binds: those steps go back to the Python closure
        "pump limit": dataclasses.replace(base, supply=dataclasses.replace(base.supply,
                                                                            pump_flow_limit_m3_per_s=2e-5)),
    }


@pytest.mark.parametrize("name", list(_variants()))
def test_random_steps_are_bit_identical(name):
    params = _variants()[name]
    python = _build_core(params, 1.0, 8, 1)
    compiled = make_compiled_core(params, 1.0, 8, 1, python)
    assert compiled is not None
    rng = random.Random(12)
    lo, hi = params.fluid.cavitation_pressure_pa, params.supply.relief_pressure_pa
    state = (1e6, 2e6, 0.0, 0.0, 0.0, 0.0, 0.0)
    for k in range(20_000):
        if k % 500 == 0:  # a fresh state now and then: every branch of the chamber solution
            state = (rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(-10.0, 10.0), rng.uniform(-2e3, 2e3),
                     rng.uniform(-1e-4, 1e-4), rng.uniform(0.0, 0.3), 0.0)
        u = rng.choice((rng.uniform(-12.0, 12.0), 0.0, rng.uniform(-1e-3, 1e-3), 10.0, -10.0))
        x = rng.uniform(-0.01, 0.31)
        xdot = rng.choice((rng.uniform(-0.4, 0.4), 0.0))
        dt = rng.choice((0.0005, 0.00025, 0.002))
        want = python(*state, u, x, xdot, dt)
        got = compiled(*state, u, x, xdot, dt)
        assert got == want, (name, k)
        assert [type(v) for v in got] == [type(v) for v in want]
        state = want[:7]


def test_actuator_runs_are_bit_identical_and_compiled_by_default():
    rng = np.random.default_rng(3)
    fast, slow = HydraulicActuator(p_a_pa=5e6, p_b_pa=4e6), HydraulicActuator(p_a_pa=5e6, p_b_pa=4e6, compiled=False)
    assert fast.compiled and not slow.compiled
    x = 0.15
    for u in np.concatenate([rng.uniform(-10, 10, 500), np.zeros(500), np.full(500, 0.3)]):
        xdot = 0.02 * float(u)
        f1, f2 = fast.step(float(u), x, xdot, 0.0005), slow.step(float(u), x, xdot, 0.0005)
        assert f1 == f2
        x += xdot * 0.0005
    for name in HydraulicActuator.__slots__:
        if name not in ("params", "_core"):
            assert getattr(fast, name) == getattr(slow, name), name
    step_fast, step_slow = make_step_function(compiled=True), make_step_function(compiled=False)
    assert step_fast(fast.state, 1.0, 0.1, 0.01, 0.0005) == step_slow(fast.state, 1.0, 0.1, 0.01, 0.0005)


def test_bad_arguments_raise_the_reference_error():
    act = HydraulicActuator(compiled=True)
    with pytest.raises(ValueError, match="dt > 0"):
        act.step(1.0, 0.1, 0.0, 0.0)
    with pytest.raises(ValueError, match="non-NaN u"):
        act.step(float("nan"), 0.1, 0.0, 0.0005)


def test_entrained_air_has_no_compiled_kernel():
    base = HydraulicsParams()
    airy = dataclasses.replace(base, fluid=dataclasses.replace(base.fluid, entrained_air_fraction=0.005))
    assert available()
    assert not HydraulicActuator(airy).compiled  # the default falls back to Python
    with pytest.raises(ValueError, match="entrained-air"):
        HydraulicActuator(airy, compiled=True)
    with pytest.raises(ValueError, match="compiled must be"):
        HydraulicActuator(compiled="yes")


def test_a_closed_loop_run_is_bit_identical(monkeypatch):
    """measurement 1 with VDC, 0.3 s: the whole log with the compiled and the Python hydraulics."""
    import hydraulics.actuator as actuator
    from scenarios.runner import RunConfig, run

    logs = {}
    original = actuator._select_core
    for mode in (True, False):
        monkeypatch.setattr(actuator, "_select_core", lambda *a, _m=mode: original(*a[:4], _m))
        logs[mode] = run(RunConfig("measurement1", duration_s=0.3, write=False, record=False)).log
    np.testing.assert_array_equal(logs[True].truth, logs[False].truth)
    for key, values in logs[False].controller.items():
        np.testing.assert_array_equal(logs[True].controller[key], values, err_msg=key)
