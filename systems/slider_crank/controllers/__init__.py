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

from dataclasses import dataclass

from systems.slider_crank.params import CONTROL_PERIOD_S


@dataclass(frozen=True)
class VSCSettings:
    """What a run may change of the VSC laws; the gain rows are the paper's per scenario (Sec. 4.2).

    Attributes
    ----------
    boundary : float
        Δ of eq. 32 (0.5).
    kappa : float
        κ of eq. 28 (0.3), in (0, 1).
    """

    boundary: float = 0.5
    kappa: float = 0.3

    def __post_init__(self) -> None:
        if not (isinstance(self.boundary, (int, float)) and self.boundary > 0):
            raise ValueError(f"boundary must be > 0, got {self.boundary!r}")
        if not (isinstance(self.kappa, (int, float)) and 0 < self.kappa < 1):
            raise ValueError(f"kappa must be in (0, 1), got {self.kappa!r}")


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


def settings(controller: str, gains: str | None = None) -> VSCSettings:
    """The paper's Δ and κ (each VSC scenario takes the paper's gain rows for its law, Sec. 4.2.1, 4.2.2)."""
    if controller != "vsc":
        raise ValueError(f"the slider-crank has one controller, 'vsc'; got {controller!r}")
    if gains not in (None, "paper"):
        raise ValueError(f"unknown gain set {gains!r}; known: paper")
    return VSCSettings()
