"""Step integrator against scipy's Radau (rtol 1e-9) on the same model and inputs.

Metric: max over all physics steps of |p_step - p_Radau| (both chambers), relative to p_s.
Measured (MuJoCo-free, deterministic) and the tolerance of each case (about twice the measured):

==========================================  =========  =========
case                                        measured   tolerance
==========================================  =========  =========
bang-bang ±10 V, 1 ms, spool dynamics       7.08e-4    1.5e-3
bang-bang ±10 V, 2 ms, spool dynamics       7.70e-4    1.5e-3
bang-bang ±10 V, 2 ms, no spool dynamics    2.95e-6    1e-5
slow sine, 2 ms                             3.21e-5    1e-4
entrained air 0.5 %, bang-bang, 1 ms        1.48e-3    3e-3
==========================================  =========  =========

The inputs follow the coupling contract: command held and x linear over each step.  The
reference (``hydraulics.reference``) integrates the continuous equations with nothing frozen
(spool, volumes, limits); it needs a 0.01 bar laminar transition at Δp = 0 for a finite
Jacobian, which alone moves the solution by ~1e-5 of p_s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydraulics import FluidParams, HydraulicActuator, HydraulicsParams, ValveParams
from hydraulics.reference import simulate_reference



def _bang_bang(dt, t_end, phase_rad):
    """±10 V square wave with a 1 s period; the piston sweeps 2 mm .. 298 mm (0.93 m/s peak).

    phase > 0: the valve reverses before the piston (it brakes it); phase < 0: after
    it (the load drives the piston against the valve: cavitation and the relief valve).
    """
    n = int(round(t_end / dt))
    w = 2.0 * math.pi
    t = np.arange(n) * dt
    x = 0.15 - 0.148 * np.cos(w * t)
    xdot = 0.148 * w * np.sin(w * t)
    u = 10.0 * np.where(np.sin(w * t + phase_rad) >= 0.0, 1.0, -1.0)
    return u.tolist(), x.tolist(), xdot.tolist()


def _slow_sine(dt, t_end):
    n = int(round(t_end / dt))
    t = np.arange(n) * dt
    w = math.pi
    return ((2.0 * np.sin(w * t)).tolist(), (0.15 - 0.04 * np.cos(w * t)).tolist(),
            (0.04 * w * np.sin(w * t)).tolist())


def _max_error(par, u, x, xdot, dt):
    p0 = (60e5, 60e5)
    act = HydraulicActuator(par, p_a_pa=p0[0], p_b_pa=p0[1])
    assert act.substeps == 0
    p = np.empty((len(u), 2))
    for k in range(len(u)):
        act.step(u[k], x[k], xdot[k], dt)
        p[k] = act.p_a_pa, act.p_b_pa
    ref = simulate_reference(par, u, x, xdot, dt, [p0[0], p0[1], 0.0, 0.0, 0.0, 0.0], rtol=1e-9)
    err = float(np.max(np.abs(p - ref[:, :2]))) / par.supply.supply_pressure_pa
    return err, p, act


@pytest.mark.parametrize("dt, phase, spool, tol", [
    (1e-3, 0.2, True, 1.5e-3),
    (2e-3, -0.6, True, 1.5e-3),
    (2e-3, -0.6, False, 1e-5),
])
def test_bang_bang_near_both_ends_against_radau(dt, phase, spool, tol, record_property):
    par = HydraulicsParams(valve=ValveParams(spool_dynamics=spool))
    u, x, xdot = _bang_bang(dt, 1.1, phase)
    assert min(x) < 0.003 and max(x) > 0.297
    err, p, act = _max_error(par, u, x, xdot, dt)
    record_property("max_pressure_error_rel_ps", err)
    print(f"bang-bang dt={dt} phase={phase} spool={spool}: max |Δp|/p_s = {err:.2e}")
    assert err <= tol
    if phase < 0:  # the demanding variant really reaches both pressure limits
        assert p.min() == par.fluid.cavitation_pressure_pa
        assert p.max() == par.supply.relief_pressure_pa


def test_slow_sine_against_radau(record_property):
    par = HydraulicsParams()
    dt = 2e-3
    u, x, xdot = _slow_sine(dt, 1.0)
    err, _, _ = _max_error(par, u, x, xdot, dt)
    record_property("max_pressure_error_rel_ps", err)
    print(f"slow sine dt={dt}: max |Δp|/p_s = {err:.2e}")
    assert err <= 1e-4


def test_entrained_air_bulk_modulus_against_radau(record_property):
    par = HydraulicsParams(fluid=FluidParams(entrained_air_fraction=0.005))
    dt = 1e-3
    u, x, xdot = _bang_bang(dt, 1.1, 0.2)
    err, _, _ = _max_error(par, u, x, xdot, dt)
    record_property("max_pressure_error_rel_ps", err)
    print(f"entrained air 0.5 %, dt={dt}: max |Δp|/p_s = {err:.2e}")
    assert err <= 3e-3
