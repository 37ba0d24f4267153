"""Description of the rotating flexible beam (thesis Sec. 4.3, eq. 4.1-4.4).

The beam is a uniform Euler-Bernoulli beam of flexible span ``l`` clamped at
a distance ``l0`` from the rotation axis (the radius of the "centre body" of
eq. 4.1, here the rigid boom root between the pivot and the cylinder
attachment, Sec. 4.6), carrying a tip body of mass ``m_tip`` and rotary
inertia ``I_t`` at its free end, and rotating with a hub of inertia ``I_c``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from fem._validate import check_real as _check_real



@dataclass(frozen=True)
class BeamFE:
    """A uniform rotating Euler-Bernoulli beam with tip body and hub.

    Parameters
    ----------
    length_m : float
        Flexible span ``l`` from the clamped section to the free end (m).
    bending_stiffness_n_m2 : float
        Bending stiffness ``EI`` (N m²).
    mass_per_length_kg_m : float
        Mass per unit length ``ρ`` of the thesis' Ch. 4 notation (kg/m).
    tip_mass_kg : float, optional
        Tip body mass ``m_tip`` at the free end, on the beam axis (kg).
    tip_inertia_kg_m2 : float, optional
        Rotary inertia ``I_t`` of the tip body about its centre (kg m²),
        eq. 4.1, 4.4, 4.25-4.26.
    hub_radius_m : float, optional
        ``l0`` of eq. 4.1-4.3: distance from the rotation axis to the
        clamped section (m).
    hub_inertia_kg_m2 : float, optional
        ``I_c`` of eq. 4.1 / 4.15: inertia of the centre body about the
        rotation axis (kg m²).

    Raises
    ------
    ValueError
        If a value is not finite, ``length_m``, ``bending_stiffness_n_m2`` or
        ``mass_per_length_kg_m`` is not > 0, or another value is negative.
        The message names the offending field and value.
    """

    length_m: float
    bending_stiffness_n_m2: float
    mass_per_length_kg_m: float
    tip_mass_kg: float = 0.0
    tip_inertia_kg_m2: float = 0.0
    hub_radius_m: float = 0.0
    hub_inertia_kg_m2: float = 0.0

    def __post_init__(self) -> None:
        for name, positive in (
            ("length_m", True),
            ("bending_stiffness_n_m2", True),
            ("mass_per_length_kg_m", True),
            ("tip_mass_kg", False),
            ("tip_inertia_kg_m2", False),
            ("hub_radius_m", False),
            ("hub_inertia_kg_m2", False),
        ):
            object.__setattr__(self, name, _check_real(name, getattr(self, name), positive=positive))

    @classmethod
    def from_boom(
        cls,
        boom: Any,
        geometry: Any,
        *,
        point_tip: bool = False,
        hub_inertia_kg_m2: float = 0.0,
    ) -> "BeamFE":
        """The project's boom as a clamped rotating beam.

        Parameters
        ----------
        boom : systems.boom.params.BoomParams (or any object with its fields)
            Section, material, total length and tip load.
        geometry : systems.boom.params.ClosedChainGeometry (likewise)
            Fixes the clamped section (the rod-eye pin, thesis Sec. 4.6).
        point_tip : bool, optional
            If True the tip load is a point mass (``I_t = 0``); otherwise its
            rotary inertia ``boom.tip.rotary_inertia_kg_m2`` is kept.
        hub_inertia_kg_m2 : float, optional
            ``I_c`` (kg m²).  Default 0: the rigid root and the closed chain
            are modelled elsewhere (systems.boom.params.rigid / mjcf).

        Returns
        -------
        BeamFE
            ``length_m = boom.flexible_length_m(geometry)``,
            ``hub_radius_m = boom.clamp_offset_m(geometry)``.
        """
        tip = boom.tip
        return cls(
            length_m=boom.flexible_length_m(geometry),
            bending_stiffness_n_m2=boom.bending_stiffness_n_m2,
            mass_per_length_kg_m=boom.mass_per_length_kg_m,
            tip_mass_kg=tip.mass_kg,
            tip_inertia_kg_m2=0.0 if point_tip else tip.rotary_inertia_kg_m2,
            hub_radius_m=boom.clamp_offset_m(geometry),
            hub_inertia_kg_m2=hub_inertia_kg_m2,
        )

    # -- derived quantities ------------------------------------------------
    @property
    def outer_radius_m(self) -> float:
        """Distance from the rotation axis to the free end, ``l0 + l`` (m)."""
        return self.hub_radius_m + self.length_m

    @property
    def beam_mass_kg(self) -> float:
        """Mass of the flexible span, ``ρ l`` (kg)."""
        return self.mass_per_length_kg_m * self.length_m

    @property
    def mass_ratio(self) -> float:
        """Tip-to-beam mass ratio ``r = m_tip / (ρ l)`` (-)."""
        return self.tip_mass_kg / self.beam_mass_kg

    @property
    def rigid_inertia_kg_m2(self) -> float:
        """Moment of inertia of hub + beam + tip about the rotation axis (kg m²).

        ``ρ((l0+l)³ - l0³)/3 + m_tip (l0+l)² + I_t + I_c``: the rigid term
        ``I_c + M_θθ`` of eq. 4.15 / 4.27 in closed form.
        """
        l0, lt = self.hub_radius_m, self.outer_radius_m
        return (
            self.mass_per_length_kg_m * (lt**3 - l0**3) / 3.0
            + self.tip_mass_kg * lt**2
            + self.tip_inertia_kg_m2
            + self.hub_inertia_kg_m2
        )
