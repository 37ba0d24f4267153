"""Reference trajectories for the boom angle (thesis Sec. 6.4).

* :class:`CubicPath` — the cubic path of eq. 6.4-6.12 between ``(t0, q0, q'0)``
  and ``(tf, qf, q'f)``.  It is evaluated in the shifted time ``τ = t - t0``::

      q(t) = q0 + q'0 τ + A2 τ² + A3 τ³,  T = tf - t0,  Δ = qf - q0,
      A2 = (3Δ - (2q'0 + q'f) T) / T²,    A3 = (-2Δ + (q'0 + q'f) T) / T³,

  which is better conditioned than the absolute-time coefficients a0..a3 of
  eq. 6.5-6.8.  Those printed coefficients turn out to be correct once their
  ``q1, q'1`` are read as ``qf, q'f`` (eq. 6.9-6.12 name the end point ``qf``);
  :meth:`CubicPath.coefficients_eq65` evaluates them as printed and the tests
  check them against the shifted form.  Before t0 the path holds ``q0`` and
  after tf it holds ``qf`` (velocity and acceleration 0 there).  With non-zero
  end velocities the velocity therefore jumps at t0 / tf: use those only to
  chain segments.  Like every cubic, a rest-to-rest path has an acceleration
  step ``±6Δ/T²`` at both ends.
* :class:`Sine` — an added sine ``A sin(2π f (t - t_s))`` for ``t >= t_s``.  It
  starts at a zero crossing (no position step) and, to avoid the velocity step
  ``2π f A`` a bare sine would add (a kick to the valve through the required
  velocity and an impulse in the required acceleration), its amplitude is
  faded in by a quintic smoothstep ``e(s) = 10s³ - 15s⁴ + 6s⁵`` over
  ``ramp_periods`` periods (default 1); e, e', e'' vanish at the start, so
  position, velocity and acceleration are all continuous.  ``ramp_periods=0``
  gives the bare sine.
* :class:`SmoothPath` — rest-to-rest polynomial paths of odd order 3, 5 or 7
  in the normalised time ``s = (t - t0)/T``: ``3s² - 2s³`` (the cubic),
  ``10s³ - 15s⁴ + 6s⁵`` (quintic: acceleration continuous, zero at both
  ends) and ``35s⁴ - 84s⁵ + 70s⁶ - 20s⁷`` (septic: jerk continuous, zero at
  both ends).  Not in the thesis; a flexible boom's tip can follow the path
  only where the joint reference that bends the beam as the path needs is
  smooth, and the first-mode inversion of :mod:`systems.boom.controllers.vdc.reference` takes two
  more derivatives of the path than the path itself: the cubic's
  acceleration steps (``±6Δ/T²``) become steps of the joint reference.
* :class:`Trajectory` — a path plus an optional :class:`Sine`.

Units: angles in rad, time in s.  ``evaluate(t)`` takes and returns plain
floats (fast, for the control loop); ``evaluate_array(t)`` is vectorised.

Each per-sample evaluation is written once, as a plain function over floats
(:func:`cubic_path`, :func:`horner`, :func:`smooth_path`, :func:`sine_wave`;
numba-compilable, no numba import here): the classes call them, and so do
the packed forms the boom's controller uses: :func:`pack_trajectory` puts a
trajectory's constants into a float vector (:data:`TRAJ_SLOTS`) read by
:func:`path_derivatives` and :func:`trajectory_evaluate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "PATH_ORDERS",
    "TRAJ_SLOTS",
    "CubicPath",
    "Sine",
    "SmoothPath",
    "Trajectory",
    "cubic_path",
    "horner",
    "pack_trajectory",
    "path_derivatives",
    "sine_wave",
    "smooth_path",
    "trajectory_evaluate",
]

_TWO_PI = 2.0 * math.pi
FloatTriple = tuple[float, float, float]
ArrayTriple = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]


def _finite(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def cubic_path(t_s, t0_s, tf_s, q0_rad, qf_rad, a1, a2, a3):
    """``(q, q̇, q̈, q⃛)`` of the shifted-time cubic ``q0 + a1 τ + a2 τ² + a3 τ³`` (eq. 6.4-6.12), τ = t - t0.

    Held at q0 before t0 and at qf after tf (rates 0); the third derivative
    is ``6 a3`` on [t0, tf] (the acceleration steps at the ends are not
    impulses here), 0 outside.
    """
    if t_s < t0_s:
        return q0_rad, 0.0, 0.0, 0.0
    if t_s > tf_s:
        return qf_rad, 0.0, 0.0, 0.0
    tau = t_s - t0_s
    return (
        q0_rad + tau * (a1 + tau * (a2 + tau * a3)),
        a1 + tau * (2.0 * a2 + 3.0 * tau * a3),
        2.0 * a2 + 6.0 * tau * a3,
        6.0 * a3,
    )


def horner(coeffs, n, tau):
    """``Σ_{i<n} coeffs[i] τ^i`` by Horner's rule, highest power first."""
    acc = 0.0
    for i in range(n - 1, -1, -1):
        acc = acc * tau + coeffs[i]
    return acc


def smooth_path(t_s, t0_s, tf_s, coeffs, n):
    """One derivative of a :class:`SmoothPath` at t (without q0 for q itself), ``coeffs[:n]`` its
    coefficients in τ = t - t0; 0 outside (t0, tf), where the path holds."""
    if t_s <= t0_s or t_s >= tf_s:
        return 0.0
    return horner(coeffs, n, t_s - t0_s)


def sine_wave(t_s, amplitude_rad, omega_rad_s, start_s, ramp_s):
    """``(q, q̇, q̈)`` of the faded-in sine ``A e(t) sin(ω (t - t_s))`` (0 before t_s; :class:`Sine`)."""
    tau = t_s - start_s
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    w, a = omega_rad_s, amplitude_rad
    sn = math.sin(w * tau)
    cs = math.cos(w * tau)
    p = a * sn
    v = a * w * cs
    acc = -a * w * w * sn
    tr = ramp_s
    if tau >= tr:
        return p, v, acc
    s = tau / tr
    s2 = s * s
    e = s2 * s * (10.0 + s * (-15.0 + 6.0 * s))
    de = 30.0 * s2 * (1.0 + s * (-2.0 + s)) / tr
    dde = 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s)) / (tr * tr)
    return e * p, e * v + de * p, e * acc + 2.0 * de * v + dde * p


@dataclass(frozen=True)
class CubicPath:
    """Cubic path of eq. 6.4-6.12.

    Parameters
    ----------
    q0_rad, qf_rad : float
        Start and end angles q(t0), q(tf) (rad), eq. 6.9-6.10.
    t0_s, tf_s : float
        Start and end times (s), ``tf_s > t0_s``.
    v0_rad_s, vf_rad_s : float, keyword-only
        End velocities q'(t0), q'(tf) (rad/s), eq. 6.11-6.12; default 0
        (rest-to-rest).
    """

    q0_rad: float
    qf_rad: float
    t0_s: float
    tf_s: float
    v0_rad_s: float = field(default=0.0, kw_only=True)
    vf_rad_s: float = field(default=0.0, kw_only=True)
    _a2: float = field(init=False, repr=False, compare=False)
    _a3: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("q0_rad", "qf_rad", "t0_s", "tf_s", "v0_rad_s", "vf_rad_s"):
            _finite(name, getattr(self, name))
        if not self.tf_s > self.t0_s:
            raise ValueError(f"tf_s ({self.tf_s!r}) must be greater than t0_s ({self.t0_s!r})")
        t = self.tf_s - self.t0_s
        d = self.qf_rad - self.q0_rad
        v0, vf = self.v0_rad_s, self.vf_rad_s
        object.__setattr__(self, "_a2", (3.0 * d - (2.0 * v0 + vf) * t) / (t * t))
        object.__setattr__(self, "_a3", (-2.0 * d + (v0 + vf) * t) / (t * t * t))

    @classmethod
    def from_degrees(cls, q0_deg: float, qf_deg: float, t0_s: float, tf_s: float) -> CubicPath:
        """Rest-to-rest path between two angles given in degrees."""
        return cls(math.radians(q0_deg), math.radians(qf_deg), t0_s, tf_s)

    @property
    def duration_s(self) -> float:
        return self.tf_s - self.t0_s

    def evaluate(self, t_s: float) -> FloatTriple:
        """``(q, q̇, q̈)`` at time t (rad, rad/s, rad/s²); held outside [t0, tf] (:func:`cubic_path`)."""
        q, v, a, _ = cubic_path(t_s, self.t0_s, self.tf_s, self.q0_rad, self.qf_rad, self.v0_rad_s, self._a2,
                                self._a3)
        return (q, v, a)

    def derivatives(self, t_s: float, n: int = 2) -> list[float]:
        """``[q, q̇, ..., q⁽ⁿ⁾]`` at time t; the cubic's third derivative is
        ``6 A3`` inside the path (its acceleration steps at t0, tf are not
        impulses here), zero outside."""
        out = list(cubic_path(t_s, self.t0_s, self.tf_s, self.q0_rad, self.qf_rad, self.v0_rad_s, self._a2,
                              self._a3))[: n + 1]
        out.extend([0.0] * (n - 3))
        return out

    def evaluate_array(self, t_s: ArrayLike) -> ArrayTriple:
        """Vectorised :meth:`evaluate`; returns arrays shaped like ``t_s``."""
        t = np.asarray(t_s, dtype=float)
        tau = np.clip(t - self.t0_s, 0.0, self.duration_s)
        a1, a2, a3 = self.v0_rad_s, self._a2, self._a3
        q = self.q0_rad + tau * (a1 + tau * (a2 + tau * a3))
        inside = (t >= self.t0_s) & (t <= self.tf_s)
        qd = np.where(inside, a1 + tau * (2.0 * a2 + 3.0 * tau * a3), 0.0)
        qdd = np.where(inside, 2.0 * a2 + 6.0 * tau * a3, 0.0)
        q = np.where(t < self.t0_s, self.q0_rad, np.where(t > self.tf_s, self.qf_rad, q))
        return q, qd, qdd

    def coefficients_eq65(self) -> tuple[float, float, float, float]:
        """Absolute-time coefficients a0..a3 of eq. 6.4, computed as printed in
        eq. 6.5-6.8 (with their q1, q'1 read as qf, q'f)."""
        q0, q1, d0, d1 = self.q0_rad, self.qf_rad, self.v0_rad_s, self.vf_rad_s
        t0, tf = self.t0_s, self.tf_s
        t3 = (tf - t0) ** 3
        a0 = -(q1 * t0**2 * (t0 - 3 * tf) + q0 * tf**2 * (3 * t0 - tf)) / t3 - t0 * tf * (
            d0 * tf + d1 * t0
        ) / (tf - t0) ** 2
        a1 = 6 * t0 * tf * (q0 - q1) / t3 + (
            d0 * tf * (tf**2 + t0 * tf - 2 * t0**2) + d1 * t0 * (2 * tf**2 - t0**2 - t0 * tf)
        ) / t3
        a2 = -(q0 * (3 * t0 + 3 * tf) + q1 * (-3 * t0 - 3 * tf)) / t3 - (
            d1 * (t0 * tf - 2 * t0**2 + tf**2) + d0 * (2 * tf**2 - t0**2 - t0 * tf)
        ) / t3
        a3 = (2 * q0 - 2 * q1 + d0 * (tf - t0) + d1 * (tf - t0)) / t3
        return (a0, a1, a2, a3)


#: Normalised rest-to-rest polynomials p(s), s in [0, 1], p(0) = 0, p(1) = 1,
#: as coefficients of s^0.. (their first (order-1)/2 derivatives vanish at both ends).
_SMOOTH_COEFFS: dict[int, tuple[float, ...]] = {
    3: (0.0, 0.0, 3.0, -2.0),
    5: (0.0, 0.0, 0.0, 10.0, -15.0, 6.0),
    7: (0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0),
}
PATH_ORDERS: tuple[int, ...] = tuple(_SMOOTH_COEFFS)


@dataclass(frozen=True)
class SmoothPath:
    """Rest-to-rest polynomial path of order 3, 5 or 7 (see the module docstring).

    ``q(t) = q0 + Δ p((t - t0)/T)``; held at ``q0`` before t0 and at ``qf``
    after tf.  Order 3 is the rest-to-rest cubic of eq. 6.4-6.12 (same values
    as :class:`CubicPath`).

    Parameters
    ----------
    q0_rad, qf_rad : float
        Start and end angles (rad).
    t0_s, tf_s : float
        Start and end times (s), ``tf_s > t0_s``.
    order : {3, 5, 7}, keyword-only
        Polynomial order (default 7).
    """

    q0_rad: float
    qf_rad: float
    t0_s: float
    tf_s: float
    order: int = field(default=7, kw_only=True)
    _d: tuple[tuple[float, ...], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("q0_rad", "qf_rad", "t0_s", "tf_s"):
            _finite(name, getattr(self, name))
        if not self.tf_s > self.t0_s:
            raise ValueError(f"tf_s ({self.tf_s!r}) must be greater than t0_s ({self.t0_s!r})")
        if self.order not in _SMOOTH_COEFFS or isinstance(self.order, bool):
            raise ValueError(f"order must be one of {PATH_ORDERS}, got {self.order!r}")
        # Coefficients (in τ = t - t0, rad) of q - q0 and of its derivatives 1..order.
        t, d = self.tf_s - self.t0_s, self.qf_rad - self.q0_rad
        c = [d * a / t**k for k, a in enumerate(_SMOOTH_COEFFS[self.order])]
        ders = [tuple(c)]
        for _ in range(self.order):
            c = [k * c[k] for k in range(1, len(c))] or [0.0]
            ders.append(tuple(c))
        object.__setattr__(self, "_d", tuple(ders))

    @property
    def duration_s(self) -> float:
        return self.tf_s - self.t0_s

    def derivatives(self, t_s: float, n: int = 2) -> list[float]:
        """``[q, q̇, ..., q⁽ⁿ⁾]`` at time t (rad, rad/s, ...); held outside [t0, tf] (:func:`smooth_path`)."""
        t0, tf, q0, qf, d = self.t0_s, self.tf_s, self.q0_rad, self.qf_rad, self._d
        out = [smooth_path(t_s, t0, tf, d[k], len(d[k])) if k < len(d) else 0.0 for k in range(n + 1)]
        out[0] = (q0 if t_s <= t0 else qf) if (t_s <= t0 or t_s >= tf) else out[0] + q0
        return out

    def evaluate(self, t_s: float) -> FloatTriple:
        """``(q, q̇, q̈)`` at time t (rad, rad/s, rad/s²)."""
        q, v, a = self.derivatives(t_s, 2)
        return (q, v, a)

    def evaluate_array(self, t_s: ArrayLike) -> ArrayTriple:
        """Vectorised :meth:`evaluate`; arrays shaped like ``t_s``."""
        t = np.asarray(t_s, dtype=float)
        tau = np.clip(t - self.t0_s, 0.0, self.duration_s)
        inside = (t > self.t0_s) & (t < self.tf_s)
        out = []
        for k in range(3):
            val = np.polyval(self._d[k][::-1], tau)
            out.append(val if k == 0 else np.where(inside, val, 0.0))
        q = self.q0_rad + out[0]
        q = np.where(t <= self.t0_s, self.q0_rad, np.where(t >= self.tf_s, self.qf_rad, q))
        return q, out[1], out[2]


@dataclass(frozen=True)
class Sine:
    """Added sine ``A e(t) sin(2π f (t - t_s))`` for t >= t_s (0 before).

    Parameters
    ----------
    amplitude_rad : float
        A (rad), finite (may be negative).
    frequency_hz : float
        f (Hz), > 0.
    start_s : float
        t_s (s): the sine starts there at a zero crossing.
    ramp_periods : float, keyword-only
        Length of the quintic amplitude fade-in, in periods 1/f (>= 0;
        default 1).  0 gives a bare sine (velocity step 2π f A at t_s).
    """

    amplitude_rad: float
    frequency_hz: float
    start_s: float
    ramp_periods: float = field(default=1.0, kw_only=True)
    _omega: float = field(init=False, repr=False, compare=False)
    _ramp_s: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _finite("amplitude_rad", self.amplitude_rad)
        _finite("start_s", self.start_s)
        if not (math.isfinite(self.frequency_hz) and self.frequency_hz > 0.0):
            raise ValueError(f"frequency_hz must be finite and > 0, got {self.frequency_hz!r}")
        if not (math.isfinite(self.ramp_periods) and self.ramp_periods >= 0.0):
            raise ValueError(f"ramp_periods must be finite and >= 0, got {self.ramp_periods!r}")
        object.__setattr__(self, "_omega", _TWO_PI * self.frequency_hz)
        object.__setattr__(self, "_ramp_s", self.ramp_periods / self.frequency_hz)

    def evaluate(self, t_s: float) -> FloatTriple:
        """``(q, q̇, q̈)`` of the sine at time t (rad, rad/s, rad/s²) (:func:`sine_wave`)."""
        return sine_wave(t_s, self.amplitude_rad, self._omega, self.start_s, self._ramp_s)

    def evaluate_array(self, t_s: ArrayLike) -> ArrayTriple:
        """Vectorised :meth:`evaluate`."""
        t = np.asarray(t_s, dtype=float)
        tau = np.maximum(t - self.start_s, 0.0)
        w, a = self._omega, self.amplitude_rad
        sn, cs = np.sin(w * tau), np.cos(w * tau)
        p, v, acc = a * sn, a * w * cs, -a * w * w * sn
        on = t > self.start_s
        tr = self._ramp_s
        if tr > 0.0:
            s = np.minimum(tau / tr, 1.0)
            ramp = s < 1.0
            e = s**3 * (10.0 + s * (-15.0 + 6.0 * s))
            de = np.where(ramp, 30.0 * s**2 * (1.0 + s * (-2.0 + s)) / tr, 0.0)
            dde = np.where(ramp, 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s)) / (tr * tr), 0.0)
            p, v, acc = e * p, e * v + de * p, e * acc + 2.0 * de * v + dde * p
        zero = np.zeros_like(t)
        return np.where(on, p, zero), np.where(on, v, zero), np.where(on, acc, zero)


@dataclass(frozen=True)
class Trajectory:
    """Boom-angle reference: a path plus an optional sine.

    Parameters
    ----------
    path : CubicPath or SmoothPath
    sine : Sine or None
    """

    path: CubicPath | SmoothPath
    sine: Sine | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.path, (CubicPath, SmoothPath)):
            raise ValueError(f"path must be a CubicPath or SmoothPath, got {type(self.path).__name__}")
        if self.sine is not None and not isinstance(self.sine, Sine):
            raise ValueError(f"sine must be a Sine or None, got {type(self.sine).__name__}")

    def evaluate(self, t_s: float) -> FloatTriple:
        """``(θ_d, θ̇_d, θ̈_d)`` at time t (rad, rad/s, rad/s²), plain floats."""
        q, v, a = self.path.evaluate(t_s)
        if self.sine is None:
            return (q, v, a)
        sq, sv, sa = self.sine.evaluate(t_s)
        return (q + sq, v + sv, a + sa)

    def with_sine_amplitude(self, amplitude_rad: float) -> "Trajectory":
        """The same path with the sine's amplitude replaced (e.g. by a governor)."""
        if self.sine is None:
            return self
        import dataclasses

        return Trajectory(self.path, dataclasses.replace(self.sine, amplitude_rad=float(amplitude_rad)))

    def position(self, t_s: float) -> float:
        return self.evaluate(t_s)[0]

    def velocity(self, t_s: float) -> float:
        return self.evaluate(t_s)[1]

    def acceleration(self, t_s: float) -> float:
        return self.evaluate(t_s)[2]

    def evaluate_array(self, t_s: ArrayLike) -> ArrayTriple:
        """Vectorised :meth:`evaluate`; arrays shaped like ``t_s``."""
        q, v, a = self.path.evaluate_array(t_s)
        if self.sine is None:
            return q, v, a
        sq, sv, sa = self.sine.evaluate_array(t_s)
        return q + sq, v + sv, a + sa


# ---------------------------------------------------------------------------
# The packed form (the trajectory a controller's step reads)
# ---------------------------------------------------------------------------
#: Length of :func:`pack_trajectory`'s vector.  Layout: 0 kind (1 cubic, 2 smooth), 1 t0, 2 tf, 3 q0,
#: 4 qf, 5-7 the cubic's a1 (= q'0), a2, a3; 8 the number of a SmoothPath's coefficient rows kept
#: (those of q - q0 and its derivatives 0..5), 9-56 row k at 9 + 8 k (zero-padded), 57-62 the rows'
#: lengths; 63 has a sine (0/1), 64 its amplitude (rad), 65 ω (rad/s), 66 start (s), 67 ramp (s).
TRAJ_SLOTS = 68
_ROWS = 9
_ROW_LEN = 57
_SINE = 63


def pack_trajectory(traj) -> np.ndarray:
    """The float vector (:data:`TRAJ_SLOTS`) of a trajectory with ``path`` (:class:`CubicPath` or
    :class:`SmoothPath`) and ``sine`` (:class:`Sine` or None) attributes, e.g. a :class:`Trajectory`.

    Raises NotImplementedError for other path or sine classes.
    """
    path = getattr(traj, "path", None)
    sine = getattr(traj, "sine", None)
    p = np.zeros(TRAJ_SLOTS)
    if type(path) is CubicPath:
        p[0] = 1.0
        p[5], p[6], p[7] = path.v0_rad_s, path._a2, path._a3
    elif type(path) is SmoothPath:
        p[0] = 2.0
        rows = path._d[:6]  # path_derivatives reads q .. q⁽⁵⁾
        if any(len(row) > 8 for row in rows):
            raise NotImplementedError(f"SmoothPath of order {path.order} has more than 8 coefficients")
        p[8] = len(rows)
        for k, row in enumerate(rows):
            p[_ROWS + 8 * k:_ROWS + 8 * k + len(row)] = row
            p[_ROW_LEN + k] = len(row)
    else:
        raise NotImplementedError(f"no packed form for a path of type {type(path).__name__}")
    p[1], p[2], p[3], p[4] = path.t0_s, path.tf_s, path.q0_rad, path.qf_rad
    if sine is not None:
        if type(sine) is not Sine:
            raise NotImplementedError(f"no packed form for a sine of type {type(sine).__name__}")
        p[_SINE] = 1.0
        p[_SINE + 1:_SINE + 5] = (sine.amplitude_rad, sine._omega, sine.start_s, sine._ramp_s)
    return p


def _smooth_row(tp, k, t_s):
    """Derivative k of the packed SmoothPath (0 beyond the rows kept)."""
    if k >= int(tp[8]):
        return 0.0
    o = _ROWS + 8 * k
    return smooth_path(t_s, tp[1], tp[2], tp[o:o + 8], int(tp[_ROW_LEN + k]))


def path_derivatives(tp, t_s):
    """``(q, q̇, q̈, q⁽³⁾, q⁽⁴⁾, q⁽⁵⁾)`` of the packed trajectory's path at t (``path.derivatives(t, 5)``)."""
    t0 = tp[1]
    tf = tp[2]
    q0 = tp[3]
    qf = tp[4]
    if tp[0] == 1.0:
        q, v, a, j = cubic_path(t_s, t0, tf, q0, qf, tp[5], tp[6], tp[7])
        return q, v, a, j, 0.0, 0.0
    if t_s <= t0 or t_s >= tf:
        return (q0 if t_s <= t0 else qf), 0.0, 0.0, 0.0, 0.0, 0.0
    return (_smooth_row(tp, 0, t_s) + q0, _smooth_row(tp, 1, t_s), _smooth_row(tp, 2, t_s),
            _smooth_row(tp, 3, t_s), _smooth_row(tp, 4, t_s), _smooth_row(tp, 5, t_s))


def trajectory_sine(tp, t_s):
    """``(q, q̇, q̈)`` of the packed trajectory's sine at t (zeros without one)."""
    if tp[_SINE] == 0.0:
        return 0.0, 0.0, 0.0
    return sine_wave(t_s, tp[_SINE + 1], tp[_SINE + 2], tp[_SINE + 3], tp[_SINE + 4])


def trajectory_evaluate(tp, t_s):
    """``(θ_d, θ̇_d, θ̈_d)`` of the packed trajectory at t: :meth:`Trajectory.evaluate`."""
    q, v, a, _, _, _ = path_derivatives(tp, t_s)
    if tp[_SINE] == 0.0:
        return q, v, a
    sq, sv, sa = trajectory_sine(tp, t_s)
    return q + sq, v + sv, a + sa
