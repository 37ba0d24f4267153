"""The cart-arm's controllers as run settings: feedback linearisation (``fl``) and PD (``pd``).

``fl`` is seed 004's controller: the feedback linearisation of eq. 17-24
with the robust eigenstructure-assigned output feedback of eq. 26
(:mod:`control.cart_arm_fl`, designed by :func:`control.cart_arm_design.design_fl`
to the pole targets of Table 1/2, modal-velocity gains zeroed).  ``pd`` is
the baseline: a decoupled PD per motor on the potentiometers and
tachometers.  The settings are values, so a sweep passes its own targets.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from control.eigenstructure import PoleTargets
from params.cart_arm import CartArmParams


@dataclass(frozen=True)
class FLSettings:
    """Design and options of the FL controller.

    Attributes
    ----------
    targets : control.eigenstructure.PoleTargets or None
        Closed-loop pole targets; ``None``: the paper's (Table 1/2).
    modal_rate : {"none", "filtered"}
        Modal rates for the FL terms: zero (default), or a filtered
        derivative of the strain-gauge estimate — that derivative feeds the
        higher modes the gauges see back through the FL terms and makes the
        articulated loop limit-cycle at the voltage limits.
    saturation : {"clip", "scale"}
        Keep E_a inside the voltage limits by clipping each motor (default)
        or by shrinking U along its direction (measured: one-arm maneuver
        settles later, 13.8 s vs 11.5 s; the articulated ones fail either way).
    feedback_linearization : bool
        False: the output feedback alone (E_a = U), for comparison.
    name : str
        Label in ``metrics.json``.
    trajectory_s : float, "auto" or None
        Length T (s) of the minimum-jerk reference from the maneuver's
        start to the origin (:class:`control.cart_arm_fl.ReferenceTrajectory`,
        with the eq. 22 feed-forward); ``"auto"``: :data:`AUTO_TRAJECTORY_S`
        (3 s one arm, 6 s articulated); None: the paper's step regulation
        (E_a = −G[ξ; ξ̇] from the start state, which saturates the motors), the
        default: the trajectory as built (7th order, quasi-static arm
        deflection in the reference) has not yet shortened the settling.
        Only where the start is known (the maneuvers); the ``eig`` cases
        regulate at the origin.
    """

    targets: PoleTargets | None = None
    modal_rate: str = "none"
    feedback_linearization: bool = True
    saturation: str = "clip"
    name: str = "paper"
    trajectory_s: float | str | None = None


@dataclass(frozen=True)
class PDSettings:
    """The PD baseline: slow rigid poles at the targets' (``None``: the paper's).

    ``trajectory_s`` as in :class:`FLSettings` (the same reference, tracked
    without feed-forward).
    """

    targets: PoleTargets | None = None
    name: str = "paper"
    trajectory_s: float | str | None = None


AUTO_TRAJECTORY_S = {False: 3.0, True: 6.0}
"""``trajectory_s="auto"``: reference length (s) for one arm (False) and articulated (True)."""


def _reference(settings: Any, params: CartArmParams, start: tuple[float, ...] | None):
    from control.cart_arm_fl import ReferenceTrajectory

    t = settings.trajectory_s
    if t == "auto":
        t = AUTO_TRAJECTORY_S[bool(params.articulated)]
    if t is None or start is None:
        return (0.0, 0.0, 0.0)
    if isinstance(t, str) or not t > 0.0:
        raise ValueError(f"trajectory_s must be > 0, 'auto' or None, got {t!r}")
    return ReferenceTrajectory(float(t), target=(0.0, 0.0, 0.0), start=tuple(float(v) for v in start))


def default_settings(controller: str, gains: str | None = None):
    """Settings of ``controller`` (``fl`` or ``pd``); ``gains`` may only be ``paper``."""
    if gains not in (None, "paper"):
        raise ValueError(f"the cart-arm controllers have one gain set, 'paper'; got {gains!r}")
    if controller == "fl":
        return FLSettings()
    if controller == "pd":
        return PDSettings()
    raise ValueError(f"the cart-arm has no controller {controller!r}; known: fl, pd")


def make_controller(controller: str, params: CartArmParams, settings: Any, *, sample_time_s: float,
                    start: tuple[float, ...] | None = None):
    """(controller, info for metrics.json) of ``controller`` designed for ``params``.

    ``start``: the maneuver's (y m, θ1 rad[, θ2 rad]) at rest, where the
    reference trajectory begins (None: regulation to the origin).
    """
    from control.cart_arm_fl import CartArmFLController, CartArmPDController

    if controller == "fl":
        if not isinstance(settings, FLSettings):
            raise ValueError(f"the fl controller takes FLSettings, got {type(settings).__name__}")
        ctrl = CartArmFLController.from_params(
            params, sample_time_s=sample_time_s, targets=settings.targets, modal_rate=settings.modal_rate,
            feedback_linearization=settings.feedback_linearization, saturation=settings.saturation,
            reference=_reference(settings, params, start),
        )
        d = ctrl.design
        info = {"gains": settings.name, "design_frequency_error": float(d.frequency_error),
                "design_damping_error": float(d.damping_error), "trajectory_s": _info_t(settings, params, start)}
        return ctrl, info
    if controller == "pd":
        if not isinstance(settings, PDSettings):
            raise ValueError(f"the pd controller takes PDSettings, got {type(settings).__name__}")
        ctrl = CartArmPDController.from_params(params, sample_time_s=sample_time_s, targets=settings.targets,
                                               reference=_reference(settings, params, start))
        return ctrl, {"gains": settings.name, "trajectory_s": _info_t(settings, params, start)}
    raise ValueError(f"the cart-arm has no controller {controller!r}; known: fl, pd")


def _info_t(settings: Any, params: CartArmParams, start: tuple[float, ...] | None) -> float | None:
    ref = _reference(settings, params, start)
    return None if isinstance(ref, tuple) else float(ref.duration_s)
