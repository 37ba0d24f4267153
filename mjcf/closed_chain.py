"""Closing a kinematic loop in MuJoCo: a site-to-site ``connect`` equality, stiff enough.

Any system with a closed chain (the boom's base / boom link / cylinder /
piston, a crane's two cylinder triangles) closes each loop by a ``connect``
between two sites.  MuJoCo's default constraint softness (solref time
constant 20 ms) lets a loaded loop open by centimetres; :func:`loop_solref`
gives the stiffest reference MuJoCo's ``refsafe`` allows (a time constant of
two physics steps, critically damped) and :data:`NEAR_RIGID_SOLIMP` a
near-rigid impedance, which keep the gap in the µm range under load.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco

#: Near-rigid impedance (d0, d_width, width); MuJoCo's midpoint and power follow.
NEAR_RIGID_SOLIMP: tuple[float, float, float] = (0.99, 0.999, 0.001)


def loop_solref(timestep_s: float, value: Sequence[float] | None = None) -> list[float]:
    """``solref`` of a loop closure: ``value``, or (2 Δt, 1) (critically damped, two steps)."""
    if value is not None:
        return [float(v) for v in value]
    if not timestep_s > 0.0:
        raise ValueError(f"timestep_s must be > 0, got {timestep_s!r}")
    return [2.0 * timestep_s, 1.0]


def solimp(value: Sequence[float] = NEAR_RIGID_SOLIMP) -> list[float]:
    """A 3-entry impedance completed with MuJoCo's default midpoint 0.5 and power 2."""
    if len(value) != 3:
        raise ValueError(f"solimp needs (d0, d_width, width), got {tuple(value)!r}")
    return [float(v) for v in value] + [0.5, 2.0]


def add_site_connect(
    spec: mujoco.MjSpec,
    name: str,
    site1: str,
    site2: str,
    *,
    timestep_s: float,
    solref: Sequence[float] | None = None,
    impedance: Sequence[float] = NEAR_RIGID_SOLIMP,
) -> mujoco.MjsEquality:
    """Add ``connect`` equality ``name`` holding ``site1`` on ``site2`` (the loop's pin)."""
    eq = spec.add_equality(name=name, type=mujoco.mjtEq.mjEQ_CONNECT)
    eq.objtype = mujoco.mjtObj.mjOBJ_SITE
    eq.name1 = site1
    eq.name2 = site2
    eq.solref = loop_solref(timestep_s, solref)
    eq.solimp = solimp(impedance)
    return eq
