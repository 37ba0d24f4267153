"""The hydraulics' per-sample functions compiled with numba against the same functions interpreted, bit for bit.

There is one source per equation (:mod:`hydraulics.compiled`); what is
checked here is that numba compiles it to the same floats (no fast-math,
the same libm), over thousands of samples that visit every branch: valve
saturation, the end stops, cavitation and relief, the pump limit, the
entrained-air model, sub-stepping.  The physics itself is checked by the
other tests of this directory.
"""

from __future__ import annotations

import dataclasses
import math
import os
import random
import struct
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")

import hydraulics.actuator as actuator  # noqa: E402
from hydraulics import HydraulicActuator, make_step_function  # noqa: E402
from hydraulics import chamber, friction, valve  # noqa: E402
from hydraulics.actuator import (  # noqa: E402
    HS_FIELDS,
    actuator_update,
    actuator_vector,
    step_table,
)
from hydraulics.compiled import available, frozen_constants, jit, kernel_sources  # noqa: E402
from hydraulics.params import HydraulicsParams  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
BASE = HydraulicsParams()
R = dataclasses.replace


def _bits(values) -> list:
    """The exact bits of every number (so that -0.0 and 0.0 differ)."""
    out = []
    for v in values:
        if isinstance(v, (tuple, list)):
            out.append(_bits(v))
        elif isinstance(v, (bool, int, np.integer)) and not isinstance(v, float):
            out.append(int(v))
        else:
            out.append(struct.pack("<d", float(v)))
    return out


def _same(fn, args_list):
    fast = jit(fn)
    assert fast.py_func is fn
    for args in args_list:
        want = fn(*args)
        got = fast(*args)
        got_t = got if isinstance(got, tuple) else (got,)
        want_t = want if isinstance(want, tuple) else (want,)
        assert _bits(got_t) == _bits(want_t), (fn.__name__, args, got, want)


def test_numba_is_available():
    assert available()


def test_chamber_functions():
    rng = random.Random(133)
    args, limited, lim, bulk = [], [], [], []
    for _ in range(3000):
        p0 = rng.uniform(-1e5, 2.3e7)
        port = rng.choice((2e7, 3e5, p0, p0 + 1e-3))
        g = rng.choice((rng.uniform(0.0, 1e-7), 0.0, 1e-22, 10.0 ** rng.uniform(-18, -12)))
        q = rng.choice((rng.uniform(-1e-3, 1e-3), 0.0, -g * 30.0, rng.uniform(-1e-9, 1e-9)))
        r = 10.0 ** rng.uniform(10, 15)
        h = 10.0 ** rng.uniform(-6, -1)
        args.append((p0, port, g, q, r, h))
        limited.append((p0, 2e7, g, q, r, h, 10.0 ** rng.uniform(-6, -3)))
        lim.append((rng.uniform(-2e5, 3e7), r, -9.1e4, 2.3e7))
        bulk.append((rng.uniform(-2e5, 3e7), 1.2e9, rng.choice((0.0, 0.005, 0.02)), 1.4, 1e4))
    _same(chamber.advance_chamber_pressure, args)
    _same(chamber.advance_chamber_pressure_flow_limited, limited)
    _same(chamber.limit_chamber_pressure, lim)
    _same(chamber.bulk_modulus_pa, bulk)


def test_valve_functions():
    rng = random.Random(137)
    v = BASE.valve
    xs = [rng.choice((rng.uniform(-12.0, 12.0), 0.0, -0.0, 10.0, -10.0, 1e-300)) for _ in range(2000)]
    _same(valve.saturate, [(x, 10.0) for x in xs])
    _same(valve.valve_edges, [(x, 2e7, 3e5, v.c_p1, v.c_n1, v.c_p2, v.c_n2) for x in xs])
    _same(valve.pressure_drop_function, [(rng.uniform(-2e7, 2e7),) for _ in range(500)] + [(0.0,), (-0.0,)])
    _same(valve.edge_leakage_flow, [(rng.uniform(-1e5, 2.3e7), 2e7, 3e5, 2e-13) for _ in range(500)])
    table = np.array(step_table(BASE, 0.0005, 8))
    _same(valve.advance_spool, [(table[rng.randint(1, 8)], rng.uniform(-10, 10), rng.uniform(-3e3, 3e3),
                                 rng.uniform(-10, 10)) for _ in range(1000)])


def test_friction_functions():
    rng = random.Random(139)
    fv = np.array(friction.friction_vector(BASE.friction))
    z_ss = BASE.friction.z_ss_m
    samples = []
    for _ in range(3000):
        z = rng.choice((rng.uniform(-2.0, 2.0) * z_ss, 0.0, z_ss, -z_ss))
        y = rng.choice((rng.uniform(-1.0, 1.0) * z_ss, 0.0, z_ss, -z_ss))
        xdot = rng.choice((rng.uniform(-0.4, 0.4), 0.0, -0.0, rng.uniform(-1e-6, 1e-6)))
        samples.append((z, y, xdot, abs(rng.gauss(0.0, 3e-3))))
    _same(friction.sliding_friction_n, [(fv, z, xd) for z, _, xd, _ in samples])
    _same(friction.presliding_contact_force_n, [(fv, y) for _, y, _, _ in samples])
    _same(friction.plant_friction_n, [(fv, z, y, xd, xf) for z, y, xd, xf in samples])
    _same(friction.switching_function, [(xf, 500.0) for *_, xf in samples])
    _same(friction.bristle_shape, [(z, z_ss) for z, *_ in samples])
    _same(friction.monotonic_phi, [(rng.uniform(-5e3, 5e3), 1.0) for _ in range(500)])
    _same(friction.bristle_deflection_after, [(z, xd * 1e-3 / z_ss, z_ss) for z, _, xd, _ in samples])
    _same(friction.filtered_speed_after, [(xf, xd, math.exp(-10.0 * 1e-3)) for *_, xd, xf in samples])
    _same(friction.presliding_deflection_after, [(y, xd * 1e-3, z_ss) for _, y, xd, _ in samples])


def _variants() -> dict[str, HydraulicsParams]:
    return {
        "thesis": BASE,
        "no spool dynamics": R(BASE, valve=R(BASE.valve, spool_dynamics=False)),
        "leakage": R(BASE, valve=R(BASE.valve, valve_leakage_m3_per_s_pa=2e-13),
                     cylinder=R(BASE.cylinder, piston_leakage_m3_per_s_pa=1e-13)),
        "pump limit": R(BASE, supply=R(BASE.supply, pump_flow_limit_m3_per_s=2e-5)),  # binds
        "entrained air": R(BASE, fluid=R(BASE.fluid, entrained_air_fraction=0.005)),
    }


@pytest.mark.parametrize("name", list(_variants()))
def test_actuator_update_is_bit_identical(name):
    """3000 random steps of :func:`actuator_update`: the whole state vector, compiled against interpreted."""
    params = _variants()[name]
    min_sub = 4 if name == "entrained air" else 1
    prm = actuator_vector(params, 1.0, 8, min_sub)
    fv = friction.friction_vector(params.friction)
    fast = jit(actuator_update)
    tables = {dt: step_table(params, dt, 8) for dt in (0.0005, 0.00025, 0.002)}
    arrays = {dt: np.array(t) for dt, t in tables.items()}
    prm_a, fv_a = np.array(prm), np.array(fv)
    rng = random.Random(12)
    lo, hi = params.fluid.cavitation_pressure_pa, params.supply.relief_pressure_pa
    stroke = params.cylinder.stroke_m
    hs_py = [0.0] * len(HS_FIELDS)
    seen = {"saturated": 0, "end stop": 0, "cavitation": 0, "relief": 0, "sub-steps": 0, "pump limit": 0}
    for k in range(3000):
        if k % 150 == 0:  # a fresh state now and then: every branch of the chamber solution
            hs_py[:7] = (rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(-10.0, 10.0), rng.uniform(-2e3, 2e3),
                         rng.uniform(-1e-4, 1e-4), rng.uniform(0.0, 0.3), rng.uniform(-1e-4, 1e-4))
        hs_c = np.array(hs_py, dtype=float)
        u = rng.choice((rng.uniform(-12.0, 12.0), 0.0, rng.uniform(-1e-3, 1e-3), 10.0, -10.0, 25.0))
        x = rng.choice((rng.uniform(-0.01, stroke + 0.01), 0.0, stroke, -0.002, stroke + 0.002))
        xdot = rng.choice((rng.uniform(-0.4, 0.4), 0.0, -0.0, 3.0, -3.0))
        dt = rng.choice((0.0005, 0.00025, 0.002))
        before = list(hs_py)
        f_py = actuator_update(prm, fv, tables[dt], hs_py, u, x, xdot, dt)
        f_c = fast(prm_a, fv_a, arrays[dt], hs_c, u, x, xdot, dt)
        assert _bits([f_c]) == _bits([f_py]), (name, k)
        assert _bits(hs_c.tolist()) == _bits([float(v) for v in hs_py]), (name, k)
        seen["saturated"] += abs(u) > 10.0
        seen["end stop"] += not 0.0 < x + xdot * dt < stroke
        seen["cavitation"] += hs_py[14] > before[14] or hs_py[15] > before[15]
        seen["relief"] += hs_py[14] < before[14] or hs_py[15] < before[15]
        seen["sub-steps"] += hs_py[17] > 1
        seen["pump limit"] += hs_py[16] < params.supply.supply_pressure_pa
    assert all(seen[key] > 10 for key in ("saturated", "end stop", "cavitation", "relief")), seen
    assert (seen["sub-steps"] > 10) == (name != "no spool dynamics"), seen
    assert (seen["pump limit"] > 10) == (name == "pump limit"), seen


def test_actuator_runs_are_bit_identical_and_compiled_by_default():
    rng = np.random.default_rng(3)
    fast, slow = HydraulicActuator(p_a_pa=5e6, p_b_pa=4e6), HydraulicActuator(p_a_pa=5e6, p_b_pa=4e6, compiled=False)
    assert fast.compiled and not slow.compiled
    x = 0.15
    for u in np.concatenate([rng.uniform(-10, 10, 500), np.zeros(500), np.full(500, 0.3)]):
        xdot = 0.02 * float(u)
        f1, f2 = fast.step(float(u), x, xdot, 0.0005), slow.step(float(u), x, xdot, 0.0005)
        assert f1 == f2 and type(f1) is type(f2) is float
        x += xdot * 0.0005
    for name in HS_FIELDS:
        a, b = getattr(fast, name), getattr(slow, name)
        assert a == b and type(a) is type(b), name
    step_fast, step_slow = make_step_function(compiled=True), make_step_function(compiled=False)
    assert step_fast(fast.state, 1.0, 0.1, 0.01, 0.0005) == step_slow(fast.state, 1.0, 0.1, 0.01, 0.0005)


def test_bad_arguments_raise():
    for compiled in (True, False):
        act = HydraulicActuator(compiled=compiled)
        with pytest.raises(ValueError, match="dt > 0"):
            act.step(1.0, 0.1, 0.0, 0.0)
        with pytest.raises(ValueError, match="non-NaN u"):
            act.step(float("nan"), 0.1, 0.0, 0.0005)
        with pytest.raises(ValueError, match="finite x"):
            make_step_function(compiled=compiled)((0.0,) * 7, 1.0, math.inf, 0.0, 0.0005)
    with pytest.raises(ValueError, match="compiled must be"):
        HydraulicActuator(compiled="yes")


def test_entrained_air_runs_compiled():
    airy = R(BASE, fluid=R(BASE.fluid, entrained_air_fraction=0.005))
    assert HydraulicActuator(airy).compiled
    assert HydraulicActuator(airy, compiled=True).compiled


def test_a_closed_loop_run_is_bit_identical(monkeypatch):
    """measurement 1 with VDC, 0.3 s: the whole log with the compiled and the interpreted hydraulics."""
    from scenarios.runner import RunConfig, run

    logs = {}
    original = actuator._select_core
    for mode in (True, False):
        monkeypatch.setattr(actuator, "_select_core", lambda *a, _m=mode: original(*a[:4], _m))
        logs[mode] = run(RunConfig("measurement1", duration_s=0.3, write=False, record=False)).log
    np.testing.assert_array_equal(logs[True].truth, logs[False].truth)
    for key, values in logs[False].controller.items():
        np.testing.assert_array_equal(logs[True].controller[key], values, err_msg=key)


def test_the_cache_stamp_covers_every_source_compiled_in():
    """numba checks only the compiled function's own file; jit() stamps its cache with all of them."""
    here = ROOT / "hydraulics"
    assert set(kernel_sources(actuator_update)) == {str(here / f) for f in (
        "actuator.py", "chamber.py", "friction.py", "valve.py")}
    stamp = jit(actuator_update)._cache._cache_file._source_stamp
    assert isinstance(stamp, tuple) and len(stamp) == 2
    # the constants numba freezes in, wherever they are defined (ATMOSPHERIC_PRESSURE_PA: hydraulics/params.py)
    assert any("bulk_modulus_pa:ATMOSPHERIC_PRESSURE_PA=101325.0" in c for c in frozen_constants(actuator_update))


_PROBE = """
import sys
sys.path.insert(0, {root!r})
sys.path.insert(0, {tmp!r})
from hydraulics.compiled import jit
import probe_a
print(jit(probe_a.f)(2.0))
"""


def test_an_edited_callee_or_constant_recompiles(tmp_path):
    """A cached kernel whose callee (another file) or a constant it reads (a third file) changes is recompiled."""
    head = "from hydraulics.compiled import jitable\n"
    (tmp_path / "probe_c.py").write_text("K = 1.0\n")
    (tmp_path / "probe_b.py").write_text(head + "from probe_c import K\n\n@jitable\ndef g(x):\n    return x + K\n")
    (tmp_path / "probe_a.py").write_text(head + "from probe_b import g\n\n@jitable\ndef f(x):\n    return 2.0 * g(x)\n")
    script = _PROBE.format(root=str(ROOT), tmp=str(tmp_path))
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "NUMBA_DISABLE_JIT")}
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # an edit within the same second must not meet a stale .pyc

    def run() -> str:
        return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True,
                              env=env).stdout.strip()

    assert run() == "6.0"
    assert run() == "6.0"  # from the cache
    assert list((tmp_path / "__pycache__").glob("probe_a.f-*.nbi"))
    (tmp_path / "probe_b.py").write_text(head + "from probe_c import K\n\n@jitable\ndef g(x):\n    return x + 2 * K\n")
    assert run() == "8.0"
    (tmp_path / "probe_c.py").write_text("K = 3.0\n")
    assert run() == "16.0"


def test_without_numba_the_same_floats(tmp_path):
    """numba hidden (import fails): everything interpreted, the same results as compiled here."""
    script = textwrap.dedent(f"""
        import sys
        sys.modules["numba"] = None  # import numba -> ImportError
        sys.path.insert(0, {str(ROOT)!r})
        from hydraulics import HydraulicActuator
        from hydraulics.compiled import available
        assert not available()
        act = HydraulicActuator(p_a_pa=5e6, p_b_pa=4e6)
        assert not act.compiled
        x = 0.15
        for k in range(300):
            u = 12.0 * ((k * 7919) % 200 - 100) / 100.0
            act.step(u, x, 0.002 * u, 0.0005)
            x += 0.002 * u * 0.0005
        print(repr(act.state + (act.force_output_n,)))
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    act = HydraulicActuator(p_a_pa=5e6, p_b_pa=4e6)
    assert act.compiled
    x = 0.15
    for k in range(300):
        u = 12.0 * ((k * 7919) % 200 - 100) / 100.0
        act.step(u, x, 0.002 * u, 0.0005)
        x += 0.002 * u * 0.0005
    assert out.strip() == repr(act.state + (act.force_output_n,))
