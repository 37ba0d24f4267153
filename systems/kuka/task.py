"""The KUKA 361's hybrid motion/force task as the controller sees it (seed 002 Sec. 4).

A :class:`KukaTask` is what a scenario hands the controller: the desired
contact wrench (``force_ref``), the desired motion in the plate's *nominal*
frame (``motion_ref``), the controller's belief of the plate pose
(``plate_frame``: nominal, untilted; the tilt of Figs. 5-6 is unknown to the
controller) and the start configuration.

Conventions (SI):

* The plate frame {P}: origin at the centre of the plate's top surface,
  z the outward normal of the nominal plate (up), x and y in its surface.
* ``force_ref(t) = (f_z, m_x, m_y)``: the wrench the end-effector exerts on
  the plate, f_z > 0 pressing (N), m_x, m_y the moments about the x and y
  axes of {P} through the centre of the ball circle (N m).
* ``motion_ref(t) = (x, y, yaw, v_x, v_y, ω_z)``: the desired position of the
  ball circle's centre in {P} (m), the rotation about z of {P} relative to the
  start orientation (rad) and their rates (m/s, rad/s).

Profiles are piecewise linear in time through breakpoints: a step is two
breakpoints at the same time (the later one holds from that instant on).
No MuJoCo import, no state.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

__all__ = ["KukaTask", "PlateFrame", "Move"]


def _finite(name: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise ValueError(f"{name} must be a finite number, got {x!r}")
    return float(x)


@dataclass(frozen=True)
class PlateFrame:
    """The controller's belief of the plate frame {P} in the world (base) frame.

    Attributes
    ----------
    origin_m : tuple of 3 float
        World position of {P}'s origin (the nominal top-surface centre), m.
    rotation : tuple of 3 tuples of 3 float
        ``^W R_P`` (columns: {P}'s axes in world axes); identity for the nominal plate.
    """

    origin_m: tuple = (0.0, 0.0, 0.0)
    rotation: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

    def __post_init__(self) -> None:
        o = tuple(_finite("PlateFrame.origin_m", c) for c in self.origin_m)
        if len(o) != 3:
            raise ValueError(f"PlateFrame.origin_m must have 3 entries, got {self.origin_m!r}")
        rows = tuple(tuple(_finite("PlateFrame.rotation", c) for c in r) for r in self.rotation)
        if len(rows) != 3 or any(len(r) != 3 for r in rows):
            raise ValueError(f"PlateFrame.rotation must be 3×3, got {self.rotation!r}")
        err = max(abs(sum(rows[k][i] * rows[k][j] for k in range(3)) - (1.0 if i == j else 0.0))
                  for i in range(3) for j in range(3))
        det = (rows[0][0] * (rows[1][1] * rows[2][2] - rows[1][2] * rows[2][1])
               - rows[0][1] * (rows[1][0] * rows[2][2] - rows[1][2] * rows[2][0])
               + rows[0][2] * (rows[1][0] * rows[2][1] - rows[1][1] * rows[2][0]))
        if err > 1e-9 or det < 0.0:
            raise ValueError(f"PlateFrame.rotation is not a proper rotation "
                             f"(|RᵀR − I| = {err:.3g}, det = {det:.3g})")
        object.__setattr__(self, "origin_m", o)
        object.__setattr__(self, "rotation", rows)


@dataclass(frozen=True)
class Move:
    """A constant-velocity segment of the motion reference (in {P}).

    Attributes
    ----------
    t_start_s, t_end_s : float
        The segment's interval (s), ``t_start_s < t_end_s``.
    v_x_m_s, v_y_m_s : float
        Velocity of the ball circle's centre along x and y of {P} (m/s).
    w_z_rad_s : float
        Rotation rate about z of {P} (rad/s).
    """

    t_start_s: float
    t_end_s: float
    v_x_m_s: float = 0.0
    v_y_m_s: float = 0.0
    w_z_rad_s: float = 0.0

    def __post_init__(self) -> None:
        for name in ("t_start_s", "t_end_s", "v_x_m_s", "v_y_m_s", "w_z_rad_s"):
            _finite(f"Move.{name}", getattr(self, name))
        if not self.t_start_s < self.t_end_s:
            raise ValueError(f"Move needs t_start_s < t_end_s, got {self.t_start_s!r} >= {self.t_end_s!r}")


def _profile(points: tuple, t: float) -> float:
    """Piecewise-linear value through ``(t, value)`` breakpoints; held before the first and after the last."""
    times = [p[0] for p in points]
    i = bisect.bisect_right(times, t)
    if i == 0:
        return points[0][1]
    if i == len(points):
        return points[-1][1]
    (t0, v0), (t1, v1) = points[i - 1], points[i]
    return v0 if t1 == t0 else v0 + (v1 - v0) * (t - t0) / (t1 - t0)


def _check_points(name: str, points) -> tuple:
    pts = tuple((_finite(f"{name} time", p[0]), _finite(f"{name} value", p[1])) for p in points)
    if not pts:
        raise ValueError(f"{name} needs at least one (t_s, value) breakpoint")
    for (a, _), (b, _) in zip(pts, pts[1:]):
        if b < a:
            raise ValueError(f"{name} breakpoint times must not decrease, got {a!r} then {b!r}")
    return pts


@dataclass(frozen=True)
class KukaTask:
    """A hybrid motion/force task (module docstring for frames and signs).

    Attributes
    ----------
    start_q_rad : tuple of 6 float
        The start configuration (rad).
    start_xy_m : tuple of 2 float
        Desired position of the ball circle's centre in {P} while no move has
        run (m); a scenario sets it to the start pose's (the encoders' kinematics).
    plate_frame : PlateFrame
        The controller's belief of the plate pose (nominal, untilted).
    f_z_points : tuple of (t_s, f_z_n)
        Breakpoints of the desired normal force (N, > 0 presses); default 20 N from t = 0 (Fig. 2).
    m_x_points, m_y_points : tuple of (t_s, m_n_m)
        Breakpoints of the desired moments (N m); default 0.
    moves : tuple of Move
        Constant-velocity segments of the motion reference; they must not overlap.
    """

    start_q_rad: tuple
    start_xy_m: tuple = (0.0, 0.0)
    plate_frame: PlateFrame = field(default_factory=PlateFrame)
    f_z_points: tuple = ((0.0, 20.0),)
    m_x_points: tuple = ((0.0, 0.0),)
    m_y_points: tuple = ((0.0, 0.0),)
    moves: tuple = ()

    def __post_init__(self) -> None:
        q = tuple(_finite("start_q_rad", c) for c in self.start_q_rad)
        if len(q) != 6:
            raise ValueError(f"start_q_rad must have 6 entries, got {len(q)}")
        xy = tuple(_finite("start_xy_m", c) for c in self.start_xy_m)
        if len(xy) != 2:
            raise ValueError(f"start_xy_m must have 2 entries, got {self.start_xy_m!r}")
        if not isinstance(self.plate_frame, PlateFrame):
            raise ValueError(f"plate_frame must be a PlateFrame, got {type(self.plate_frame).__name__}")
        object.__setattr__(self, "start_q_rad", q)
        object.__setattr__(self, "start_xy_m", xy)
        for name in ("f_z_points", "m_x_points", "m_y_points"):
            object.__setattr__(self, name, _check_points(name, getattr(self, name)))
        moves = tuple(sorted(self.moves, key=lambda m: m.t_start_s))
        for m in moves:
            if not isinstance(m, Move):
                raise ValueError(f"moves must hold Move segments, got {m!r}")
        for a, b in zip(moves, moves[1:]):
            if b.t_start_s < a.t_end_s:
                raise ValueError(f"moves overlap: [{a.t_start_s}, {a.t_end_s}] and [{b.t_start_s}, {b.t_end_s}] s")
        object.__setattr__(self, "moves", moves)

    def force_ref(self, t_s: float) -> tuple[float, float, float]:
        """``(f_z N, m_x N m, m_y N m)``: the desired wrench on the plate at ``t_s`` (f_z > 0 presses)."""
        return (_profile(self.f_z_points, t_s), _profile(self.m_x_points, t_s), _profile(self.m_y_points, t_s))

    def motion_ref(self, t_s: float) -> tuple[float, float, float, float, float, float]:
        """``(x m, y m, yaw rad, v_x m/s, v_y m/s, ω_z rad/s)`` desired in the nominal plate frame at ``t_s``."""
        x, y = self.start_xy_m
        yaw = vx = vy = wz = 0.0
        for m in self.moves:
            if t_s <= m.t_start_s:
                break
            dur = min(t_s, m.t_end_s) - m.t_start_s
            x += m.v_x_m_s * dur
            y += m.v_y_m_s * dur
            yaw += m.w_z_rad_s * dur
            if t_s < m.t_end_s:
                vx, vy, wz = m.v_x_m_s, m.v_y_m_s, m.w_z_rad_s
        return (x, y, yaw, vx, vy, wz)
