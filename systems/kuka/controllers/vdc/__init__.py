"""Seed 002's virtual decomposition control of the KUKA 361 on the VDC library.

Wiring (:mod:`.graph`), frames and parameter vectors (:mod:`.kinematics`), gains
(:mod:`.settings`) and the two-rate sample (:mod:`.controller`).  :func:`build` is
the factory the system's controller dispatch calls.  No MuJoCo import.
"""

from __future__ import annotations

from systems.kuka.controllers.vdc.settings import GAIN_SETS, VDCSettings

__all__ = ["GAIN_SETS", "VDCSettings", "build"]


def build(params, task, settings=None, *, exact_model: bool = True, adapt: bool = True):
    """The VDC controller (``scenarios.protocols.Controller``) for ``params`` and ``task``.

    Parameters
    ----------
    params : systems.kuka.params.KukaParams
    task : systems.kuka.task.KukaTask
    settings : VDCSettings, optional
        Default ``GAIN_SETS["fig3"]``.
    exact_model : bool, keyword-only
        Priors equal to the plant's parameters (True) or perturbed (False; :class:`.controller.KukaVDC`).
    adapt : bool, keyword-only
        Parameter adaptation on (True) or the estimates held at their priors.
    """
    from systems.kuka.controllers.vdc.controller import KukaVDC
    from systems.kuka.params import spring_torque_nm

    if settings is None:
        settings = GAIN_SETS["fig3"]
    if not isinstance(settings, VDCSettings):
        raise ValueError(f"settings must be a VDCSettings, got {type(settings).__name__}")
    return KukaVDC(params, task, settings, exact_model=exact_model, adapt=adapt,
                   spring_torque=lambda q2: spring_torque_nm(params, q2))
