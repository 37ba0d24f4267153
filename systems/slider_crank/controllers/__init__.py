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
    mapping : str
        How the printed rows over [θ h f g Ψ] enter the one-mode law
        (:data:`systems.slider_crank.controllers.vsc.MAPPINGS`): ``"paper"``
        (C1 = C_j, C2 = C_i, g's entry C_g + π C_Ψ), ``"swapped"`` (C1 = C_i,
        C2 = C_j), ``"no_psi"`` (C_g alone), ``"flipped"`` (the rod entries'
        sign reversed).  The alternatives exist for the study of why the
        deflection is not reduced (``docs/slider_crank.md``).
    rod_gain_scale : float
        Factor on the rod's (g) entries of both rows (1: the paper's), to
        measure what a heavier rod weight in S does.
    """

    boundary: float = 0.5
    kappa: float = 0.3
    mapping: str = "paper"
    rod_gain_scale: float = 1.0

    def __post_init__(self) -> None:
        if not (isinstance(self.boundary, (int, float)) and self.boundary > 0):
            raise ValueError(f"boundary must be > 0, got {self.boundary!r}")
        if not (isinstance(self.kappa, (int, float)) and 0 < self.kappa < 1):
            raise ValueError(f"kappa must be in (0, 1), got {self.kappa!r}")
        from systems.slider_crank.controllers.vsc import MAPPINGS

        if self.mapping not in MAPPINGS:
            raise ValueError(f"mapping must be one of {', '.join(MAPPINGS)}, got {self.mapping!r}")
        if not (isinstance(self.rod_gain_scale, (int, float)) and not isinstance(self.rod_gain_scale, bool)
                and abs(self.rod_gain_scale) <= 1e4):
            raise ValueError(f"rod_gain_scale must be a number in [-1e4, 1e4], got {self.rod_gain_scale!r}")


class ReferenceRecorder:
    """Records θ_d, θ̇_d of a trajectory ``t_s -> (θ, θ̇, θ̈)``; commands the constant i_q* = ``command_a`` (A).

    The prescribed drive ignores the command; the constant-current drive of
    ``slider-crank-constant-speed`` (``drive=constant_current``) applies it.
    """

    sample_time_s = CONTROL_PERIOD_S

    def __init__(self, trajectory, command_a: float = 0.0) -> None:
        self.trajectory = trajectory
        self.command_a = float(command_a)
        self.record: dict[str, float] = {}

    def reset(self, meas) -> None:
        """Nothing to reset."""

    def step(self, t_s: float, meas) -> tuple[float]:
        th, w, _ = self.trajectory(t_s)
        self.record = {"theta_ref": th, "theta_dot_ref": w}
        return (self.command_a,)


def settings(controller: str, gains: str | None = None) -> VSCSettings:
    """The paper's Δ and κ (each VSC scenario takes the paper's gain rows for its law, Sec. 4.2.1, 4.2.2)."""
    if controller != "vsc":
        raise ValueError(f"the slider-crank has one controller, 'vsc'; got {controller!r}")
    if gains not in (None, "paper"):
        raise ValueError(f"unknown gain set {gains!r}; known: paper")
    return VSCSettings()
