"""The slider-crank's controllers (no MuJoCo): the open-loop drive of the prescribed-motion runs.

``open-loop``: the paper's Sec. 4.1 cases prescribe the crank's motion; the
plant's servo follows the trajectory and this controller only records the
reference (its command, i_q* = 0, is ignored by the prescribed drive).
The VSC controllers of Sec. 3 (eqs. 28, 30, 31) are not implemented yet.
"""

from __future__ import annotations

from systems.slider_crank.params import CONTROL_PERIOD_S


class ReferenceRecorder:
    """Records θ_d, θ̇_d of a trajectory ``t_s -> (θ, θ̇, θ̈)``; commands i_q* = 0."""

    sample_time_s = CONTROL_PERIOD_S

    def __init__(self, trajectory) -> None:
        self.trajectory = trajectory
        self.record: dict[str, float] = {}

    def reset(self, meas) -> None:
        """Nothing to reset."""

    def step(self, t_s: float, meas) -> tuple[float]:
        th, w, _ = self.trajectory(t_s)
        self.record = {"theta_ref": th, "theta_dot_ref": w}
        return (0.0,)


def settings(controller: str, gains: str | None = None) -> None:
    """The open-loop drive has no settings."""
    if controller != "open-loop":
        raise ValueError(f"the slider-crank has one controller, 'open-loop'; got {controller!r}")
    if gains is not None:
        raise ValueError(f"the open-loop drive has no gain sets; got {gains!r}")
    return None
