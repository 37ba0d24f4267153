"""Per-sample cost of :class:`systems.boom.controllers.vdc.observer.BoomObserver` (µs), printed as JSON.

Run ``python -m systems.boom.controllers.vdc.bench_observer [--repeat N] [--number M]``.  Each figure
is the best of ``repeat`` timeit runs of ``number`` calls of ``update`` (Python
call overhead and building the :class:`ObserverEstimate` included), i.e. what
the observer adds to one 2 ms controller step.  The one-off design (FE model,
Riccati equation, matrix exponential) is timed separately.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import timeit

from systems.boom.params import BoomParams, ClosedChainGeometry
from systems.boom.measurements import Measurements
from systems.boom.controllers.vdc.observer import BoomObserver, ObserverConfig


def _configs() -> dict[str, ObserverConfig]:
    return {
        "default": ObserverConfig(),
        "accelerometers": ObserverConfig(use_accelerometers=True),
        "with_tip_load_estimation": ObserverConfig.with_tip_load_estimation(),
    }


def run(*, repeat: int = 7, number: int = 20000) -> dict[str, object]:
    """Time ``update`` for each configuration; returns a JSON-able dict."""
    if repeat < 1 or number < 1:
        raise ValueError(f"repeat and number must be >= 1, got repeat={repeat!r}, number={number!r}")
    boom, geometry = BoomParams(), ClosedChainGeometry()
    theta = math.radians(30.0)
    meas = Measurements(
        t_s=0.0,
        theta_rad=theta,
        gyro_rad_s=(0.01, 0.02, 0.03),
        accel_m_s2=((4.9, 8.5), (4.8, 8.6), (4.7, 8.6)),
        p_a_pa=0.0,
        p_b_pa=0.0,
        p_s_pa=0.0,
    )
    us, design_ms, states = {}, {}, {}
    for name, cfg in _configs().items():
        t0 = timeit.default_timer()
        obs = BoomObserver.from_params(boom, geometry, config=cfg)
        design_ms[name] = round((timeit.default_timer() - t0) * 1e3, 2)
        states[name] = obs.design.n_states
        obs.reset(meas)
        best = min(timeit.repeat(lambda: obs.update(meas), repeat=repeat, number=number))
        us[name] = round(best / number * 1e6, 3)
    return {
        "us_per_step": us,
        "design_ms": design_ms,
        "n_states": states,
        "repeat": repeat,
        "number": number,
        "python": sys.version.split()[0],
        "machine": platform.machine(),
    }


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--number", type=int, default=20000)
    a = p.parse_args(argv)
    print(json.dumps(run(repeat=a.repeat, number=a.number), indent=2))


if __name__ == "__main__":
    main()
