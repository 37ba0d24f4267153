"""The KUKA 361's controllers as run settings, and a lazy factory.

``vdc``: seed 002's virtual decomposition control (:mod:`systems.kuka.controllers.vdc`,
gain sets ``fig2``, ``fig3``, ...).  ``pd``: a joint-space PD with gravity and
spring compensation from the published identified model
(:mod:`systems.kuka.controllers.pd`), the plant's sanity controller
(``kuka-free-motion``) and a do-nothing-clever baseline in contact (it holds the
start pose).  Nothing here imports MuJoCo.
"""

from __future__ import annotations

CONTROLLERS = ("vdc", "pd")


def settings(controller: str, gains: str | None = None, **extra):
    """The settings of ``controller`` for the gain set ``gains`` (``vdc``: default ``fig3``; ``pd``: ``default``)."""
    if controller == "vdc":
        from systems.kuka.controllers.vdc import GAIN_SETS

        name = gains or "fig3"
        if name not in GAIN_SETS:
            raise ValueError(f"unknown vdc gain set {name!r}; known: {', '.join(GAIN_SETS)}")
        return GAIN_SETS[name]
    if controller == "pd":
        from systems.kuka.controllers.pd import GAIN_SETS as PD_SETS

        name = gains or "default"
        if name not in PD_SETS:
            raise ValueError(f"unknown pd gain set {name!r}; known: {', '.join(PD_SETS)}")
        return PD_SETS[name]
    raise ValueError(f"the kuka has no controller {controller!r}; known: {', '.join(CONTROLLERS)}")


def make_controller(controller: str, params, task, settings_value, *, reference=None, adapt: bool = True):
    """(controller, info for metrics.json).

    ``reference`` (``pd`` only): ``t -> (q_ref (6,), qd_ref (6,))``; default: hold ``task.start_q_rad``.
    """
    if controller == "vdc":
        from systems.kuka.controllers.vdc import VDCSettings, build

        if not isinstance(settings_value, VDCSettings):
            raise ValueError(f"vdc takes VDCSettings, got {type(settings_value).__name__}")
        ctrl = build(params, task, settings_value, exact_model=True, adapt=adapt)
        return ctrl, {"gains": getattr(settings_value, "name", "vdc"), "adapt": adapt,
                      "a_f": list(settings_value.a_f), "c_f_per_s": list(settings_value.c_f_per_s)}
    if controller == "pd":
        import numpy as np

        from systems.kuka.controllers.pd import JointPD, PDSettings

        if not isinstance(settings_value, PDSettings):
            raise ValueError(f"pd takes PDSettings, got {type(settings_value).__name__}")
        if reference is None:
            q0 = np.array(task.start_q_rad)

            def reference(t_s):
                return q0, np.zeros(6)
        ctrl = JointPD(params, settings_value, reference)
        return ctrl, {"gains": settings_value.name, "pd_bandwidth_hz": settings_value.bandwidth_hz}
    raise ValueError(f"the kuka has no controller {controller!r}; known: {', '.join(CONTROLLERS)}")
