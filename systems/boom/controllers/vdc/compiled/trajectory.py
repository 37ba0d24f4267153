"""Parameter vectors of the trajectories and the reference generator for the compiled step (pure Python).

:func:`pack_trajectory` turns a :class:`vdc.trajectory.Trajectory` (a
:class:`~vdc.trajectory.CubicPath` or :class:`~vdc.trajectory.SmoothPath`
plus an optional :class:`~vdc.trajectory.Sine`) into a float vector read
by :func:`systems.boom.controllers.vdc.compiled._step.trajectory_derivatives`;
:func:`pack_reference` does the same for a
:class:`systems.boom.controllers.vdc.reference.ReferenceGenerator` (constants and its state).  Other
trajectory classes are refused (``NotImplementedError``): the controller
then keeps its Python step.

Trajectory layout (``TRAJ_SLOTS`` floats)::

    0 kind (1 cubic, 2 smooth)   1 t0   2 tf   3 q0   4 qf
    5 cubic v0   6 cubic a2   7 cubic a3
    8 number of coefficient rows kept (those of q - q0 and its derivatives
      0..5, at most 6)   9..56: row k at 9 + 8 k, padded with zeros
    57..62: the rows' lengths   63 has sine   64 amplitude   65 ω   66 start
    67 ramp length (s)
"""

from __future__ import annotations

import numpy as np

__all__ = ["REF_P_SLOTS", "REF_S_SLOTS", "TRAJ_SLOTS", "pack_reference", "pack_trajectory"]

TRAJ_SLOTS = 68
_ROWS = 9
_ROW_LEN = 57
_SINE = 63

#: ReferenceGenerator constants: k1, k2, ratio, a11, a12, a21, a22, b1, b2, ω, ζ, C, invert.
REF_P_SLOTS = 13
#: ReferenceGenerator state: z, ż, u_prev, u_prev is set (0/1).
REF_S_SLOTS = 4


def pack_trajectory(traj) -> np.ndarray:
    """The float vector of ``traj`` (a Trajectory, or anything with ``path``/``sine`` of the shipped classes)."""
    from vdc.trajectory import CubicPath, Sine, SmoothPath

    path = getattr(traj, "path", None)
    sine = getattr(traj, "sine", None)
    p = np.zeros(TRAJ_SLOTS)
    if type(path) is CubicPath:
        p[0] = 1.0
        p[5], p[6], p[7] = path.v0_rad_s, path._a2, path._a3
    elif type(path) is SmoothPath:
        p[0] = 2.0
        ders = path._d[:6]  # derivatives(t, 5) reads q .. q⁽⁵⁾
        if any(len(row) > 8 for row in ders):
            raise NotImplementedError(f"SmoothPath of order {path.order} has more than 8 coefficients")
        p[8] = len(ders)
        for k, row in enumerate(ders):
            p[_ROWS + 8 * k:_ROWS + 8 * k + len(row)] = row
            p[_ROW_LEN + k] = len(row)
    else:
        raise NotImplementedError(f"no compiled trajectory for a path of type {type(path).__name__}")
    p[1], p[2], p[3], p[4] = path.t0_s, path.tf_s, path.q0_rad, path.qf_rad
    if sine is not None:
        if type(sine) is not Sine:
            raise NotImplementedError(f"no compiled trajectory for a sine of type {type(sine).__name__}")
        p[_SINE] = 1.0
        p[_SINE + 1:_SINE + 5] = (sine.amplitude_rad, sine._omega, sine.start_s, sine._ramp_s)
    if type(traj).__name__ not in ("Trajectory", "GovernedTrajectory"):
        raise NotImplementedError(f"no compiled trajectory for {type(traj).__name__}")
    return p


def pack_reference(ref) -> tuple[np.ndarray, np.ndarray]:
    """``(p, s)`` of a :class:`systems.boom.controllers.vdc.reference.ReferenceGenerator` (its constants and present state)."""
    m = ref.model
    p = np.array([ref._k1, ref._k2, ref._ratio, ref._a11, ref._a12, ref._a21, ref._a22, ref._b1, ref._b2,
                  m.omega_rad_s, m.damping_ratio, m.tip_compliance_m, 1.0 if ref.invert else 0.0])
    s = np.array([ref._z, ref._zd, 0.0 if ref._u_prev is None else ref._u_prev,
                  0.0 if ref._u_prev is None else 1.0])
    return p, s
