"""The boom's controllers as run settings: VDC (thesis Ch. 5-6) and the P baseline.

A run carries its controller's settings as a value (frozen dataclass), not a
name looked up in a module table, so a tuning loop passes candidates
without touching any shared state.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from pathlib import Path

from scenarios.parameters import replace_fields as _replace_fields
from systems.boom.controllers.p import PGains, get_p_gains
from systems.boom.controllers.vdc.gains import CONDITIONING_SETS, GAIN_SETS, SignalConditioning, VDCGains

#: Gain-set name → the signal conditioning it comes with by default.  The
#: thesis' Table 6.4 goes with its printed backward differences (eq. 5.13,
#: 5.20-5.21); the tuned set with the regularised derivatives.
DEFAULT_CONDITIONING = {"thesis": "thesis", "tuned": "regularised"}

#: ``--derivatives`` name → conditioning set of :mod:`systems.boom.controllers.vdc.gains`.  The two
#: choices of a VDC run are independent: which gains (Table 6.4 or tuned) and
#: how the flexible link forms its derivatives ("printed": the thesis'
#: backward differences of eq. 5.13, 5.20-5.21 and Table 2 as printed;
#: "regularised": the project's estimator-based derivatives and the 6 Hz
#: root-force low-pass, :data:`systems.boom.controllers.vdc.gains.CONDITIONING_SETS`).
DERIVATIVE_SCHEMES = {"printed": "thesis", "regularised": "regularised"}


@dataclass(frozen=True)
class VDCSettings:
    """Gains and signal conditioning of a VDC run.

    Attributes
    ----------
    gains : systems.boom.controllers.vdc.gains.VDCGains
    conditioning : systems.boom.controllers.vdc.gains.SignalConditioning
    name : str
        Label written to ``metrics.json`` (``gains``).
    derivatives : str
        Label of the conditioning written to ``metrics.json``
        (``derivatives``: ``printed``, ``regularised`` or ``custom``).
    adapt : bool
        Parameter adaptation with projection (``--adapt``,
        :mod:`systems.boom.controllers.vdc.adaptive`) and the accelerometer tip-load observer
        (:mod:`systems.boom.controllers.vdc.observer.load`); False: the fixed controller.
    adapt_groups : tuple of str or None
        The parameter groups that adapt (:data:`systems.boom.controllers.vdc.adaptive.GROUPS`); None:
        the default of :class:`systems.boom.controllers.vdc.adaptive.AdaptationGains` (the tip load).
    compiled : bool or "auto"
        The controller's step compiled by numba (``VDCController(compiled=)``,
        :mod:`vdc.jit`): "auto" (default) where numba is installed, False
        the same functions run by Python, True required.
    """

    gains: VDCGains = field(default_factory=lambda: GAIN_SETS["tuned"])
    conditioning: SignalConditioning = field(default_factory=lambda: CONDITIONING_SETS["regularised"])
    name: str = "tuned"
    derivatives: str = "regularised"
    adapt: bool = False
    adapt_groups: tuple[str, ...] | None = None
    compiled: bool | str = "auto"

    def __post_init__(self) -> None:
        if not isinstance(self.gains, VDCGains):
            raise ValueError(f"gains must be a VDCGains, got {type(self.gains).__name__}")
        if not isinstance(self.conditioning, SignalConditioning):
            raise ValueError(f"conditioning must be a SignalConditioning, got {type(self.conditioning).__name__}")
        if self.compiled not in (True, False, "auto"):
            raise ValueError(f"compiled must be True, False or 'auto', got {self.compiled!r}")

    def after_replace(self, changed: frozenset[str]) -> "VDCSettings":
        """After :func:`scenarios.parameters.replace_paths`: a changed conditioning is labelled ``custom``."""
        if "derivatives" not in changed and any(p.startswith("conditioning.") for p in changed):
            return dataclasses.replace(self, derivatives="custom")
        return self

    @classmethod
    def named(cls, name: str, *, conditioning: str | None = None,
              derivatives: str | None = None) -> "VDCSettings":
        """The shipped set ``name`` (``thesis`` or ``tuned``) with its default conditioning.

        ``derivatives`` (``printed`` or ``regularised``, :data:`DERIVATIVE_SCHEMES`)
        or ``conditioning`` (a :data:`systems.boom.controllers.vdc.gains.CONDITIONING_SETS` name)
        overrides it; give at most one.
        """
        if name not in GAIN_SETS and is_gain_file(name):
            settings = load_gain_file(name)
            if not isinstance(settings, cls):
                raise ValueError(f"gain-set file {name}: controller is not vdc")
            if conditioning is not None or derivatives is not None:
                settings = dataclasses.replace(settings, **_conditioning_of(conditioning, derivatives, name))
            return settings
        if name not in GAIN_SETS:
            raise ValueError(f"unknown VDC gain set {name!r}; known: {', '.join(GAIN_SETS)}, or a gain-set file")
        if conditioning is None and derivatives is None:
            conditioning = DEFAULT_CONDITIONING[name]
        cond = _conditioning_of(conditioning, derivatives, f"gain set {name!r}")
        return cls(GAIN_SETS[name], cond["conditioning"], name, cond["derivatives"])


@dataclass(frozen=True)
class PSettings:
    """Gain of the P baseline run (:mod:`systems.boom.controllers.p`)."""

    gains: PGains = field(default_factory=lambda: get_p_gains("default"))
    name: str = "default"

    def __post_init__(self) -> None:
        if not isinstance(self.gains, PGains):
            raise ValueError(f"gains must be a PGains, got {type(self.gains).__name__}")


def _conditioning_of(conditioning: str | None, derivatives: str | None, where: str) -> dict:
    if conditioning is not None and derivatives is not None:
        raise ValueError("give derivatives or conditioning, not both")
    if derivatives is not None:
        if derivatives not in DERIVATIVE_SCHEMES:
            raise ValueError(f"unknown derivatives {derivatives!r}; known: {', '.join(DERIVATIVE_SCHEMES)}")
        conditioning = DERIVATIVE_SCHEMES[derivatives]
    if conditioning not in CONDITIONING_SETS:
        raise ValueError(f"{where}: unknown conditioning {conditioning!r}; known: {', '.join(CONDITIONING_SETS)}")
    label = {v: k for k, v in DERIVATIVE_SCHEMES.items()}.get(conditioning, conditioning)
    return {"conditioning": CONDITIONING_SETS[conditioning], "derivatives": label}


# -- gain-set files (``scenarios run --gains FILE``, written by ``scenarios tune``) ---------------------------


def is_gain_file(name: object) -> bool:
    """``name`` reads as a path to a gain-set file (:func:`scenarios.parameters.is_settings_file`)."""
    from scenarios.parameters import is_settings_file

    return is_settings_file(name)


def load_gain_file(path: str | os.PathLike):
    """The controller settings of a gain-set file (TOML or JSON).

    Format (TOML; JSON has the same keys)::

        controller = "vdc"          # or "p"
        name = "cma-robust"         # label written to metrics.json (default: the file's stem)
        base = "tuned"              # VDC: the shipped set the values change (default "tuned")
        derivatives = "regularised" # VDC: printed | regularised (default: the base set's own)
        [gains]                     # fields of systems.boom.controllers.vdc.gains.VDCGains / systems.boom.controllers.p.PGains
        k_mb = 3500.0
        lambda_f = 180.0
        [conditioning]              # VDC only: fields of systems.boom.controllers.vdc.gains.SignalConditioning
        root_filter_hz = 6.0

    Unknown keys or fields are refused (one line, naming the known ones).
    """
    from scenarios.parameters import read_table

    p, data = read_table(path, "gain-set file")
    known = {"controller", "name", "base", "derivatives", "gains", "conditioning", "tuning"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValueError(f"gain-set file {p}: unknown key(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    controller = data.get("controller")
    label = str(data.get("name", p.stem))
    gains = data.get("gains", {})
    if not isinstance(gains, dict):
        raise ValueError(f"gain-set file {p}: [gains] must be a table")
    if controller == "vdc":
        derivatives = data.get("derivatives")
        if derivatives == "custom":  # the label of a changed [conditioning] (scenarios.parameters writes it)
            derivatives = None
        base = VDCSettings.named(str(data.get("base", "tuned")), derivatives=derivatives)
        cond = data.get("conditioning", {})
        try:
            new_gains = _replace_fields(base.gains, gains, "gains")
            new_cond = _replace_fields(base.conditioning, cond, "conditioning")
        except ValueError as exc:
            raise ValueError(f"gain-set file {p}: {exc}") from None
        derivatives = base.derivatives if not cond else "custom"
        return VDCSettings(new_gains, new_cond, label, derivatives)
    if controller == "p":
        if data.get("base", "default") != "default":
            raise ValueError(f"gain-set file {p}: the P baseline has one gain set, 'default'; got base "
                             f"{data['base']!r}")
        extra = sorted(set(data) - {"controller", "name", "base", "gains", "tuning"})
        if extra:
            raise ValueError(f"gain-set file {p}: {', '.join(extra)} do(es) not apply to the P baseline")
        try:
            return PSettings(_replace_fields(get_p_gains("default"), gains, "gains"), label)
        except ValueError as exc:
            raise ValueError(f"gain-set file {p}: {exc}") from None
    raise ValueError(f"gain-set file {p}: controller must be \"vdc\" or \"p\", got {controller!r}")


def write_gain_file(path: str | os.PathLike, settings, *, base: str = "tuned", tuning: dict | None = None) -> Path:
    """Write ``settings`` (changed fields only, against ``base``) as a gain-set TOML file :func:`load_gain_file` reads."""
    p = Path(path)
    lines = []
    if isinstance(settings, VDCSettings):
        ref = VDCSettings.named(base)
        lines += ['controller = "vdc"', f"name = {_toml(settings.name)}", f"base = {_toml(base)}"]
        if settings.derivatives in DERIVATIVE_SCHEMES:
            lines.append(f"derivatives = {_toml(settings.derivatives)}")
        sections = [("gains", settings.gains, ref.gains)]
        if settings.derivatives not in DERIVATIVE_SCHEMES:
            sections.append(("conditioning", settings.conditioning, ref.conditioning))
    elif isinstance(settings, PSettings):
        lines += ['controller = "p"', f"name = {_toml(settings.name)}"]
        sections = [("gains", settings.gains, get_p_gains("default"))]
    else:
        raise ValueError(f"cannot write settings of type {type(settings).__name__}")
    for title, obj, ref in sections:
        lines.append(f"\n[{title}]")
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            if value != getattr(ref, f.name):
                lines.append(f"{f.name} = {_toml(value)}")
    if tuning:
        lines.append("\n[tuning]")
        lines += [f"{k} = {_toml(v)}" for k, v in tuning.items()]
    p.write_text("\n".join(lines) + "\n")
    return p


def _toml(value) -> str:
    import json

    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return json.dumps(str(value))


def default_settings(controller: str, gains: str | None = None, *, derivatives: str | None = None,
                     adapt: bool = False):
    """Settings of ``controller`` (``vdc`` or ``p``); ``gains`` names a VDC set
    or a gain-set file (:func:`load_gain_file`, any controller),
    ``derivatives`` its derivative scheme (``printed`` or ``regularised``),
    ``adapt`` the VDC's parameter adaptation (``--adapt``)."""
    if adapt:
        if controller != "vdc":
            raise ValueError("--adapt applies to the VDC only (the P baseline has no model parameters)")
        return dataclasses.replace(default_settings(controller, gains, derivatives=derivatives), adapt=True)
    if gains is not None and controller in ("vdc", "p") and is_gain_file(gains) and gains not in GAIN_SETS:
        settings = load_gain_file(gains)
        if not isinstance(settings, VDCSettings if controller == "vdc" else PSettings):
            raise ValueError(f"gain-set file {gains} is not for the {controller} controller")
        if derivatives is not None:
            if controller != "vdc":
                raise ValueError("--derivatives applies to the VDC only (the P baseline differentiates nothing)")
            settings = dataclasses.replace(settings, **_conditioning_of(None, derivatives, str(gains)))
        return settings
    if controller == "vdc":
        return VDCSettings.named(gains or "tuned", derivatives=derivatives)
    if controller == "p":
        if gains not in (None, "default"):
            raise ValueError(f"the P baseline has no gain set {gains!r}")
        if derivatives is not None:
            raise ValueError("--derivatives applies to the VDC only (the P baseline differentiates nothing)")
        return PSettings()
    raise ValueError(f"the boom has no controller {controller!r}; known: vdc, p")
