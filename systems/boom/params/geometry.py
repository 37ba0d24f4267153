"""Geometry of the base structure and of the four-link closed chain.

Thesis Fig. 2.2 (the drawing with the link lengths) is missing from the text.
What is given:

* cylinder Ø35/25-300: bore 35 mm, rod 25 mm, stroke 300 mm (Ch. 2).  These
  are the cylinder's own parameters (:class:`hydraulics.params.CylinderParams`,
  their single source); the chain takes the stroke as an argument where it
  needs it (:meth:`ClosedChainGeometry.check_stroke`,
  :meth:`ClosedChainGeometry.angle_range_rad`);
* minimum pin-to-pin length 570 mm, which gives a boom angle of 22.68° at rest
  (Ch. 2), i.e. ``x0 = 0.570 m`` in eq. 5.34 and ``x = 0`` at ``θ = 22.68°``;
* Table 2.1: a1 = 17.82°, a2 = 40.16°, q = 32.02°: a1 the angle of arm L1
  (boom pivot to cylinder base pin) from the downward vertical, a2 the angle
  of arm L2 (boom pivot to rod-eye pin) below the boom axis, q the interior
  angle between L1 and L2 with the boom horizontal (θ = 0);
* the thesis' closed-chain angles are signed, clockwise (eq. 5.34-5.36), so
  the eq. 5.32 conversion is ``q = Φ_q + θ`` with ``Φ_q = -147.98°``.

That leaves the two arm lengths with one equation (570 mm at 22.68°); the
reconstruction takes equal arms, L1 = L2 = 0.6203 m.  Pass ``l1_m``/``l2_m``
to use measured values instead.  How Table 2.1 is read and why equal arms:
docs/boom.md (systems/boom/params/geometry.py, "Table 2.1 and the equal arms").

Frames (planar, thesis Sec. 5.1-5.3; x, y in the plane, y up, z out of it):
{B1} = {B2} = {Bcc} sit at the boom pivot with x pointing from the cylinder
base pin to the pivot; {B11} rotates by q about the pivot with x toward the
rod-eye pin; {B21} sits at the base pin with x along the cylinder; {T1} = {T2}
= {Tcc} sit at the rod-eye pin, aligned with {B11}.  With these frames
eq. 5.34-5.36 hold as printed and q = q1 + q2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ClosedChainGeometry:
    """Closed-chain (base, boom link, cylinder, piston) geometry.

    Only the chain: pin positions, arm lengths and the cylinder's pin-to-pin
    length at x = 0.  The cylinder's bore, rod and stroke belong to
    :class:`hydraulics.params.CylinderParams`.

    Attributes
    ----------
    a1_deg : float
        Angle of arm L1 from the downward vertical (deg), Table 2.1.
    a2_deg : float
        Angle of arm L2 below the boom axis (deg), Table 2.1.
    q_horizontal_deg : float
        Interior angle between L1 and L2 with the boom horizontal (deg),
        Table 2.1 ("q").
    cylinder_min_length_m : float
        Pin-to-pin cylinder length at x = 0, ``x0`` of eq. 5.34 (m), Ch. 2.
    rest_angle_deg : float
        Boom angle θ at x = 0 (deg), Ch. 2.
    l1_m, l2_m : float or None
        Arm lengths L1, L2 (m).  ``None`` (default) reconstructs both with the
        equal-arm closure described in the module docstring.
    """

    a1_deg: float = 17.82
    a2_deg: float = 40.16
    q_horizontal_deg: float = 32.02
    cylinder_min_length_m: float = 0.570
    rest_angle_deg: float = 22.68
    l1_m: float | None = None
    l2_m: float | None = None

    def __post_init__(self) -> None:
        if not self.cylinder_min_length_m > 0.0:
            raise ValueError(f"cylinder_min_length_m must be > 0, got {self.cylinder_min_length_m!r}")
        if (self.l1_m is None) != (self.l2_m is None):
            raise ValueError("give both l1_m and l2_m, or neither (equal-arm reconstruction)")
        psi = math.radians(self.q_horizontal_deg + self.rest_angle_deg)
        if not 0.0 < psi < math.pi:
            raise ValueError(f"interior angle at rest {math.degrees(psi)!r}° is outside (0°, 180°)")
        l1, l2 = self.l1, self.l2
        c0 = math.sqrt(l1 * l1 + l2 * l2 - 2.0 * l1 * l2 * math.cos(psi))
        if abs(c0 - self.cylinder_min_length_m) > 1e-9:
            raise ValueError(
                f"l1_m={l1}, l2_m={l2} give a cylinder length {c0:.6f} m at the rest angle, "
                f"not cylinder_min_length_m={self.cylinder_min_length_m}"
            )

    def check_stroke(self, stroke_m: float) -> None:
        """Raise ValueError unless a cylinder of this stroke fits the chain.

        Parameters
        ----------
        stroke_m : float
            Cylinder stroke (m), e.g. ``CylinderParams.stroke_m``.

        Raises
        ------
        ValueError
            If the stroke is not > 0, or if the full stroke would straighten
            the chain (pin-to-pin length L1 + L2: eq. 5.37-5.39 are singular
            there).
        """
        if not stroke_m > 0.0:
            raise ValueError(f"stroke_m must be > 0, got {stroke_m!r}")
        l1, l2 = self.l1, self.l2
        cmax = self.cylinder_min_length_m + stroke_m
        if not cmax < l1 + l2:
            raise ValueError(f"full stroke {cmax} m would straighten the chain (L1+L2={l1 + l2} m)")

    # -- arm lengths -----------------------------------------------------
    @property
    def l1(self) -> float:
        """L1: boom pivot to cylinder base pin (m)."""
        if self.l1_m is not None:
            return float(self.l1_m)
        psi = math.radians(self.q_horizontal_deg + self.rest_angle_deg)
        return self.cylinder_min_length_m / (2.0 * math.sin(0.5 * psi))

    @property
    def l2(self) -> float:
        """L2: boom pivot to rod-eye pin (m)."""
        if self.l2_m is not None:
            return float(self.l2_m)
        return self.l1

    @property
    def x0(self) -> float:
        """Cylinder pin-to-pin length at x = 0, ``x0`` of eq. 5.34 (m)."""
        return self.cylinder_min_length_m

    @property
    def phi_q_rad(self) -> float:
        """Conversion Φ_q of eq. 5.32, q = Φ_q + θ (rad)."""
        return -(math.pi - math.radians(self.q_horizontal_deg))

    @property
    def rest_angle_rad(self) -> float:
        return math.radians(self.rest_angle_deg)

    # -- positions in the vertical plane of the boom ----------------------
    # Plane coordinates (X forward, Z up) with the boom pivot at the origin.
    def base_pin_xz(self) -> tuple[float, float]:
        """Cylinder base pin relative to the boom pivot, world plane (m)."""
        a1 = math.radians(self.a1_deg)
        return (self.l1 * math.sin(a1), -self.l1 * math.cos(a1))

    def rod_pin_boom(self) -> tuple[float, float]:
        """Rod-eye pin in boom-axis coordinates (along, up) (m)."""
        a2 = math.radians(self.a2_deg)
        return (self.l2 * math.cos(a2), -self.l2 * math.sin(a2))

    def rod_pin_xz(self, theta_rad: float) -> tuple[float, float]:
        """Rod-eye pin relative to the pivot for boom angle θ, world plane (m)."""
        u, w = self.rod_pin_boom()
        c, s = math.cos(theta_rad), math.sin(theta_rad)
        return (c * u - s * w, s * u + c * w)

    def cylinder_length(self, theta_rad: float) -> float:
        """Pin-to-pin cylinder length x + x0 for boom angle θ (m), eq. 5.34."""
        q = self.phi_q_rad + theta_rad
        l1, l2 = self.l1, self.l2
        return math.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * math.cos(q))

    def theta_at_stroke(self, x_m: float) -> float:
        """Boom angle θ (rad) for piston position x (m): eq. 5.34 inverted."""
        c = x_m + self.x0
        l1, l2 = self.l1, self.l2
        cos_q = (c * c - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        if not -1.0 <= cos_q <= 1.0:
            raise ValueError(f"x_m={x_m!r} is not reachable by this closed chain")
        # q lies in (-π, 0): the chain angles are clockwise (eq. 5.35-5.36).
        q = -math.acos(cos_q)
        return q - self.phi_q_rad

    def angle_range_rad(self, stroke_m: float) -> tuple[float, float]:
        """Boom angles θ (rad) at x = 0 and at x = ``stroke_m`` (the cylinder's stroke)."""
        return self.theta_at_stroke(0.0), self.theta_at_stroke(stroke_m)
