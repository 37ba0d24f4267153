"""The boom's controllers as run settings: VDC (thesis Ch. 5-6) and the P baseline.

A run carries its controller's settings as a value (frozen dataclass), not a
name looked up in a module table, so a tuning loop passes candidates
without touching any shared state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vdc.gains import CONDITIONING_SETS, GAIN_SETS, PGains, SignalConditioning, VDCGains, get_p_gains

#: Gain-set name → the signal conditioning it comes with by default.  The
#: thesis' Table 6.4 goes with its printed backward differences (eq. 5.13,
#: 5.20-5.21); the tuned set with the regularised derivatives.
DEFAULT_CONDITIONING = {"thesis": "thesis", "tuned": "regularised"}


@dataclass(frozen=True)
class VDCSettings:
    """Gains and signal conditioning of a VDC run.

    Attributes
    ----------
    gains : vdc.gains.VDCGains
    conditioning : vdc.gains.SignalConditioning
    name : str
        Label written to ``metrics.json`` (``gains``).
    """

    gains: VDCGains = field(default_factory=lambda: GAIN_SETS["tuned"])
    conditioning: SignalConditioning = field(default_factory=lambda: CONDITIONING_SETS["regularised"])
    name: str = "tuned"

    def __post_init__(self) -> None:
        if not isinstance(self.gains, VDCGains):
            raise ValueError(f"gains must be a VDCGains, got {type(self.gains).__name__}")
        if not isinstance(self.conditioning, SignalConditioning):
            raise ValueError(f"conditioning must be a SignalConditioning, got {type(self.conditioning).__name__}")

    @classmethod
    def named(cls, name: str, *, conditioning: str | None = None) -> "VDCSettings":
        """The shipped set ``name`` (``thesis`` or ``tuned``) with its default conditioning."""
        if name not in GAIN_SETS:
            raise ValueError(f"unknown VDC gain set {name!r}; known: {', '.join(GAIN_SETS)}")
        cond = conditioning if conditioning is not None else DEFAULT_CONDITIONING[name]
        if cond not in CONDITIONING_SETS:
            raise ValueError(f"unknown conditioning {cond!r}; known: {', '.join(CONDITIONING_SETS)}")
        return cls(GAIN_SETS[name], CONDITIONING_SETS[cond], name)


@dataclass(frozen=True)
class PSettings:
    """Gain of the P baseline run (:mod:`control.boom_p`)."""

    gains: PGains = field(default_factory=lambda: get_p_gains("default"))
    name: str = "default"

    def __post_init__(self) -> None:
        if not isinstance(self.gains, PGains):
            raise ValueError(f"gains must be a PGains, got {type(self.gains).__name__}")


def default_settings(controller: str, gains: str | None = None):
    """Settings of ``controller`` (``vdc`` or ``p``); ``gains`` names a VDC set."""
    if controller == "vdc":
        return VDCSettings.named(gains or "tuned")
    if controller == "p":
        if gains not in (None, "default"):
            raise ValueError(f"the P baseline has no gain set {gains!r}")
        return PSettings()
    raise ValueError(f"the boom has no controller {controller!r}; known: vdc, p")
