"""What the crane's controller may read: encoders and pressure transmitters (seed 001 Sec. VI-A)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class CraneMeasurements:
    """One sample of the crane's sensors (SI).

    Attributes
    ----------
    t_s : float
        Sample time (s).
    q1_rad, q2_rad : float
        Encoder readings: boom angle from X and jib angle relative to the boom (rad, quantised).
    p_a_pa, p_b_pa : (float, float)
        Piston- and rod-side chamber pressures of cylinders 1 and 2 (Pa gauge, transmitter readings).
    p_s_pa : (float, float)
        Supply pressure at each valve (Pa gauge, transmitter readings).
    u_applied_v : (float, float)
        Valve voltages applied over the last period (V).
    """

    t_s: float
    q1_rad: float
    q2_rad: float
    p_a_pa: tuple[float, float]
    p_b_pa: tuple[float, float]
    p_s_pa: tuple[float, float]
    u_applied_v: tuple[float, float] = (0.0, 0.0)
