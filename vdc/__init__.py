"""Virtual Decomposition Control (VDC) of the flexible hydraulic boom.

Foundation modules (thesis: Mäkinen 2016, Ch. 3, Sec. 5.1-5.5, 6.2-6.4):

* :mod:`vdc.spatial` — faithful 6-D reference of the spatial-vector algebra
  (eq. 3.1-3.19, 5.91-5.103), numpy.
* :mod:`vdc.planar` — the same operations on planar 3-tuples
  ``(x, y, z-rotation)``, plain floats, ~1 µs per call (controller hot path).
* :mod:`vdc.kinematics` — closed-chain kinematics, frame velocities and their
  required counterparts (eq. 5.30-5.48, 5.81-5.90).
* :mod:`vdc.filters` — eq. 6.2 derivative estimator and eq. 6.3 GMA filter.
* :mod:`vdc.trajectory` — cubic path (eq. 6.4-6.12) plus an optional sine.

The controller (thesis Ch. 5-6):

* :mod:`vdc.flexible_link` — Sec. 5.2: tip objective, backward recursion
  (5.13-5.21), root forces (5.27-5.28).
* :mod:`vdc.closed_chain` — Sec. 5.3-5.5: net forces, load distribution,
  internal force, force transformations, f_cr (5.104-5.118).
* :mod:`vdc.actuator` — Sec. 5.6: friction compensation, u_fd, valve inverse.
* :mod:`vdc.controller` — :class:`VDCController` (the Controller protocol).
* :mod:`vdc.gains` — Table 6.4 gain sets, Table 2 conditioning, options.

The closed-loop choice of the ``tuned`` set on the MuJoCo plant is
``python -m scenarios.tune_vdc`` (it runs scenarios, so it lives there).

The package never imports mujoco: the controller sees the plant only through
measurement records.
"""

from vdc import filters, kinematics, planar, spatial, trajectory
from vdc.filters import DerivativeFilter, GMAFilter, derivative_fir6, gma
from vdc.kinematics import ChainFrames, ChainState, ChainTransforms, ClosedChainKinematics
from vdc.planar import PlanarTransform
from vdc.trajectory import CubicPath, Sine, Trajectory

from vdc import actuator, closed_chain, flexible_link, gains  # noqa: E402
from vdc.controller import RigidTipObserver, VDCController  # noqa: E402
from vdc.gains import SignalConditioning, VDCGains, VDCOptions, get_gains  # noqa: E402

__all__ = [
    "ChainFrames",
    "ChainState",
    "ChainTransforms",
    "ClosedChainKinematics",
    "CubicPath",
    "DerivativeFilter",
    "GMAFilter",
    "PlanarTransform",
    "Sine",
    "Trajectory",
    "derivative_fir6",
    "filters",
    "gma",
    "kinematics",
    "planar",
    "spatial",
    "trajectory",
    # controller
    "RigidTipObserver",
    "SignalConditioning",
    "VDCController",
    "VDCGains",
    "VDCOptions",
    "actuator",
    "closed_chain",
    "flexible_link",
    "gains",
    "get_gains",
]
