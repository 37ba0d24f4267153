"""Virtual Decomposition Control (VDC): the generic building blocks.

Thesis: Mäkinen 2016, Ch. 3 and Sec. 5.1-5.5, 6.2-6.4; seed 001 Sec. IV;
seed 002 Sec. 2.  Nothing here names a system; each system's VDC is a graph
of these subsystems wired in its own folder (the boom's
:mod:`systems.boom.controllers.vdc.decomposition`, the crane's
:mod:`systems.crane.controllers.vdc.chain`).

* :mod:`vdc.graph` — subsystems connected at cutting points: forward and backward passes, the virtual
  power flow at every cut, each subsystem's power balance, the contact force from actuator forces.
* :mod:`vdc.subsystems` — the subsystem types (rigid objects and bodies, open chains with electric
  joints, closed chains, a flexible link, a hydraulic cylinder, an object in contact).
* :mod:`vdc.jit` — one source for both paths: a per-sample function compiled by numba as it is.

* :mod:`vdc.spatial` — 6-D spatial-vector algebra (eq. 3.1-3.19, 5.91-5.103), numpy.
* :mod:`vdc.planar` — the same operations on planar 3-tuples ``(x, y, z-rotation)``.
* :mod:`vdc.rigid` — a rigid body's parameters (mass, centre of mass, inertia).
* :mod:`vdc.filters` — eq. 6.2 derivative estimator and eq. 6.3 GMA filter.
* :mod:`vdc.trajectory` — cubic path (eq. 6.4-6.12) plus an optional sine.
* :mod:`vdc.estimation` — Kalman-filter building blocks for the observers.
* :mod:`vdc.adaptation` — parameter adaptation with the projection function (seed 001 eq. 8-9, seed 002 eq. 13-14, 21).
* :mod:`vdc.vector_adaptation` — the same law for numpy blocks of many parameters (seed 002 Remark 4.2's 102).
* :mod:`vdc.multirate` — dynamics at a slow rate, feedback at a fast one (seed 002 Sec. 4: 100/400 Hz).

The package never imports mujoco: controllers see the plant only through
measurement records.
"""

from __future__ import annotations

import importlib

#: Public name → the submodule that defines it.  Loaded on first use, so that
#: ``import vdc.rigid`` (a parameter record) does not pay for SciPy.
_LAZY = {
    "filters": None, "planar": None, "spatial": None, "trajectory": None, "estimation": None,
    "adaptation": None, "rigid": None,
    "DerivativeFilter": "filters", "GMAFilter": "filters", "derivative_fir6": "filters", "gma": "filters",
    "PlanarTransform": "planar", "RigidBodyParams": "rigid",
    "CubicPath": "trajectory", "Sine": "trajectory", "Trajectory": "trajectory",
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'vdc' has no attribute {name!r}")
    module = importlib.import_module(f"vdc.{_LAZY[name] or name}")
    return module if _LAZY[name] is None else getattr(module, name)


__all__ = [
    "CubicPath",
    "DerivativeFilter",
    "GMAFilter",
    "PlanarTransform",
    "RigidBodyParams",
    "Sine",
    "Trajectory",
    "derivative_fir6",
    "filters",
    "gma",
    "planar",
    "spatial",
    "trajectory",
]
