"""The cart-arm's controllers as run settings: feedback linearisation (``fl``) and PD (``pd``).

``fl`` is seed 004's controller: the feedback linearisation of eq. 17-24
with the robust eigenstructure-assigned output feedback of eq. 26
(:mod:`systems.cart_arm.controllers.fl`, designed by :func:`systems.cart_arm.controllers.design.design_fl`
to the pole targets of Table 1/2, modal-velocity gains zeroed).  ``pd`` is
the baseline: a decoupled PD per motor on the potentiometers and
tachometers.  The settings are values, so a sweep passes its own targets.
"""

from __future__ import annotations

import functools

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from systems.cart_arm.controllers.eigenstructure import PoleTargets
from systems.cart_arm.params import CartArmParams


@dataclass(frozen=True)
class FLSettings:
    """Design and options of the FL controller.

    Attributes
    ----------
    targets : systems.cart_arm.controllers.eigenstructure.PoleTargets or None
        Closed-loop pole targets; ``None``: the paper's (Table 1/2).
    modal_rate : {"none", "filtered"}
        Modal rates for the FL terms: zero (default), or a filtered
        derivative of the strain-gauge estimate — that derivative feeds the
        higher modes the gauges see back through the FL terms and makes the
        articulated loop limit-cycle at the voltage limits.
    saturation : {"clip", "scale"}
        Keep E_a inside the voltage limits by clipping each motor (default)
        or by shrinking U along its direction (slower, measured:
        docs/cart_arm.md (controllers/__init__.py, "Saturation by scaling")).
    feedback_linearization : bool
        False: the output feedback alone (E_a = U), for comparison.
    name : str
        Label in ``metrics.json``.
    rigid_pole_scale : float
        Multiplies the rigid closed-loop pole targets (``targets``', or the
        paper's): one scalar gain a sweep or a tune can vary; 1 leaves the
        design as it is.
    """

    targets: PoleTargets | None = None
    modal_rate: str = "none"
    feedback_linearization: bool = True
    saturation: str = "clip"
    name: str = "paper"
    rigid_pole_scale: float = 1.0

    def __post_init__(self) -> None:
        _check_scale(self.rigid_pole_scale)


@dataclass(frozen=True)
class PDSettings:
    """The PD baseline: slow rigid poles at the targets' (``None``: the paper's) × ``rigid_pole_scale``."""

    targets: PoleTargets | None = None
    name: str = "paper"
    rigid_pole_scale: float = 1.0

    def __post_init__(self) -> None:
        _check_scale(self.rigid_pole_scale)


def _check_scale(scale) -> None:
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not (math.isfinite(scale) and scale > 0.0):
        raise ValueError(f"rigid_pole_scale must be a finite number > 0, got {scale!r}")


def _targets(settings, params: CartArmParams) -> PoleTargets | None:
    """The settings' pole targets with the rigid poles scaled (``None``, the paper's, when unscaled)."""
    if settings.rigid_pole_scale == 1.0:
        return settings.targets
    from systems.cart_arm.controllers.eigenstructure import paper_targets

    t = settings.targets if settings.targets is not None else paper_targets(articulated=params.articulated)
    return dataclasses.replace(t, rigid_poles_rad_s=tuple(p * settings.rigid_pole_scale for p in t.rigid_poles_rad_s))


def _reference(start: tuple[float, ...] | None, reference_s: float, kind: str = "blend",
               params: CartArmParams | None = None, shaper: str = "zvd"):
    """The reference: a rest-to-rest trajectory from ``start`` to the origin over ``reference_s``
    (``kind`` "blend": :class:`~systems.cart_arm.controllers.fl.ReferenceTrajectory`; "shaped": that
    blend shaped and inverted through the model of ``params``,
    :func:`systems.cart_arm.controllers.shaping.shaped_reference`), or the origin itself (the
    paper's step regulation) when ``reference_s`` is 0 or there is no start.  ``shaper``: that of the
    first zero-dynamics mode (``"zv"`` or ``"zvd"``; the others get a ZV)."""
    from systems.cart_arm.controllers.fl import ReferenceTrajectory

    if start is None or reference_s == 0.0:
        return (0.0, 0.0, 0.0)
    if not reference_s > 0.0:
        raise ValueError(f"reference_s must be >= 0 s, got {reference_s!r}")
    if kind == "blend":
        return ReferenceTrajectory(float(reference_s), target=(0.0, 0.0, 0.0), start=tuple(float(v) for v in start))
    if kind != "shaped":
        raise ValueError(f"reference must be 'shaped' or 'blend', got {kind!r}")
    if params is None:
        raise ValueError("a shaped reference needs the machine's params")
    return _shaped(params, tuple(float(v) for v in start), float(reference_s), str(shaper))


@functools.lru_cache(maxsize=8)
def _shaped(params: CartArmParams, start: tuple[float, ...], blend_s: float, shaper: str = "zvd"):
    """:func:`systems.cart_arm.controllers.shaping.shaped_reference` to the origin, kept per process: it integrates
    the model along the blend (seconds of CPU) and is a frozen value of its arguments, so a second run, an env's
    reset or a replay reuses it."""
    from systems.cart_arm.controllers.model import build_model
    from systems.cart_arm.controllers.shaping import shaped_reference

    # With the kinetic terms and axial loads eq. 4-6 / 12 leave out (articulated, ExactKinetic: ~15 s of
    # CPU a reference).
    return shaped_reference(build_model(params), start, (0.0, 0.0, 0.0), blend_s=blend_s, shaper=shaper,
                            large_motion=True)


def default_settings(controller: str, gains: str | None = None):
    """Settings of ``controller`` (``fl`` or ``pd``); ``gains`` may only be ``paper`` (a settings file is
    read by :meth:`scenarios.system.System.controller_settings`)."""
    if gains not in (None, "paper"):
        raise ValueError(f"the cart-arm controllers have one gain set, 'paper'; got {gains!r}")
    if controller == "fl":
        return FLSettings()
    if controller == "pd":
        return PDSettings()
    raise ValueError(f"the cart-arm has no controller {controller!r}; known: fl, pd")


def make_controller(controller: str, params: CartArmParams, settings: Any, *, sample_time_s: float,
                    start: tuple[float, ...] | None = None, reference_s: float = 0.0, reference: str = "blend",
                    shaper: str = "zvd"):
    """(controller, info for metrics.json) of ``controller`` designed for ``params``.

    ``start``: the maneuver's (y m, θ1 rad[, θ2 rad]) at rest, where the
    reference trajectory begins; ``reference_s``: its blend's length (s), 0 for the
    paper's step regulation to the origin; ``reference``: ``"blend"``
    (:class:`systems.cart_arm.controllers.fl.ReferenceTrajectory`: 7th-order
    rest-to-rest, the arms' quasi-static deflection in the reference, the
    eq. 22 rigid feed-forward for ``fl``) or ``"shaped"``
    (:mod:`systems.cart_arm.controllers.shaping`: shaped for the arms' modes, the
    model's flexible response and voltages along it; ``shaper`` that of its first mode).  ``info["reference_s"]`` is the
    option (the blend's length, what a replay needs), ``info["reference_duration_s"]`` the
    reference's whole length.
    """
    kind = reference
    reference = _reference(start, reference_s, kind, params, shaper)
    t_ref = None if isinstance(reference, tuple) else float(reference.duration_s)
    from systems.cart_arm.controllers.fl import CartArmFLController, CartArmPDController

    if controller == "fl":
        if not isinstance(settings, FLSettings):
            raise ValueError(f"the fl controller takes FLSettings, got {type(settings).__name__}")
        ctrl = CartArmFLController.from_params(
            params, sample_time_s=sample_time_s, targets=_targets(settings, params), modal_rate=settings.modal_rate,
            feedback_linearization=settings.feedback_linearization, saturation=settings.saturation,
            reference=reference,
        )
        d = ctrl.design
        info = {"gains": settings.name, "design_frequency_error": float(d.frequency_error),
                "design_damping_error": float(d.damping_error), "reference_s": float(reference_s),
                "reference": kind, "shaper": shaper, "reference_duration_s": t_ref}
        return ctrl, info
    if controller == "pd":
        if not isinstance(settings, PDSettings):
            raise ValueError(f"the pd controller takes PDSettings, got {type(settings).__name__}")
        ctrl = CartArmPDController.from_params(params, sample_time_s=sample_time_s, targets=_targets(settings, params),
                                               reference=reference)
        return ctrl, {"gains": settings.name, "reference_s": float(reference_s), "reference": kind,
                      "shaper": shaper, "reference_duration_s": t_ref}
    raise ValueError(f"the cart-arm has no controller {controller!r}; known: fl, pd")

