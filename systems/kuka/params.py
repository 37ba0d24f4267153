"""Parameters of seed 002's KUKA 361 six-joint arm (SI, units in the names); plain Python, no MuJoCo.

Where the numbers come from (``docs/kuka.md`` has the reasoning in full)
-----------------------------------------------------------------------
GIVEN by seed 002 (Sec. 4): L2 = 0.48 m, L3 = 0.645 m; robot 300 kg, payload
8 kg; Coulomb friction of axes 1-3 about 40, 35, 15 N m; 400 Hz feedback,
100 Hz dynamics; a SCHUNK F450/T45 wrist sensor (450 N / 45 N m); three ball
bearings on a 10 mm steel plate.

PUBLISHED by KU Leuven for the same robot (``orocos-toolchain/ocl``, branch
``ocl-1.0-svn``, ``hardware/kuka/``; cited below as "OCL"):

* ``Kuka361Kinematics.hpp``: L1 = 1.020 m, L2 = 0.480 m, L3 = 0.645 m, L6 = 0.120 m,
  the ZXXZXZ "equivalent" kinematics (``Kuka361Kinematics.cpp``, ``JntToCart``);
* ``Kuka361nAxesTorqueController.cpp``: gear ratios ``KUKA361_CONV1..6``, encoder
  4096 counts per motor revolution, torque constants (``KUKA361_KM`` / gear);
* ``cpf/Kuka361nAxesTorqueController.cpf``: current limits 5.1 A on all axes;
* ``kuka361InvDynnf.cpp``: the identified joint-space model ``Y_LS`` / ``Y_LS2``
  (mass matrix, gravity, the axis-2 spring, friction, offsets), transcribed in
  :mod:`systems.kuka.identified`.

RECONSTRUCTED here: link masses, centres of mass and inertias (fitted to the
identified model by :mod:`systems.kuka.studies.fit_inertia`; the defaults
below are that fit's output), rotor inertias of motors 1, 2, 4-6, the joint
limits, the end-effector and the plate placement.

Frames
------
Every link frame has identity orientation at q = 0 (the arm straight up,
singular).  Joint 1 turns about z (up), joints 2, 3 and 5 about −x, joints 4
and 6 about z, so that, as in OCL's ``JntToCart``, a positive q2 tips the arm
toward +y at q1 = 0.  The wrist is spherical (the ZXZ equivalent of the real
"DWH" wrist, OCL ``calc_eq``): links 4-6 share the wrist centre as origin.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

__all__ = ["LinkParams", "DriveParams", "EndEffectorParams", "PlateParams", "SpringParams", "KukaParams",
           "SensorParams", "spring_torque_nm", "CONTROL_PERIOD_S", "DYNAMICS_PERIOD_S", "TIMESTEP_S",
           "GRAVITY_M_S2"]

#: Gravity (m/s²); OCL's identified model uses the same (``g1 = 9.81``).
GRAVITY_M_S2 = 9.81
#: Feedback period (s): 400 Hz, seed 002 Sec. 4.
CONTROL_PERIOD_S = 0.0025
#: Dynamics / adaptation / kinematics / force-filter period (s): 100 Hz, seed 002 Sec. 4.
DYNAMICS_PERIOD_S = 0.01
#: Default physics step (s): five per control period; the contact's time constant is 2 of them.
TIMESTEP_S = 0.0005


def _finite(owner: str, name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
    return float(value)


def _vector(owner: str, name: str, value, n: int) -> tuple:
    try:
        items = tuple(value)
    except TypeError:
        raise ValueError(f"{owner}.{name} must be {n} numbers, got {value!r}") from None
    if len(items) != n:
        raise ValueError(f"{owner}.{name} must have {n} entries, got {value!r}")
    return tuple(_finite(owner, name, v) for v in items)


def _positive(owner: str, name: str, value) -> float:
    v = _finite(owner, name, value)
    if not v > 0.0:
        raise ValueError(f"{owner}.{name} must be > 0, got {value!r}")
    return v


def check_inertia(owner: str, mass_kg: float, inertia_kg_m2: tuple) -> None:
    """``ValueError`` unless the COM inertia (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) is physical.

    Physical: positive definite and its principal moments satisfy the
    triangle inequalities (a real mass distribution; the second-moment
    matrix Σ = tr(I)/2·1 − I is positive semi-definite).
    """
    import numpy as np

    ixx, iyy, izz, ixy, ixz, iyz = inertia_kg_m2
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    principal = np.linalg.eigvalsh(inertia)
    tol = 1e-12 * max(1.0, float(principal.max()))
    if principal.min() <= 0.0:
        raise ValueError(f"{owner}: inertia {inertia_kg_m2!r} is not positive definite (principal {principal})")
    a, b, c = principal
    if a + b < c - tol:
        raise ValueError(f"{owner}: principal inertias {principal} violate the triangle inequality")
    if not mass_kg > 0.0:
        raise ValueError(f"{owner}: mass must be > 0, got {mass_kg!r}")


@dataclass(frozen=True)
class LinkParams:
    """One rigid link of the arm (its frame: identity orientation at q = 0).

    Attributes
    ----------
    name : str
        ``link1`` .. ``link6`` (the MuJoCo body name).
    pos_m : tuple of 3 float
        Origin of this link's frame in its parent's frame at q = 0 (m); the
        joint sits at the origin.
    axis : tuple of 3 float
        Unit joint axis in the link's own frame.
    mass_kg : float
    com_m : tuple of 3 float
        Centre of mass in the link frame (m).
    inertia_kg_m2 : tuple of 6 float
        (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the COM, link axes (kg m²).
    """

    name: str
    pos_m: tuple
    axis: tuple
    mass_kg: float
    com_m: tuple
    inertia_kg_m2: tuple

    def __post_init__(self) -> None:
        owner = f"LinkParams({self.name!r})"
        object.__setattr__(self, "pos_m", _vector(owner, "pos_m", self.pos_m, 3))
        axis = _vector(owner, "axis", self.axis, 3)
        if abs(math.sqrt(sum(a * a for a in axis)) - 1.0) > 1e-9:
            raise ValueError(f"{owner}.axis must be a unit vector, got {self.axis!r}")
        object.__setattr__(self, "axis", axis)
        object.__setattr__(self, "mass_kg", _positive(owner, "mass_kg", self.mass_kg))
        object.__setattr__(self, "com_m", _vector(owner, "com_m", self.com_m, 3))
        object.__setattr__(self, "inertia_kg_m2", _vector(owner, "inertia_kg_m2", self.inertia_kg_m2, 6))
        check_inertia(owner, self.mass_kg, self.inertia_kg_m2)


@dataclass(frozen=True)
class DriveParams:
    """One joint drive: a current-controlled DC motor behind a gear.

    Attributes
    ----------
    gear_ratio : float
        Motor turns per joint turn, signed as published (OCL ``KUKA361_CONVk``).
        The sign only says how the motor turns; the link torque of a current
        i is |N| K_t i in the joint's positive direction (the drive's sign
        convention is absorbed in the amplifier).
    torque_constant_nm_a : float
        K_t (N m/A), motor side (OCL ``KUKA361_KM`` / gear).
    rotor_inertia_kg_m2 : float
        Rotor (plus first gear stage) inertia, motor side (kg m²); MuJoCo's
        armature is this × N².
    coulomb_nm : float
        Coulomb friction, link side (N m), OCL ``Y_LS``/``Y_LS2``.
    viscous_nm_s_rad : float
        Viscous friction, link side (N m s/rad), same source.
    offset_nm : float
        The constant joint torque d_k of the identified model (N m), same
        source: the torque the drive needs beyond the rigid dynamics and the
        friction at rest (amplifier offset, cable forces); the plant applies
        −offset_nm.
    current_limit_a : float
        Motor current limit ±i_max (A), OCL's ``currentLimits``.
    encoder_counts_per_rev : int
        Counts per motor revolution (OCL ``KUKA361_ENC_RES``).
    friction_velocity_rad_s : float
        Velocity scale of the regularised Coulomb law k_c tanh(q̇ / v_s) (rad/s, link side).
        RECONSTRUCTED: OCL's ``SSIGN2(a, b) = tanh(1.5 a/b)``; 0.01 rad/s keeps it stiff but resolvable at 0.5 ms.
    """

    gear_ratio: float
    torque_constant_nm_a: float
    rotor_inertia_kg_m2: float
    coulomb_nm: float
    viscous_nm_s_rad: float
    offset_nm: float = 0.0
    current_limit_a: float = 5.1
    encoder_counts_per_rev: int = 4096
    friction_velocity_rad_s: float = 0.01

    def __post_init__(self) -> None:
        owner = "DriveParams"
        g = _finite(owner, "gear_ratio", self.gear_ratio)
        if abs(g) < 1.0:
            raise ValueError(f"{owner}.gear_ratio must be at least 1 in magnitude, got {self.gear_ratio!r}")
        for name in ("torque_constant_nm_a", "rotor_inertia_kg_m2", "current_limit_a", "friction_velocity_rad_s"):
            _positive(owner, name, getattr(self, name))
        for name in ("coulomb_nm", "viscous_nm_s_rad"):
            if _finite(owner, name, getattr(self, name)) < 0.0:
                raise ValueError(f"{owner}.{name} must be >= 0, got {getattr(self, name)!r}")
        _finite(owner, "offset_nm", self.offset_nm)
        c = self.encoder_counts_per_rev
        if isinstance(c, bool) or not isinstance(c, int) or c < 1:
            raise ValueError(f"{owner}.encoder_counts_per_rev must be a positive int, got {c!r}")

    @property
    def armature_kg_m2(self) -> float:
        """Reflected rotor inertia on the joint, J_rotor N² (kg m²)."""
        return self.rotor_inertia_kg_m2 * self.gear_ratio**2

    @property
    def torque_per_amp_nm_a(self) -> float:
        """Link torque per motor amp, |N| K_t (N m/A)."""
        return abs(self.gear_ratio) * self.torque_constant_nm_a

    @property
    def quantum_rad(self) -> float:
        """One encoder count as a link angle (rad): 2π / (counts · |N|)."""
        return 2.0 * math.pi / (self.encoder_counts_per_rev * abs(self.gear_ratio))


@dataclass(frozen=True)
class EndEffectorParams:
    """The end-effector (seed 002's "object"): the F/T sensor's tool side, a flange disc, three ball bearings.

    RECONSTRUCTED (seed 002 gives only "three ball bearings located at the
    end-effector"): an aluminium disc carrying three ball transfer units on a
    circle; ``docs/kuka.md``.

    Attributes
    ----------
    pos_m : tuple of 3 float
        Origin of the end-effector frame = the sensor point C, in link6's frame (m):
        the flange, L6 = 0.120 m past the wrist centre (OCL).
    mass_kg : float
    com_m : tuple of 3 float
        In the EE frame (m).
    inertia_kg_m2 : tuple of 6 float
        About the COM, EE axes (kg m²).
    ball_radius_m : float
        10 mm (a ball transfer unit's ball; RECONSTRUCTED).
    ball_circle_radius_m : float
        Radius of the circle of the ball centres about the EE z axis (m).
        RECONSTRUCTED from Fig. 5: one ball alone on the 5.5° plate carries the
        40 N and gives "−2.5 N m around X", a lever of 2.5 / 40 = 62.5 mm, so the
        first ball sits on the circle's y-extreme and the radius is 62.5 mm.
    ball_angles_rad : tuple of 3 float
        Angles of the balls about the EE z axis, from the EE x axis (rad): ball 1
        at 180° (the EE's −x axis, which the working pose turns to world +y, the
        high side of the tilted plate), the others 120° apart.
    ball_center_z_m : float
        z of the ball centres in the EE frame (m).
    """

    pos_m: tuple = (0.0, 0.0, 0.120)
    mass_kg: float = 1.6
    com_m: tuple = (0.0, 0.0, 0.045)
    inertia_kg_m2: tuple = (3.0e-3, 3.0e-3, 4.0e-3, 0.0, 0.0, 0.0)
    ball_radius_m: float = 0.010
    ball_circle_radius_m: float = 0.0625
    ball_angles_rad: tuple = (math.pi, math.pi + 2 * math.pi / 3, math.pi + 4 * math.pi / 3)
    ball_center_z_m: float = 0.080

    def __post_init__(self) -> None:
        owner = "EndEffectorParams"
        object.__setattr__(self, "pos_m", _vector(owner, "pos_m", self.pos_m, 3))
        object.__setattr__(self, "com_m", _vector(owner, "com_m", self.com_m, 3))
        object.__setattr__(self, "inertia_kg_m2", _vector(owner, "inertia_kg_m2", self.inertia_kg_m2, 6))
        object.__setattr__(self, "ball_angles_rad", _vector(owner, "ball_angles_rad", self.ball_angles_rad, 3))
        for name in ("mass_kg", "ball_radius_m", "ball_circle_radius_m", "ball_center_z_m"):
            _positive(owner, name, getattr(self, name))
        check_inertia(owner, self.mass_kg, self.inertia_kg_m2)

    def ball_centers_m(self) -> tuple:
        """The three ball centres in the EE frame (m)."""
        r, z = self.ball_circle_radius_m, self.ball_center_z_m
        return tuple((r * math.cos(a), r * math.sin(a), z) for a in self.ball_angles_rad)


@dataclass(frozen=True)
class PlateParams:
    """The 10 mm steel plate on a steel base (seed 002 Sec. 4).

    Attributes
    ----------
    top_center_m : tuple of 3 float
        World position of the plate's top-surface centre (m).  RECONSTRUCTED:
        under the working pose (:mod:`systems.kuka.scenarios`).
    thickness_m : float
        0.010 m (seed 002).
    half_size_m : tuple of 2 float
        Half extents in x, y (m); RECONSTRUCTED: 0.3 × 0.4 m covers the 0.21 m Y travel.
    tilt_deg : float
        Rotation about the plate's x axis through ``top_center_m`` (deg); 5.5 for Figs. 5-6.
    """

    top_center_m: tuple = (0.0, 0.85, 0.55)
    thickness_m: float = 0.010
    half_size_m: tuple = (0.30, 0.40)
    tilt_deg: float = 0.0

    def __post_init__(self) -> None:
        owner = "PlateParams"
        object.__setattr__(self, "top_center_m", _vector(owner, "top_center_m", self.top_center_m, 3))
        object.__setattr__(self, "half_size_m", _vector(owner, "half_size_m", self.half_size_m, 2))
        _positive(owner, "thickness_m", self.thickness_m)
        if not -30.0 <= _finite(owner, "tilt_deg", self.tilt_deg) <= 30.0:
            raise ValueError(f"{owner}.tilt_deg must be in [-30, 30], got {self.tilt_deg!r}")


@dataclass(frozen=True)
class SpringParams:
    """The axis-2 gravity-compensation spring (OCL ``kuka361InvDynnf.cpp``: ``l``, ``r``, ``Y_LS[16]``).

    A constant force F acting along the line between a base point at l from
    joint 2 (on the arm's vertical axis) and a link-2 point at r from it, so
    that the line's length is d = sqrt(l² + r² − 2 l r cos q2).

    Attributes
    ----------
    force_n : float
        F = 1000 · Y_LS[16] = 3219.2 N (the model scales the regressor by 1000).
    base_arm_m : float
        l = 0.488 m.
    link_arm_m : float
        r = 0.1 m.
    """

    force_n: float = 3219.2
    base_arm_m: float = 0.488
    link_arm_m: float = 0.1

    def __post_init__(self) -> None:
        for name in ("force_n", "base_arm_m", "link_arm_m"):
            _positive("SpringParams", name, getattr(self, name))


@dataclass(frozen=True)
class SensorParams:
    """Encoders, the drives' velocity estimate and the wrist F/T sensor (SCHUNK F450/T45).

    Attributes
    ----------
    velocity_filter_hz : float
        Cut-off of the first-order filter on the encoder difference quotient
        that gives the drives' velocity estimate (Hz).  RECONSTRUCTED: OCL's
        tachometers are disabled (``KUKA361_TACHOSCALE`` zero), so the velocity
        is differenced from the encoders; 50 Hz keeps the delay (3 ms) below
        the 100 Hz dynamics period.
    force_range_n, torque_range_n_m : float
        450 N, 45 N m (seed 002 Sec. 2): readings saturate there.
    force_noise_n, torque_noise_n_m : float
        White noise σ per axis (N, N m).  RECONSTRUCTED: about 1/4 of a count
        (below), the order of the strain-gauge noise of such sensors.
    force_resolution_n, torque_resolution_n_m : float
        Quantisation step (N, N m).  RECONSTRUCTED: 12-bit over ±450 N / ±45 N m
        (0.22 N, 0.022 N m).
    """

    velocity_filter_hz: float = 50.0
    force_range_n: float = 450.0
    torque_range_n_m: float = 45.0
    force_noise_n: float = 0.05
    torque_noise_n_m: float = 0.005
    force_resolution_n: float = 900.0 / 4096
    torque_resolution_n_m: float = 90.0 / 4096

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = _finite("SensorParams", f.name, getattr(self, f.name))
            if v < 0.0 or (v == 0.0 and f.name in ("velocity_filter_hz", "force_range_n", "torque_range_n_m")):
                raise ValueError(f"SensorParams.{f.name} must be > 0, got {v!r}")


def _links() -> tuple:
    """The six links, fitted by :mod:`systems.kuka.studies.fit_inertia` (masses, COMs, inertias)."""
    from systems.kuka._fitted import FITTED_LINKS

    return FITTED_LINKS


def _drives() -> tuple:
    """The six drives: OCL data (gear, K_t, friction, offsets, limits) and the fitted rotor inertias."""
    from systems.kuka._fitted import FITTED_ROTOR_INERTIA_KG_M2 as J

    # (gear, K_t, Coulomb, viscous, offset): KUKA361_CONVk, KUKA361_KM/CONVk, Y_LS[18,20,22]/Y_LS2[6..8],
    # Y_LS[17,19,21]/Y_LS2[3..5], Y_LS[23..25]/Y_LS2[9..11].
    data = ((94.14706, 0.2781, 34.2604, 10.7823, -12.7243),
            (-103.23529, 0.2863, 39.1594, 16.9902, -6.1094),
            (51.44118, 0.2887, 16.1392, 5.4501, 1.9590),
            (175.0, 0.07, 16.3857, 29.5178, -0.5734),
            (150.0, 0.07, 15.5666, 35.0201, -2.1976),
            (131.64395, 0.07, 14.5318, 28.1370, 5.8708))
    return tuple(DriveParams(gear_ratio=g, torque_constant_nm_a=k, rotor_inertia_kg_m2=j, coulomb_nm=c,
                             viscous_nm_s_rad=v, offset_nm=d) for (g, k, c, v, d), j in zip(data, J))


#: Reconstructed joint ranges (rad): not published; ``docs/kuka.md`` (ranges of arms of this class,
#: widened to hold every pose the scenarios use).
JOINT_RANGES_RAD = ((-math.radians(170), math.radians(170)), (-math.radians(100), math.radians(100)),
                    (-math.radians(150), math.radians(150)), (-math.radians(300), math.radians(300)),
                    (-math.radians(120), math.radians(120)), (-math.radians(300), math.radians(300)))


@dataclass(frozen=True)
class KukaParams:
    """Everything physical about the KUKA 361 set-up.

    Attributes
    ----------
    links : tuple of 6 LinkParams
    drives : tuple of 6 DriveParams
    end_effector : EndEffectorParams
    plate : PlateParams
    spring : SpringParams
        The axis-2 spring (:func:`spring_torque_nm`).
    sensors : SensorParams
    joint_ranges_rad : tuple of 6 (low, high)
    gravity_m_s2 : float
    control_period_s : float
        400 Hz.
    dynamics_period_s : float
        100 Hz.
    """

    links: tuple = field(default_factory=_links)
    drives: tuple = field(default_factory=_drives)
    end_effector: EndEffectorParams = field(default_factory=EndEffectorParams)
    plate: PlateParams = field(default_factory=PlateParams)
    spring: SpringParams = field(default_factory=SpringParams)
    sensors: SensorParams = field(default_factory=SensorParams)
    joint_ranges_rad: tuple = JOINT_RANGES_RAD
    gravity_m_s2: float = GRAVITY_M_S2
    control_period_s: float = CONTROL_PERIOD_S
    dynamics_period_s: float = DYNAMICS_PERIOD_S

    def __post_init__(self) -> None:
        if len(self.links) != 6 or not all(isinstance(x, LinkParams) for x in self.links):
            raise ValueError(f"KukaParams.links must be 6 LinkParams, got {len(self.links)} items")
        names = tuple(x.name for x in self.links)
        if names != tuple(f"link{k}" for k in range(1, 7)):
            raise ValueError(f"KukaParams.links must be named link1..link6 in order, got {names}")
        if len(self.drives) != 6 or not all(isinstance(x, DriveParams) for x in self.drives):
            raise ValueError("KukaParams.drives must be 6 DriveParams")
        if len(self.joint_ranges_rad) != 6 or any(not lo < hi for lo, hi in self.joint_ranges_rad):
            raise ValueError(f"KukaParams.joint_ranges_rad must be 6 (low < high) pairs, got {self.joint_ranges_rad!r}")
        _positive("KukaParams", "gravity_m_s2", self.gravity_m_s2)
        _positive("KukaParams", "control_period_s", self.control_period_s)
        _positive("KukaParams", "dynamics_period_s", self.dynamics_period_s)

    @property
    def total_arm_mass_kg(self) -> float:
        """Moving mass of links 1-6 (kg)."""
        return sum(x.mass_kg for x in self.links)


def spring_torque_nm(params: KukaParams, q2_rad: float) -> float:
    """The axis-2 spring's torque on joint 2 (N m, positive in the joint's positive direction).

    OCL's identified model (``kuka361InvDynnf.cpp``, ``tau2``) needs the drive
    torque term −F l r sin q2 / d(q2) for it, d = sqrt(l² + r² − 2 l r cos q2);
    so the spring itself supplies +F l r sin q2 / d: it pushes the arm away
    from upright, against the arm's identified restoring gravity term
    (+347 N m sin q2 in the same model; ``docs/kuka.md``).
    """
    s = params.spring
    l, r = s.base_arm_m, s.link_arm_m
    d = math.sqrt(l * l + r * r - 2.0 * l * r * math.cos(q2_rad))
    return s.force_n * l * r * math.sin(q2_rad) / d
