"""The results of :mod:`systems.boom.studies.limits`: one periodic solution and one frequency's limit (SI units)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

__all__ = ["PeriodicSolution", "SineLimit", "limits_table"]


@dataclass(frozen=True)
class PeriodicSolution:
    """One converged (or not) periodic input and what the plant did with it (SI units, angles in rad).

    Attributes
    ----------
    amplitude_rad, frequency_hz : float
        The requested pure sine.
    coefficients : tuple of float
        (U0, a_1, b_1, ..., a_H, b_H) of the input (V).
    converged : bool
        Whether the residual fell below the tolerance.
    iterations : int
        Plant runs of the solve (the Jacobian's included).
    fundamental_rad : float
        Amplitude of θ's fundamental over the window.
    distortion : float
        RMS of θ's harmonics 2-10 over the fundamental's amplitude (-).
    mean_offset_rad, drift_rad : float
        Mean of θ minus θ0, and the fitted drift over the window.
    max_command_v : float
        Largest |u| over the window.
    min_p_a_pa, min_p_b_pa, max_p_a_pa, max_p_b_pa : float
        Chamber pressure extremes over the window (Pa gauge).
    refill_a_m3, refill_b_m3, spill_a_m3, spill_b_m3 : float
        Cavitation refill (≥ 0) and relief spill (≥ 0, a magnitude) of each chamber over the window.
    force_min_n, force_max_n : float
        Cylinder force extremes over the window (N).
    tip_deflection_amplitude_m : float
        Half the peak-to-peak of the tip's elastic deflection w over the window.
    violations : tuple of str
        The admissibility constraints it breaks ("valve command", "cavitation refill A/B",
        "relief spill A/B", "stroke end": the end stops touched); empty when admissible.
    """

    amplitude_rad: float
    frequency_hz: float
    coefficients: tuple
    converged: bool
    iterations: int
    fundamental_rad: float
    distortion: float
    mean_offset_rad: float
    drift_rad: float
    max_command_v: float
    min_p_a_pa: float
    min_p_b_pa: float
    max_p_a_pa: float
    max_p_b_pa: float
    refill_a_m3: float
    refill_b_m3: float
    spill_a_m3: float
    spill_b_m3: float
    force_min_n: float
    force_max_n: float
    tip_deflection_amplitude_m: float
    violations: tuple = ()

    @property
    def admissible(self) -> bool:
        """Converged to a pure sine and no constraint broken."""
        return self.converged and not self.violations


@dataclass(frozen=True)
class SineLimit:
    """The largest admissible pure-sine amplitude at one frequency.

    Attributes
    ----------
    frequency_hz : float
    amplitude_rad : float
        Largest admissible amplitude found (the bracket's lower end).
    upper_rad : float
        Smallest inadmissible amplitude found (the bracket's upper end).
    mechanism : str
        The constraint(s) broken at ``upper_rad``.
    at_limit : PeriodicSolution
        The solution at ``amplitude_rad``.
    runs : int
        Plant runs spent.
    """

    frequency_hz: float
    amplitude_rad: float
    upper_rad: float
    mechanism: str
    at_limit: PeriodicSolution
    runs: int

    @property
    def amplitude_deg(self) -> float:
        return math.degrees(self.amplitude_rad)

    def as_dict(self) -> dict:
        d = asdict(self)
        d["amplitude_deg"] = self.amplitude_deg
        d["upper_deg"] = math.degrees(self.upper_rad)
        return d


def limits_table(limits) -> str:
    """Markdown of the measured limits."""
    out = ["| frequency (Hz) | " + " | ".join(f"{s.frequency_hz:g}" for s in limits) + " |",
           "|---|" + "---|" * len(limits),
           "| pure-sine limit, plant open loop (°) | " + " | ".join(f"{s.amplitude_deg:.3f}" for s in limits) + " |",
           "| limiting mechanism | " + " | ".join(s.mechanism for s in limits) + " |",
           "| distortion at the limit (%) | " + " | ".join(f"{100 * s.at_limit.distortion:.2f}" for s in limits)
           + " |",
           "| max \\|u\\| at the limit (V) | " + " | ".join(f"{s.at_limit.max_command_v:.2f}" for s in limits) + " |",
           "| min p_a / p_b at the limit (bar) | "
           + " | ".join(f"{s.at_limit.min_p_a_pa / 1e5:.1f} / {s.at_limit.min_p_b_pa / 1e5:.1f}" for s in limits)
           + " |",
           "| max p_a / p_b at the limit (bar) | "
           + " | ".join(f"{s.at_limit.max_p_a_pa / 1e5:.1f} / {s.at_limit.max_p_b_pa / 1e5:.1f}" for s in limits)
           + " |"]
    return "\n".join(out)
