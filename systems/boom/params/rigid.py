"""Rigid bodies of the closed chain, thesis Table 6.1 (from the 3-D CAD model).

Table 6.1 gives, per body frame, the mass m_A, the centre-of-mass offset
(r_x, r_y) expressed in the frame, and I_Azz about the centre of mass.

* {B1}: the base structure (fixed, so it only ever carries gravity).
* {B11}: the boom link from the pivot to the cylinder attachment, including
  the rigid root of the beam; x points from the pivot to the rod-eye pin.
* {B21}: cylinder barrel, frame at the base pin, x along the cylinder.
* {B22}: piston and rod, frame at the rod-eye pin, x along the cylinder.

Table 6.1 lists r = 0 for {B21} and {B22}.  Eq. 5.43-5.45 put those frames on
the pins, which would put the barrel's and rod's centres of mass on the pins
as well.  That is not what a Ø35/25-300 cylinder looks like, so the plant and
the controller's model both use reconstructed offsets along the cylinder axis
(the table's masses and inertias are kept): barrel CoM 0.20 m from the base
pin (about mid-barrel for a 300 mm stroke barrel with end caps), rod-and-piston
CoM 0.25 m behind the rod-eye pin.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vdc.rigid import RigidBodyParams


@dataclass(frozen=True)
class ClosedChainBodies:
    """The four rigid links of the closed chain (Table 6.1)."""

    base: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(58.22, 0.10, 0.14, 5.88))
    boom_link: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(5.01, 0.17, 0.03, 0.21))
    # Table 6.1 r = 0 replaced by reconstructed offsets, see module docstring.
    cylinder: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(2.32, 0.20, 0.0, 0.22))
    piston: RigidBodyParams = field(default_factory=lambda: RigidBodyParams(2.30, -0.25, 0.0, 0.21))
