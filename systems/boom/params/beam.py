"""The flexible boom: section, material, length, tip load, structural damping."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from systems.boom.params.geometry import ClosedChainGeometry


@dataclass(frozen=True)
class BeamSection:
    """Square hollow section (thesis Ch. 2: Strenx Tube 700MH 60×60×3 mm).

    Corners are taken as sharp (the nominal outer radius of a cold-formed
    tube is ignored); that overestimates the area by ~4 % and I by ~2 % versus
    the catalogue's rounded-corner section.
    """

    outer_m: float = 0.060
    wall_m: float = 0.003

    def __post_init__(self) -> None:
        if not self.outer_m > 0.0:
            raise ValueError(f"outer_m must be > 0, got {self.outer_m!r}")
        if not 0.0 < self.wall_m < 0.5 * self.outer_m:
            raise ValueError(f"wall_m must be in (0, outer_m/2), got {self.wall_m!r}")

    @property
    def area_m2(self) -> float:
        inner = self.outer_m - 2.0 * self.wall_m
        return self.outer_m**2 - inner**2

    @property
    def second_moment_m4(self) -> float:
        """Area moment of inertia about the bending axis, I (m⁴)."""
        inner = self.outer_m - 2.0 * self.wall_m
        return (self.outer_m**4 - inner**4) / 12.0


@dataclass(frozen=True)
class Material:
    """Strenx 700MH: E = 210 GPa (thesis Sec. 6.3), ρ = 7850 kg/m³ (SSAB data)."""

    youngs_modulus_pa: float = 210e9
    density_kg_m3: float = 7850.0

    def __post_init__(self) -> None:
        if not self.youngs_modulus_pa > 0.0:
            raise ValueError(f"youngs_modulus_pa must be > 0, got {self.youngs_modulus_pa!r}")
        if not self.density_kg_m3 > 0.0:
            raise ValueError(f"density_kg_m3 must be > 0, got {self.density_kg_m3!r}")


@dataclass(frozen=True)
class TipLoad:
    """The load bolted near the boom tip (thesis Ch. 2: 60 kg).

    Its shape is not given; it is reconstructed as a solid steel cube of that
    mass (side 0.197 m) centred on the beam axis at the free end, which gives
    the tip rotary inertia I_t of eq. 4.25-4.26.
    """

    mass_kg: float = 60.0
    side_m: float | None = None
    density_kg_m3: float = 7850.0

    def __post_init__(self) -> None:
        if not self.mass_kg >= 0.0:
            raise ValueError(f"mass_kg must be >= 0, got {self.mass_kg!r}")
        if self.side_m is not None and not self.side_m > 0.0:
            raise ValueError(f"side_m must be > 0, got {self.side_m!r}")

    @property
    def side(self) -> float:
        """Cube side (m)."""
        if self.side_m is not None:
            return float(self.side_m)
        return (self.mass_kg / self.density_kg_m3) ** (1.0 / 3.0)

    @property
    def rotary_inertia_kg_m2(self) -> float:
        """I_t about its centre, bending axis (kg m²): m s²/6 for a cube."""
        return self.mass_kg * self.side**2 / 6.0


@dataclass(frozen=True)
class BoomParams:
    """The 4.5 m flexible boom (thesis Ch. 2).

    ``total_length_m`` runs from the boom pivot to the free end.  The part
    between the pivot and the cylinder attachment section is rigid (it is
    clamped there, thesis Sec. 4.6) and belongs to the boom link {B11}; the
    rest, ``flexible_length_m(geometry)``, is the Euler-Bernoulli beam.

    ``damping_ratios`` are the modal damping ratios of modes 1 and 2 that fix
    the Rayleigh coefficients of eq. 4.35.  The thesis gives no values; 1 %
    is a typical value for a welded steel structure with a bolted load
    (reconstructed).
    """

    total_length_m: float = 4.5
    section: BeamSection = field(default_factory=BeamSection)
    material: Material = field(default_factory=Material)
    tip: TipLoad = field(default_factory=TipLoad)
    damping_ratios: tuple[float, float] = (0.01, 0.01)

    def __post_init__(self) -> None:
        if not self.total_length_m > 0.0:
            raise ValueError(f"total_length_m must be > 0, got {self.total_length_m!r}")
        if len(self.damping_ratios) != 2 or not all(0.0 <= z < 1.0 for z in self.damping_ratios):
            raise ValueError(f"damping_ratios must be two values in [0, 1), got {self.damping_ratios!r}")

    @property
    def bending_stiffness_n_m2(self) -> float:
        """EI (N m²)."""
        return self.material.youngs_modulus_pa * self.section.second_moment_m4

    @property
    def mass_per_length_kg_m(self) -> float:
        """ρ of the thesis' Ch. 4 notation: mass per unit length (kg/m)."""
        return self.material.density_kg_m3 * self.section.area_m2

    def with_tip_mass(self, mass_kg: float) -> "BoomParams":
        """The same boom carrying a tip load of ``mass_kg`` (its cube, and so I_t, follow the mass)."""
        return replace(self, tip=replace(self.tip, mass_kg=float(mass_kg)))

    def clamp_offset_m(self, geometry: ClosedChainGeometry) -> float:
        """Distance from the pivot to the clamped section, along the boom (m)."""
        return geometry.rod_pin_boom()[0]

    def flexible_length_m(self, geometry: ClosedChainGeometry) -> float:
        """Length of the flexible span, clamp to free end (m)."""
        length = self.total_length_m - self.clamp_offset_m(geometry)
        if not length > 0.0:
            raise ValueError(
                f"total_length_m={self.total_length_m} leaves no flexible span beyond the clamp"
            )
        return length
