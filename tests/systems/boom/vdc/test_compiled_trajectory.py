"""The compiled trajectories and reference generator (:mod:`systems.boom.controllers.vdc.compiled._traj_kernel`) against the Python classes.

The kernels copy the Python arithmetic operation by operation, so the
check is equality of the floats (``==``), sample by sample, over whole
runs of the shipped paths (cubic, smooth of order 3/5/7), with and
without the sine, with and without the path inversion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from systems.boom.params import BoomParams, ClosedChainGeometry  # noqa: E402
from systems.boom.controllers.vdc.compiled._traj_kernel import path_derivatives, reference_step, trajectory_evaluate  # noqa: E402
from systems.boom.controllers.vdc.compiled.trajectory import pack_reference, pack_trajectory  # noqa: E402
from systems.boom.controllers.vdc.reference import FirstModeModel, GovernedTrajectory, ReferenceGenerator  # noqa: E402
from vdc.trajectory import CubicPath, Sine, SmoothPath, Trajectory  # noqa: E402

TIMES = [float(t) for t in np.arange(0.0, 16.0, 0.002)] + [1.0, 11.0, 12.0, 13.0]  # and the exact corners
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
def test_trajectory_bit_identical(path, sine):
    traj = Trajectory(PATHS[path], SINES[sine])
    tp = pack_trajectory(traj)
    for t in TIMES:
        assert path_derivatives(tp, t) == tuple(PATHS[path].derivatives(t, 5)), t
        assert trajectory_evaluate(tp, t) == traj.evaluate(t), t


@pytest.mark.parametrize("invert", [True, False])
@pytest.mark.parametrize("path", ["cubic", "smooth5", "smooth7"])
def test_reference_generator_bit_identical(path, invert):
    traj = Trajectory(PATHS[path], SINES["sine"])
    mode = FirstModeModel.from_boom(BoomParams(), ClosedChainGeometry(), damping_ratio=0.5)
    ref = ReferenceGenerator(traj, mode, sample_time_s=0.002, invert_path=invert)
    rp, rs = pack_reference(ref)
    tp = pack_trajectory(traj)
    for k, t in enumerate(TIMES[:8000]):
        assert reference_step(rp, rs, tp, t) == tuple(ref.step(t)), t
        if k == 3000:  # a pack taken mid-run continues identically
            rp, rs = pack_reference(ref)


def test_governed_trajectory_packs_the_governed_one():
    requested = Trajectory(PATHS["cubic"], SINES["sine"])
    governed = requested.with_sine_amplitude(math.radians(1.0))
    gt = GovernedTrajectory(requested, governed)
    tp = pack_trajectory(gt)
    for t in TIMES[::7]:
        assert trajectory_evaluate(tp, t) == governed.evaluate(t)
        assert trajectory_evaluate(pack_trajectory(gt.requested), t)[0] == gt.requested_position(t)


def test_other_trajectories_are_refused():
    class Custom:
        path = PATHS["cubic"]
        sine = None

    with pytest.raises(NotImplementedError, match="Custom"):
        pack_trajectory(Custom())
    with pytest.raises(NotImplementedError, match="path of type"):
        pack_trajectory(type("T", (), {"path": object(), "sine": None})())
