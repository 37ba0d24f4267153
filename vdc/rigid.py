"""Planar rigid-body parameters: the mass, centre-of-mass offset and inertia of one body.

The parameters of a rigid body's regressor (thesis eq. 5.33-5.35; the planar
reduction m, m r_x, m r_y, I_O), shared by every system's VDC and MJCF model.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RigidBodyParams:
    """Planar rigid-body parameters (Table 6.1 columns).

    Attributes
    ----------
    mass_kg : float
        m_A (kg).
    com_x_m, com_y_m : float
        Centre-of-mass offset from the body frame, in the frame (m).
    izz_kg_m2 : float
        Moment of inertia about the centre of mass, z axis (kg m²).
    """

    mass_kg: float
    com_x_m: float
    com_y_m: float
    izz_kg_m2: float

    def __post_init__(self) -> None:
        if not self.mass_kg > 0.0:
            raise ValueError(f"mass_kg must be > 0, got {self.mass_kg!r}")
        if not self.izz_kg_m2 > 0.0:
            raise ValueError(f"izz_kg_m2 must be > 0, got {self.izz_kg_m2!r}")

