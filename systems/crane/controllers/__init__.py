"""The crane's controller as run settings: seed 001's VDC (``vdc``)."""

from __future__ import annotations

from systems.crane.controllers.vdc.wiring import CraneVDCGains, crane_vdc


def default_settings(controller: str, gains: str | None = None):
    """Settings of ``controller`` (only ``vdc``): ``paper`` (default: Table I + the chosen rest, adaptive) or
    ``fixed`` (the same gains, every adaptation off: rigid bodies, ψ and cylinders keep their nominal
    parameters); a settings file is read by :meth:`scenarios.system.System.controller_settings`."""
    if gains not in (None, "paper", "fixed"):
        raise ValueError(f"the crane's VDC has the gain sets 'paper' and 'fixed'; got {gains!r}")
    if controller != "vdc":
        raise ValueError(f"the crane has no controller {controller!r}; known: vdc")
    if gains == "fixed":
        return CraneVDCGains(adapt_rigid=False, adapt_cylinders=False)
    return CraneVDCGains()


def make_controller(controller: str, params, task, settings, *, sample_time_s: float):
    """(controller, info for metrics.json)."""
    if controller != "vdc":
        raise ValueError(f"the crane has no controller {controller!r}; known: vdc")
    if not isinstance(settings, CraneVDCGains):
        raise ValueError(f"the crane's vdc takes CraneVDCGains, got {type(settings).__name__}")
    ctrl = crane_vdc(params, task, settings, sample_time_s=sample_time_s)
    g = settings
    info = {"gains": "paper (Table I) + chosen", "k_a": g.k_a, "lambda_chi": g.lambda_chi, "a_f": g.a_f,
            "c_f_per_s": g.c_f_per_s, "k_x_m": g.cylinder.k_x_m, "k_f": g.cylinder.k_f_m2_per_s_n,
            "adapt_rigid": g.adapt_rigid, "adapt_cylinders": g.adapt_cylinders,
            "estimate_friction": g.estimate_friction, "estimate_mode": g.estimate_mode}
    return ctrl, info
