"""The slider-crank's controllers (no MuJoCo).

``vsc`` (:mod:`systems.slider_crank.controllers.vsc`): the reaching-law VSC of
Sec. 3 on the one-mode model (:mod:`systems.slider_crank.controllers.one_mode`),
eq. 30 for the speed scenario and eq. 31 for the tracking scenario, each
with the paper's gains (the scenario picks them).  The open-loop scenarios
of Sec. 4.1 prescribe the crank's motion instead: the plant's servo follows
the trajectory and :class:`ReferenceRecorder` only records the reference
(its command, i_q* = 0, is ignored by the prescribed drive).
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
    """No run-time settings: each VSC scenario uses the paper's gains for its law (Sec. 4.2.1, 4.2.2)."""
    if controller != "vsc":
        raise ValueError(f"the slider-crank has one controller, 'vsc'; got {controller!r}")
    if gains not in (None, "paper"):
        raise ValueError(f"unknown gain set {gains!r}; known: paper")
    return None
