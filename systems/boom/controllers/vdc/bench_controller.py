"""Per-step timing of :meth:`systems.boom.controllers.vdc.controller.VDCController.step` (µs), printed as JSON.

Run ``python -m systems.boom.controllers.vdc.bench_controller [--steps N] [--conditioning thesis|regularised]
[--observer rigid|boom|load] [--gains thesis|tuned] [--adapt] [--compiled]``.
The controller follows a cubic path with a sine on top, on synthetic
measurements (quantised encoder following the reference with a lag, noisy
gyros and pressures), so every branch of the hot path runs.  Each
``step`` call is timed with ``time.perf_counter_ns``; the report gives the
mean, median, 99th percentile and maximum after a warm-up.  With
``--observer rigid`` (default) the tip observer is the zero stand-in, i.e. the
figure is the controller's own cost; ``--observer boom`` includes
:class:`systems.boom.controllers.vdc.observer.BoomObserver`, ``--observer load`` the
accelerometer load estimate around it
(:class:`systems.boom.controllers.vdc.observer.load.LoadAwareObserver`, what ``--adapt`` runs
on the scenarios).  ``--adapt``: the adaptive controller (every sample's drives and
projection; the load estimate's block closes every 100 samples are in the timings).
``--compiled`` times the sample compiled by numba (``VDCController(compiled=True)``,
:mod:`vdc.jit`) instead of the same function as Python.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time

import numpy as np

from hydraulics.params import HydraulicsParams
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
from systems.boom.params.constants import ENCODER_RESOLUTION_RAD, SAMPLE_TIME_S
from fem.constants import GRAVITY_M_S2
from systems.boom.controllers.vdc.controller import RigidTipObserver, VDCController
from systems.boom.measurements import Measurements
from vdc.trajectory import CubicPath, Sine, Trajectory

_ENC = ENCODER_RESOLUTION_RAD


def _measurements(n: int, traj: Trajectory, h: float, seed: int = 1) -> list[Measurements]:
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        t = k * h
        th, thd, _ = traj.evaluate(t - 0.1)
        gyro = tuple(float(thd + 3e-3 * rng.standard_normal()) for _ in range(3))
        acc = tuple((float(GRAVITY_M_S2 * math.sin(th)), float(GRAVITY_M_S2 * math.cos(th))) for _ in range(3))
        p_a, p_b, p_s = (float(v) for v in np.array([60e5, 20e5, 200e5]) + 2.5e4 * rng.standard_normal(3))
        out.append(Measurements(t, _ENC * round(th / _ENC), gyro, acc, p_a, p_b, p_s, 0.0))
    return out


def run(*, steps: int = 20000, warmup: int = 1000, conditioning: str = "thesis",
        observer: str = "rigid", gains: str = "thesis", compiled: bool = False,
        adapt: bool = False) -> dict[str, object]:
    """Time ``steps`` controller steps; returns the statistics (µs) and the setup."""
    if steps < 10 or warmup < 0:
        raise ValueError(f"need steps >= 10 and warmup >= 0, got {steps!r}, {warmup!r}")
    h = SAMPLE_TIME_S
    traj = Trajectory(CubicPath.from_degrees(22.68, 50.0, 1.0, 11.0), Sine(math.radians(2.0), 1.0, 12.0))
    boom, geom = BoomParams(), ClosedChainGeometry()
    if observer == "boom":
        from systems.boom.controllers.vdc.observer import BoomObserver

        obs = BoomObserver.from_params(boom, geom)
    elif observer == "load":
        from systems.boom.controllers.vdc.observer.load import LoadAwareObserver

        obs = LoadAwareObserver.from_params(boom, geom, sample_time_s=h)
    elif observer == "rigid":
        obs = RigidTipObserver()
    else:
        raise ValueError(f"observer must be 'rigid', 'boom' or 'load', got {observer!r}")
    ctrl = VDCController(boom, geom, ClosedChainBodies(), HydraulicsParams(), gains, traj, obs,
                         sample_time_s=h, conditioning=conditioning, compiled=compiled, adapt=adapt)
    meas = _measurements(steps + warmup, traj, h)
    ctrl.reset(meas[0])
    clock = time.perf_counter_ns
    dts = np.empty(steps)
    step = ctrl.step
    u_min = math.inf
    u_max = -math.inf
    for k, m in enumerate(meas):
        t0 = clock()
        (u,) = step(m.t_s, m)  # the command tuple (valve voltage)
        dt = clock() - t0
        if k >= warmup:
            dts[k - warmup] = dt
        u_min = min(u_min, u)
        u_max = max(u_max, u)
    us = dts * 1e-3
    return {
        "step_us_mean": round(float(us.mean()), 2),
        "step_us_median": round(float(np.median(us)), 2),
        "step_us_p99": round(float(np.percentile(us, 99)), 2),
        "step_us_max": round(float(us.max()), 2),
        "steps": steps,
        "warmup": warmup,
        "conditioning": conditioning,
        "observer": observer,
        "gains": gains,
        "adapt": adapt,
        "compiled": ctrl.compiled,
        "u_range_v": [round(u_min, 3), round(u_max, 3)],
        "record_keys": len(ctrl.record),
        "python": sys.version.split()[0],
        "machine": platform.machine(),
        "target_mean_us": 200.0,
    }


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--warmup", type=int, default=1000)
    p.add_argument("--conditioning", default="thesis")
    p.add_argument("--observer", default="rigid", choices=("rigid", "boom", "load"))
    p.add_argument("--gains", default="thesis", choices=("thesis", "tuned"))
    p.add_argument("--adapt", action="store_true", help="the adaptive controller")
    p.add_argument("--compiled", action="store_true", help="time the sample compiled by numba")
    a = p.parse_args(argv)
    print(json.dumps(run(steps=a.steps, warmup=a.warmup, conditioning=a.conditioning, observer=a.observer,
                         gains=a.gains, compiled=a.compiled, adapt=a.adapt), indent=2))


if __name__ == "__main__":
    main()
