"""The boom's controllers as run settings: VDC (thesis Ch. 5-6) and the P baseline.

A run carries its controller's settings as a value (frozen dataclass), not a
name looked up in a module table, so a tuning loop passes candidates
without touching any shared state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from control.boom_p import PGains, get_p_gains
from vdc.gains import CONDITIONING_SETS, GAIN_SETS, SignalConditioning, VDCGains

#: Gain-set name → the signal conditioning it comes with by default.  The
#: thesis' Table 6.4 goes with its printed backward differences (eq. 5.13,
#: 5.20-5.21); the tuned set with the regularised derivatives.
DEFAULT_CONDITIONING = {"thesis": "thesis", "tuned": "regularised"}

#: ``--derivatives`` name → conditioning set of :mod:`vdc.gains`.  The two
#: choices of a VDC run are independent: which gains (Table 6.4 or tuned) and
#: how the flexible link forms its derivatives ("printed": the thesis'
#: backward differences of eq. 5.13, 5.20-5.21 and Table 2 as printed;
#: "regularised": the project's estimator-based derivatives and the 6 Hz
#: root-force low-pass, :data:`vdc.gains.CONDITIONING_SETS`).
DERIVATIVE_SCHEMES = {"printed": "thesis", "regularised": "regularised"}


@dataclass(frozen=True)
class VDCSettings:
    """Gains and signal conditioning of a VDC run.

    Attributes
    ----------
    gains : vdc.gains.VDCGains
    conditioning : vdc.gains.SignalConditioning
    name : str
        Label written to ``metrics.json`` (``gains``).
    derivatives : str
        Label of the conditioning written to ``metrics.json``
        (``derivatives``: ``printed``, ``regularised`` or ``custom``).
    """

    gains: VDCGains = field(default_factory=lambda: GAIN_SETS["tuned"])
    conditioning: SignalConditioning = field(default_factory=lambda: CONDITIONING_SETS["regularised"])
    name: str = "tuned"
    derivatives: str = "regularised"

    def __post_init__(self) -> None:
        if not isinstance(self.gains, VDCGains):
            raise ValueError(f"gains must be a VDCGains, got {type(self.gains).__name__}")
        if not isinstance(self.conditioning, SignalConditioning):
            raise ValueError(f"conditioning must be a SignalConditioning, got {type(self.conditioning).__name__}")

    @classmethod
    def named(cls, name: str, *, conditioning: str | None = None,
              derivatives: str | None = None) -> "VDCSettings":
        """The shipped set ``name`` (``thesis`` or ``tuned``) with its default conditioning.

        ``derivatives`` (``printed`` or ``regularised``, :data:`DERIVATIVE_SCHEMES`)
        or ``conditioning`` (a :data:`vdc.gains.CONDITIONING_SETS` name)
        overrides it; give at most one.
        """
        if name not in GAIN_SETS:
            raise ValueError(f"unknown VDC gain set {name!r}; known: {', '.join(GAIN_SETS)}")
        if conditioning is not None and derivatives is not None:
            raise ValueError("give derivatives or conditioning, not both")
        if derivatives is not None:
            if derivatives not in DERIVATIVE_SCHEMES:
                raise ValueError(f"unknown derivatives {derivatives!r}; known: {', '.join(DERIVATIVE_SCHEMES)}")
            conditioning = DERIVATIVE_SCHEMES[derivatives]
        cond = conditioning if conditioning is not None else DEFAULT_CONDITIONING[name]
        if cond not in CONDITIONING_SETS:
            raise ValueError(f"unknown conditioning {cond!r}; known: {', '.join(CONDITIONING_SETS)}")
        label = {v: k for k, v in DERIVATIVE_SCHEMES.items()}.get(cond, cond)
        return cls(GAIN_SETS[name], CONDITIONING_SETS[cond], name, label)


@dataclass(frozen=True)
class PSettings:
    """Gain of the P baseline run (:mod:`control.boom_p`)."""

    gains: PGains = field(default_factory=lambda: get_p_gains("default"))
    name: str = "default"

    def __post_init__(self) -> None:
        if not isinstance(self.gains, PGains):
            raise ValueError(f"gains must be a PGains, got {type(self.gains).__name__}")


def default_settings(controller: str, gains: str | None = None, *, derivatives: str | None = None):
    """Settings of ``controller`` (``vdc`` or ``p``); ``gains`` names a VDC set,
    ``derivatives`` its derivative scheme (``printed`` or ``regularised``)."""
    if controller == "vdc":
        return VDCSettings.named(gains or "tuned", derivatives=derivatives)
    if controller == "p":
        if gains not in (None, "default"):
            raise ValueError(f"the P baseline has no gain set {gains!r}")
        if derivatives is not None:
            raise ValueError("--derivatives applies to the VDC only (the P baseline differentiates nothing)")
        return PSettings()
    raise ValueError(f"the boom has no controller {controller!r}; known: vdc, p")
