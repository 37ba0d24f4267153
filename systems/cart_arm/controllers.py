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
    modal_rate : {"filtered", "none"}
        Modal rates for the FL terms (filtered derivative of the strain-gauge
        estimate, or zero).
    feedback_linearization : bool
        False: the output feedback alone (E_a = U), for comparison.
    name : str
        Label in ``metrics.json``.
    """

    targets: PoleTargets | None = None
    modal_rate: str = "filtered"
    feedback_linearization: bool = True
    name: str = "paper"


@dataclass(frozen=True)
class PDSettings:
    """The PD baseline: slow rigid poles at the targets' (``None``: the paper's)."""

    targets: PoleTargets | None = None
    name: str = "paper"


def default_settings(controller: str, gains: str | None = None):
    """Settings of ``controller`` (``fl`` or ``pd``); ``gains`` may only be ``paper``."""
    if gains not in (None, "paper"):
        raise ValueError(f"the cart-arm controllers have one gain set, 'paper'; got {gains!r}")
    if controller == "fl":
        return FLSettings()
    if controller == "pd":
        return PDSettings()
    raise ValueError(f"the cart-arm has no controller {controller!r}; known: fl, pd")


def make_controller(controller: str, params: CartArmParams, settings: Any, *, sample_time_s: float):
    """(controller, info for metrics.json) of ``controller`` designed for ``params``."""
    from control.cart_arm_fl import CartArmFLController, CartArmPDController

    if controller == "fl":
        if not isinstance(settings, FLSettings):
            raise ValueError(f"the fl controller takes FLSettings, got {type(settings).__name__}")
        ctrl = CartArmFLController.from_params(
            params, sample_time_s=sample_time_s, targets=settings.targets, modal_rate=settings.modal_rate,
            feedback_linearization=settings.feedback_linearization,
        )
        d = ctrl.design
        info = {"gains": settings.name, "design_frequency_error": float(d.frequency_error),
                "design_damping_error": float(d.damping_error)}
        return ctrl, info
    if controller == "pd":
        if not isinstance(settings, PDSettings):
            raise ValueError(f"the pd controller takes PDSettings, got {type(settings).__name__}")
        ctrl = CartArmPDController.from_params(params, sample_time_s=sample_time_s, targets=settings.targets)
        return ctrl, {"gains": settings.name}
    raise ValueError(f"the cart-arm has no controller {controller!r}; known: fl, pd")
