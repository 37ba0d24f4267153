"""Per-call timing of the VDC foundation primitives (µs), printed as JSON.

Run ``python -m systems.boom.controllers.vdc.bench_foundations [--repeat N] [--number M]``.  Each figure
is the best of ``repeat`` timeit runs of ``number`` calls (Python call
overhead included), i.e. what one call costs inside the controller step.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import timeit

from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.params.rigid import ClosedChainBodies
from vdc import planar
from vdc.filters import DerivativeFilter, GMAFilter
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics
from vdc.trajectory import CubicPath, Sine, Trajectory


def _cases() -> dict[str, object]:
    kin = ClosedChainKinematics()
    theta = math.radians(35.0)
    st = kin.state(theta)
    tr = kin.transforms(st)
    t = planar.planar_transform(0.3, 0.2, -0.1)
    v = (0.1, -0.2, 0.3)
    f = (10.0, -20.0, 3.0)
    th = planar.theta_vector(ClosedChainBodies().boom_link)
    ga = planar.gravity_in_frame(0.4)
    d = DerivativeFilter(SAMPLE_TIME_S, initial=0.0)
    g = GMAFilter(alpha=0.04, initial=0.0)
    traj = Trajectory(CubicPath.from_degrees(22.68, 50.0, 1.0, 4.0), Sine(0.01, 1.0, 2.0))
    return {
        "planar.transform_force": lambda: planar.transform_force(t, f),
        "planar.transform_velocity": lambda: planar.transform_velocity(t, v),
        "planar.compose": lambda: planar.compose(t, t),
        "planar.regressor_product": lambda: planar.regressor_product(v, 0.3, v, ga, th),
        "planar.regressor": lambda: planar.regressor(v, 0.3, v, ga),
        "planar.virtual_power_flow": lambda: planar.virtual_power_flow(v, v, f, f),
        "planar.gravity_in_frame": lambda: planar.gravity_in_frame(0.4),
        "kinematics.state": lambda: kin.state(theta),
        "kinematics.joint_rates": lambda: kin.joint_rates(st, 0.2),
        "kinematics.frame_velocities": lambda: kin.frame_velocities(st, 0.2),
        "kinematics.frame_accelerations": lambda: kin.frame_accelerations(st, 0.2, 0.21, 0.5),
        "kinematics.transforms": lambda: kin.transforms(st),
        "kinematics.frame_angles": lambda: kin.frame_angles(st),
        "kinematics.theta_from_stroke": lambda: kin.theta_from_stroke(0.1, 0.01),
        "filters.DerivativeFilter.update": lambda: d.update(0.5),
        "filters.GMAFilter.update": lambda: g.update(0.5),
        "trajectory.Trajectory.evaluate": lambda: traj.evaluate(2.5),
        "_baseline.empty_lambda": lambda: None,
        "_ref.force_chain_via_transforms": lambda: planar.transform_force(
            tr.b1_b11, planar.transform_force(tr.b11_t1, f)
        ),
    }


def run(*, repeat: int = 7, number: int = 20000) -> dict[str, object]:
    """Time every case; returns ``{"us_per_call": {...}, ...}``."""
    if repeat < 1 or number < 1:
        raise ValueError(f"repeat and number must be >= 1, got repeat={repeat!r}, number={number!r}")
    out = {}
    for name, fn in _cases().items():
        best = min(timeit.repeat(fn, repeat=repeat, number=number))
        out[name] = round(best / number * 1e6, 3)
    return {
        "us_per_call": out,
        "repeat": repeat,
        "number": number,
        "python": sys.version.split()[0],
        "machine": platform.machine(),
        "note": "best-of-repeat mean per call, lambda call overhead included (see _baseline)",
    }


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--number", type=int, default=20000)
    a = p.parse_args(argv)
    print(json.dumps(run(repeat=a.repeat, number=a.number), indent=2))


if __name__ == "__main__":
    main()
