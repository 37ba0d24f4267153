"""The VDC's gains as values (seed 002 Sec. 4, Remark 4.1).

GIVEN by seed 002: Fig. 2 ``A_f = 0.0005``, ``C_f = 8`` (z); Figs. 3-4
``Λ = diag(3, 3, 15)``, ``A_f = diag(0.00025, 0.005, 0.005)``,
``C_f = diag(8, 10, 10)``.  Everything else (the link and object gains K, the
joint gains k_J, A_m, C_m, Z, the update gains and bounds of the 102 + 16
adapted parameters) the paper does not print: "set approximately to half of
their critical values that start to make the system chatter" (Remark 4.1).
CHOSEN here as stated in each field; ``systems/kuka/studies/chatter.py``
measures the chatter thresholds of the gains it scans.

The numbers in the fields' notes were measured with the settings of their time;
issue 23 lowered k_J of axes 2-3 and added ``coulomb_desired_velocity_rad_s``
(0 lifted samples in Figs. 2-4): its measurements are in ``docs/kuka.md``,
"Contact: lifted samples", reproduced by ``systems/kuka/studies/contact_lift.py``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

__all__ = ["VDCSettings", "GAIN_SETS"]


def _vec(name, x, n, *, positive=True, allow_zero=False):
    try:
        t = tuple(float(v) for v in x)
    except TypeError:
        raise ValueError(f"VDCSettings.{name} must be {n} numbers, got {x!r}") from None
    if len(t) != n or not all(math.isfinite(v) for v in t):
        raise ValueError(f"VDCSettings.{name} must be {n} finite numbers, got {x!r}")
    if positive and any((v < 0.0) if allow_zero else (v <= 0.0) for v in t):
        raise ValueError(f"VDCSettings.{name} must be {'>= 0' if allow_zero else '> 0'}, got {x!r}")
    return t


@dataclass(frozen=True)
class VDCSettings:
    """Gains of the KUKA 361 VDC (seed 002 eq. 8, 13-14, 18, 21, 24-27).

    Attributes
    ----------
    name : str
        The gain set's name (for metrics.json).
    lambda_per_s : 3 floats
        Λ of ``χ_r = χ_d + Λ E`` (Sec. 4), for x, y (1/s) and yaw (1/s). Paper (Figs. 3-4): 3, 3, 15.
    a_f : 3 floats
        A_f for f_z ((m/s)/N), m_x, m_y ((rad/s)/(N m)) (eq. 26). Paper: Fig. 2 0.0005 (z); Figs. 3-4
        0.00025, 0.005, 0.005.
    c_f_per_s : 3 floats
        C_f (1/s) (eq. 24). Paper: Fig. 2 8 (z); Figs. 3-4 8, 10, 10.
    a_m : 3 floats
        A_m for the motion space (eq. 26); CHOSEN (not printed).
    c_m_per_s : 3 floats
        C_m (1/s) (eq. 24); CHOSEN.
    dead_zone : 3 floats
        Z (N, N, N m) (eq. 25); CHOSEN above the sensor's noise and quantisation.
    link_gain : 6 floats
        Diagonal of every link's K_{B_k} (N s/m ×3, N m s/rad ×3) (eq. 8 for a link); CHOSEN.
    object_gain : 6 floats
        Diagonal of K_O (eq. 8); CHOSEN.
    joint_gain : 6 floats
        k_kᴶ (N m s/rad) (eq. 18); CHOSEN.  Axes 2 and 3 at 200 and 125 (were 800 and 200): k_J acts on
        the drives' encoder-differenced velocity, and one encoder count (2π/(4096 |N|) over 2.5 ms,
        through the 50 Hz filter) is a torque step of k_J · 3.2e-3 rad/s = 2.6 N m on axis 2 at 800,
        i.e. a ±3-4 N sample-to-sample scatter of the true contact force on the rigid plate that alone
        made the max |F − 40 N| of the Y move 11.5 % (``docs/kuka.md``, "Contact: lifted samples").
    joint_update : 4 floats
        Update gains of ``[I*, k_c, k_v, d]`` (eq. 21) relative to k_kᴶ: ``c_kjᴶ = joint_update_j · k_kᴶ``;
        CHOSEN.  The d column (30 k_J, a PI zero at 30 rad/s) absorbs the friction the model misses
        while the wrist turns; with 10 k_J the end-effector arrived tilted and rocked between ball
        pairs after touch-down (46 samples off in Fig. 2 with the wrist gains at a third).
    link_update : float
        Update gain of every element of a link's θ (eq. 13 for a link), (unit of θ)²/(W s); CHOSEN.
    object_update : float
        Update gain of θ_O and θ_m (eq. 13-14); CHOSEN.
    link_bound_relative : float
        Bounds of a link's θ: ``θ ∓ (rel |θ| + floor)`` (Remark 4.2: "chosen manually"); CHOSEN.
    joint_bound_relative : float
        Bounds of ``I*, k_c, k_v``: ``(1 ∓ rel)`` × prior; CHOSEN.
    bias_bound_n_m : 6 floats
        Bounds ``± d_max`` of the joint biases d_k (N m); CHOSEN.
    coulomb_velocity_rad_s : 6 floats
        ``sign(q̇)`` of eq. 19 is evaluated as ``tanh(q̇ / v)`` with this v per joint (0: the paper's sign); the
        encoder-differenced velocity at rest is quantisation noise, and a sign of noise would chatter
        the joints by ±k_c.  CHOSEN 0.05 rad/s: in contact (q̇_r ≈ 0, moved by the moment loop's
        A_f m ~ mrad/s) a smaller v turned that noise into ±N m at the wrist that rocked the
        end-effector between ball pairs (0.01 rad/s: a ball off the plate in 96 % of the last second
        of a 5 s contact run; 0.05: none).
    coulomb_on_required : bool
        True: the Coulomb column of eq. 19 uses the *required* rate ``q̇_kr`` (noise-free; its sign
        is the motion's intended direction); False: the measured ``q̇_k`` as printed.  With the
        measured rate (encoder quantisation ~1e-5 rad, differenced at 400 Hz) the compensation
        either chatters at rest (small v) or lags the plant's friction by several N m while a wrist
        joint turns slowly (large v), and the wrist drifted 5 mrad/s during the approach.
    coulomb_desired_velocity_rad_s : float
        v_d > 0: the Coulomb column of eq. 19 is ``s_d + (1 − |s_d|) s_r`` with ``s_d = tanh(q̇_kd / v_d)``,
        q̇_kd the *desired* joint rate ``J⁻¹ T χ_d`` (the prefiltered motion reference alone, noise-free)
        and ``s_r`` the sign above: while the task moves, the full ±k_c in the intended direction (the
        plant's friction saturates at 0.01 rad/s; the rate-based sign at v = 0.05 rad/s gives 66 % of k_c
        at 0.04 rad/s, 20 % at 0.01 rad/s: a wandering torque mismatch of several N m during the Y
        move, the force wander of Figs. 3-4 and the rocking at the stop); at rest the sign above unchanged.  0: off.  CHOSEN 0.01 rad/s (measured in ``docs/kuka.md``).
    reference_filter_s : float
        Time constant τ of a critically damped prefilter on the motion reference (x, y, yaw):
        ``p̈ = (x_d − p)/τ² + 2 (ẋ_d − ṗ)/τ`` (tracks ramps without lag; 0: none).  CHOSEN
        0.3 s: the scenarios' velocity steps (0 → 30 mm/s at 20 s, back at 27 s) otherwise put a
        one-sample q̈_r of ~3 m/s² into the feed-forward, which saturated the drives (5.1 A) and
        lifted balls (kuka-hybrid: 228 samples with a ball off; τ = 0.1 s: 169; 0.3 s: 17, at the
        price of a 3.9 mm transient lag of y behind the unfiltered reference); seed 002 does not
        say how its Y motion started.
    contact_feedforward : float
        φ_fr of eq. 9 as this fraction of the desired wrench φ_fd.  1 (CHOSEN): eq. 9 as printed,
        φ_fr the required contact wrench at all times; 0: the text's "(φ_fr = 0 in (9))" for the
        approach read as always, the force then built only by the velocity error and d̂.  Measured
        with 0 against 1: balls off after touch-down 23 against 11 samples (Fig. 2), 17 against 3
        (Figs. 3-4); first touch → all three on the 5.5° plate 9.72 s against 8.98 s; the approach
        speed is A_f·F_d either way (d̂ takes up the feed-forward before touch-down).
    """

    name: str = "fig3"
    lambda_per_s: tuple = (3.0, 3.0, 15.0)
    a_f: tuple = (0.00025, 0.005, 0.005)
    c_f_per_s: tuple = (8.0, 10.0, 10.0)
    a_m: tuple = (0.0002, 0.0002, 0.002)
    c_m_per_s: tuple = (10.0, 10.0, 10.0)
    dead_zone: tuple = (1.0, 1.0, 0.1)
    link_gain: tuple = (20.0, 20.0, 20.0, 2.0, 2.0, 2.0)
    object_gain: tuple = (200.0, 200.0, 200.0, 5.0, 5.0, 5.0)
    joint_gain: tuple = (300.0, 200.0, 125.0, 100.0, 100.0, 60.0)
    joint_update: tuple = (0.01, 0.5, 0.5, 30.0)
    link_update: float = 0.01
    object_update: float = 0.01
    link_bound_relative: float = 0.3
    joint_bound_relative: float = 0.5
    bias_bound_n_m: tuple = (150.0, 250.0, 80.0, 20.0, 20.0, 15.0)
    coulomb_velocity_rad_s: tuple = (0.05,) * 6
    coulomb_on_required: bool = True
    coulomb_desired_velocity_rad_s: float = 0.01
    reference_filter_s: float = 0.3
    contact_feedforward: float = 1.0

    def __post_init__(self) -> None:
        for name in ("lambda_per_s", "a_f", "c_f_per_s", "c_m_per_s"):
            object.__setattr__(self, name, _vec(name, getattr(self, name), 3))
        for name in ("a_m", "dead_zone"):
            object.__setattr__(self, name, _vec(name, getattr(self, name), 3, allow_zero=True))
        for name in ("link_gain", "object_gain", "joint_gain"):
            object.__setattr__(self, name, _vec(name, getattr(self, name), 6, allow_zero=True))
        object.__setattr__(self, "joint_update", _vec("joint_update", self.joint_update, 4))
        object.__setattr__(self, "bias_bound_n_m", _vec("bias_bound_n_m", self.bias_bound_n_m, 6, allow_zero=True))
        for name in ("link_update", "object_update"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"VDCSettings.{name} must be a finite number > 0, got {v!r}")
        object.__setattr__(self, "coulomb_velocity_rad_s",
                           _vec("coulomb_velocity_rad_s", self.coulomb_velocity_rad_s, 6, allow_zero=True))
        if not isinstance(self.coulomb_on_required, bool):
            raise ValueError(f"VDCSettings.coulomb_on_required must be true or false, got {self.coulomb_on_required!r}")
        for name in ("link_bound_relative", "joint_bound_relative", "contact_feedforward", "reference_filter_s",
                     "coulomb_desired_velocity_rad_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f"VDCSettings.{name} must be a finite number >= 0, got {v!r}")
        if self.joint_bound_relative > 1.0:
            raise ValueError(f"VDCSettings.joint_bound_relative must be <= 1, got {self.joint_bound_relative!r}")

    def replace(self, **changes) -> "VDCSettings":
        """A copy with ``changes`` (checked)."""
        return dataclasses.replace(self, **changes)


#: Named gain sets: the paper's Fig. 2 (force regulation) and Figs. 3-6 (hybrid, inclined).
GAIN_SETS = {
    "fig2": VDCSettings(name="fig2", a_f=(0.0005, 0.005, 0.005), c_f_per_s=(8.0, 10.0, 10.0)),
    "fig3": VDCSettings(name="fig3"),
    "fig5": VDCSettings(name="fig5"),  # Figs. 5-6 use the gains of Figs. 3-4 (Sec. 4)
}
