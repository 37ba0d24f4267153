"""Signal conditioning of the real-time controller (thesis Sec. 6.2, App. A Table 2).

* :class:`DerivativeFilter` — the "optimal estimation of derivative" of eq. 6.2,
  a 6-point FIR differentiator::

      ẋ(kh) = [5x(kh) + 3x(kh-h) + x(kh-2h) - x(kh-3h) - 3x(kh-4h) - 5x(kh-5h)] / (35h)

  (the printed last term "5x(5h)" is a typo for ``5x(kh-5h)``).  It is the
  least-squares slope of a straight line through the last six samples, so it
  is exact for ramps; its weights are antisymmetric about the window centre,
  so it has a constant group delay of 2.5 samples: for any quadratic signal
  it returns exactly ``ẋ(kh - 2.5h)``.  Table 2 uses it for θ̇, the tip arc
  (angular) velocities and ``ḟ_pr``.
* :class:`SecondOrderLowPass` — a unit-DC-gain 2nd-order low-pass (Tustin,
  pre-warped corner; not in the thesis: the boom VDC's optional root-force
  filter, :class:`systems.boom.controllers.vdc.gains.SignalConditioning`).
* :class:`GMAFilter` — the geometric moving average of eq. 6.3,
  ``y(k) = (1 - α) y(k-1) + α u(k)`` with α = 0.04 (unit DC gain; at
  h = 2 ms the time constant is ``-h / ln(1 - α)`` ≈ 49 ms).  Table 2 uses it
  for the pressures, piston forces and piston velocities.
* :class:`AlphaBetaFilter` — an α-β tracking filter, position and rate from a
  quantised encoder (seed 001's crane: the paper does not say how it gets the
  joint rates).
* :class:`FirstOrderLag` — ``y⁺ = c y + (1 − c) u`` with ``c = e^{−r h}``, the
  first-order filters of seed 001 eq. 35-36 (force reference and estimate).

Each per-sample update is written once, as a plain function over a slot of a
float64 state vector (numba-compilable, no numba import here):
:func:`derivative_update` (:data:`DERIVATIVE_SLOTS` slots ``x1..x5, primed,
last``, the constant ``1/(35 h)`` passed in) and :func:`gma_update`
(:data:`GMA_SLOTS` slots ``y, primed``, the constants α and 1 - α passed in)
and :func:`lowpass_update` (:data:`LOWPASS_SLOTS` slots ``x1, x2, y1, y2,
primed``, the constants ``b0, b1, b2, a1, a2`` passed in).
A controller keeps its filters as slots of its own state vector; the
streaming classes :class:`DerivativeFilter` and :class:`GMAFilter` are the
same functions on a vector of their own, with ``reset(value)`` /
``update(sample) -> float``.  A filter built (or reset) without a value is
*unprimed* (primed slot 0.0): its first update fills the history with that
sample (derivative 0, GMA output = sample), so a filter started on a
non-zero signal does not spike.  The array functions
:func:`derivative_fir6` and :func:`gma` reproduce the streaming filters
sample-for-sample for offline use.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "AlphaBetaFilter",
    "FirstOrderLag",
    "DERIVATIVE_SLOTS",
    "DERIVATIVE_WEIGHTS",
    "DerivativeFilter",
    "GMA_ALPHA",
    "GMA_SLOTS",
    "GMAFilter",
    "LOWPASS_SLOTS",
    "SecondOrderLowPass",
    "derivative_fir6",
    "derivative_reset",
    "derivative_unprime",
    "derivative_update",
    "gma",
    "gma_time_constant",
    "gma_update",
    "lowpass_update",
]

#: Weights of eq. 6.2 for x(kh), x(kh-h), ..., x(kh-5h); divide by 35 h.
DERIVATIVE_WEIGHTS: tuple[float, ...] = (5.0, 3.0, 1.0, -1.0, -3.0, -5.0)
#: α_gma of eq. 6.3 used in the thesis (Sec. 6.2).
GMA_ALPHA: float = 0.04


def _check_sample_time(sample_time_s: float) -> float:
    h = float(sample_time_s)
    if not (h > 0.0 and math.isfinite(h)):
        raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
    return h


def _check_alpha(alpha: float) -> float:
    a = float(alpha)
    if not 0.0 < a <= 1.0:
        raise ValueError(f"alpha must be in (0, 1], got {alpha!r}")
    return a


#: State slots of one eq. 6.2 filter: x(kh-h) .. x(kh-5h), primed (0/1), last output.
DERIVATIVE_SLOTS = 7
#: State slots of one eq. 6.3 filter: y(k-1), primed (0/1).
GMA_SLOTS = 2
#: State slots of one :class:`SecondOrderLowPass`: x(k-1), x(k-2), y(k-1), y(k-2), primed (0/1).
LOWPASS_SLOTS = 5


def derivative_reset(s, i, value):
    """Fill the 5-sample history of the eq. 6.2 filter at ``s[i:i+7]`` with ``value`` (primed, output 0)."""
    s[i] = value
    s[i + 1] = value
    s[i + 2] = value
    s[i + 3] = value
    s[i + 4] = value
    s[i + 5] = 1.0
    s[i + 6] = 0.0


def derivative_unprime(s, i):
    """Unprime the eq. 6.2 filter at ``s[i:i+7]`` (its next sample fills the history)."""
    for j in range(7):
        s[i + j] = 0.0


def derivative_update(s, i, inv, sample):
    """Push x(kh) into the eq. 6.2 filter at ``s[i:i+7]``; returns ẋ(kh).

    ``inv`` = 1/(35 h) (1/s).  An unprimed filter first fills its history
    with the sample (derivative 0).
    """
    if s[i + 5] == 0.0:
        derivative_reset(s, i, sample)
    x1 = s[i]
    x2 = s[i + 1]
    x3 = s[i + 2]
    x4 = s[i + 3]
    d = (5.0 * (sample - s[i + 4]) + 3.0 * (x1 - x4) + (x2 - x3)) * inv  # eq. 6.2
    s[i + 4] = x4
    s[i + 3] = x3
    s[i + 2] = x2
    s[i + 1] = x1
    s[i] = sample
    s[i + 6] = d
    return d


def gma_update(s, i, alpha, beta, sample):
    """Push u(k) into the eq. 6.3 filter at ``s[i:i+2]``; returns y(k) = β y(k-1) + α u(k) (β = 1 - α).

    An unprimed filter first sets y(k-1) = u(k).
    """
    if s[i + 1] == 0.0:
        s[i] = sample
        s[i + 1] = 1.0
    y = beta * s[i] + alpha * sample  # eq. 6.3
    s[i] = y
    return y


def lowpass_update(s, i, b0, b1, b2, a1, a2, x):
    """Push x(k) into the :class:`SecondOrderLowPass` at ``s[i:i+5]``; returns y(k).

    ``y(k) = b0 x(k) + b1 x(k-1) + b2 x(k-2) - a1 y(k-1) - a2 y(k-2)``; an
    unprimed filter first sets its whole state to x(k) (output = input).
    """
    if s[i + 4] == 0.0:
        s[i] = x
        s[i + 1] = x
        s[i + 2] = x
        s[i + 3] = x
        s[i + 4] = 1.0
        return x
    y = b0 * x + b1 * s[i] + b2 * s[i + 1] - a1 * s[i + 2] - a2 * s[i + 3]
    s[i + 1] = s[i]
    s[i] = x
    s[i + 3] = s[i + 2]
    s[i + 2] = y
    return y


class DerivativeFilter:
    """Streaming 6-point derivative estimator of eq. 6.2 (:func:`derivative_update` on its own state).

    Parameters
    ----------
    sample_time_s : float
        Sampling period h (s), > 0 (2 ms in the thesis).
    initial : float or None, keyword-only
        Fill the history with this value (derivative 0); ``None`` (default)
        leaves the filter unprimed (first sample fills it).

    Examples
    --------
    >>> d = DerivativeFilter(0.002)
    >>> rate = d.update(theta_measured)        # doctest: +SKIP
    """

    __slots__ = ("_inv", "state")

    def __init__(self, sample_time_s: float, *, initial: float | None = None) -> None:
        self._inv = 1.0 / (35.0 * _check_sample_time(sample_time_s))
        #: The :data:`DERIVATIVE_SLOTS` state slots (layout of :func:`derivative_update`).
        self.state = np.zeros(DERIVATIVE_SLOTS)
        self.reset(initial)

    @property
    def inv(self) -> float:
        """1/(35 h) (1/s), the constant of :func:`derivative_update`."""
        return self._inv

    @property
    def sample_time_s(self) -> float:
        """h (s)."""
        return 1.0 / (35.0 * self._inv)

    @property
    def value(self) -> float:
        """The last output (units of the signal per second)."""
        return float(self.state[6])

    @property
    def primed(self) -> bool:
        return bool(self.state[5] != 0.0)

    def reset(self, value: float | None = None) -> None:
        """Fill the 5-sample history with ``value`` (or unprime it if ``None``)."""
        if value is None:
            derivative_unprime(self.state, 0)
        else:
            derivative_reset(self.state, 0, float(value))

    def update(self, sample: float) -> float:
        """Push x(kh) and return the estimate of ẋ(kh) (eq. 6.2)."""
        return float(derivative_update(self.state, 0, self._inv, sample))


class GMAFilter:
    """Streaming geometric moving average of eq. 6.3 (:func:`gma_update` on its own state).

    Parameters
    ----------
    alpha : float, keyword-only
        α_gma in (0, 1]; default 0.04 (Sec. 6.2).
    initial : float or None, keyword-only
        Initial output y(-1); ``None`` (default): unprimed, the first sample
        becomes y(-1) (so the first output equals it).
    """

    __slots__ = ("_a", "_b", "state")

    def __init__(self, *, alpha: float = GMA_ALPHA, initial: float | None = None) -> None:
        self._a = _check_alpha(alpha)
        self._b = 1.0 - self._a
        #: The :data:`GMA_SLOTS` state slots (layout of :func:`gma_update`).
        self.state = np.zeros(GMA_SLOTS)
        self.reset(initial)

    @property
    def alpha(self) -> float:
        return self._a

    @property
    def beta(self) -> float:
        """1 - α, the other constant of :func:`gma_update`."""
        return self._b

    @property
    def value(self) -> float:
        """The current output y(k)."""
        return float(self.state[0])

    @property
    def primed(self) -> bool:
        return bool(self.state[1] != 0.0)

    def reset(self, value: float | None = None) -> None:
        """Set y(k-1) = ``value`` (or unprime the filter if ``None``)."""
        self.state[0] = 0.0 if value is None else float(value)
        self.state[1] = 0.0 if value is None else 1.0

    def update(self, sample: float) -> float:
        """Push u(k) and return y(k) = (1 - α) y(k-1) + α u(k) (eq. 6.3)."""
        return float(gma_update(self.state, 0, self._a, self._b, sample))


class SecondOrderLowPass:
    """Streaming 2nd-order low-pass with unit DC gain (Tustin, pre-warped corner).

    ``H(s) = ω_c² / (s² + 2ζ ω_c s + ω_c²)`` discretised by the bilinear
    transform with the corner pre-warped (``ω_c → (2/h) tan(ω_c h/2)``), so
    the discrete filter has exactly ``|H| = 1/(2ζ)`` at the corner.  Like the
    other filters here it is *unprimed* after construction or :meth:`reset`:
    the first :meth:`update` sets the whole state to that sample (output =
    input, no start-up transient).  :func:`lowpass_update` on a state of
    its own; :attr:`coefficients` are its constants.

    Parameters
    ----------
    corner_hz : float
        Corner frequency f_c > 0, below the Nyquist frequency 1/(2h).
    damping_ratio : float
        ζ > 0 (1/√2: Butterworth, maximally flat).
    sample_time_s : float
        h (s).
    """

    __slots__ = ("b0", "b1", "b2", "a1", "a2", "state")

    def __init__(self, corner_hz: float, damping_ratio: float, sample_time_s: float) -> None:
        h = float(sample_time_s)
        fc = float(corner_hz)
        z = float(damping_ratio)
        if not (math.isfinite(h) and h > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
        if not (math.isfinite(fc) and 0.0 < fc < 0.5 / h):
            raise ValueError(f"corner_hz must be in (0, {0.5 / h:g}) Hz, got {corner_hz!r}")
        if not (math.isfinite(z) and z > 0.0):
            raise ValueError(f"damping_ratio must be a finite number > 0, got {damping_ratio!r}")
        k = 2.0 / h
        w = k * math.tan(math.pi * fc * h)  # pre-warped ω_c
        a0 = k * k + 2.0 * z * w * k + w * w
        self.b0 = w * w / a0
        self.b1 = 2.0 * self.b0
        self.b2 = self.b0
        self.a1 = (2.0 * w * w - 2.0 * k * k) / a0
        self.a2 = (k * k - 2.0 * z * w * k + w * w) / a0
        #: The :data:`LOWPASS_SLOTS` state slots (layout of :func:`lowpass_update`).
        self.state = np.zeros(LOWPASS_SLOTS)
        self.reset()

    @property
    def coefficients(self) -> tuple[float, float, float, float, float]:
        """``(b0, b1, b2, a1, a2)``, the constants of :func:`lowpass_update`."""
        return (self.b0, self.b1, self.b2, self.a1, self.a2)

    def reset(self) -> None:
        """Unprime: the next :meth:`update` starts the filter at rest on its sample."""
        self.state[:] = 0.0

    def update(self, x: float) -> float:
        """Filter one sample; returns the output."""
        return float(lowpass_update(self.state, 0, self.b0, self.b1, self.b2, self.a1, self.a2, x))


def gma_time_constant(*, alpha: float = GMA_ALPHA, sample_time_s: float) -> float:
    """Equivalent first-order time constant ``-h / ln(1 - α)`` of eq. 6.3 (s)."""
    a = _check_alpha(alpha)
    h = _check_sample_time(sample_time_s)
    return -h / math.log1p(-a) if a < 1.0 else 0.0


def derivative_fir6(
    x: ArrayLike, *, sample_time_s: float, initial: float | None = None
) -> NDArray[np.float64]:
    """Eq. 6.2 applied along axis 0 of an array (offline version).

    Parameters
    ----------
    x : array_like, shape (n, ...)
        Samples x(0), x(h), ... along axis 0.
    sample_time_s : float, keyword-only
        h (s).
    initial : float or None, keyword-only
        History before x(0); ``None`` uses x(0) (matches an unprimed
        :class:`DerivativeFilter`).

    Returns
    -------
    ndarray, shape (n, ...)
        ẋ estimates; identical to feeding :class:`DerivativeFilter`.
    """
    h = _check_sample_time(sample_time_s)
    xa = np.asarray(x, dtype=float)
    if xa.ndim == 0 or xa.shape[0] == 0:
        raise ValueError(f"x must be a non-empty array with samples along axis 0, got shape {xa.shape}")
    pad_value = xa[0] if initial is None else np.full_like(xa[0], float(initial))
    xp = np.concatenate([np.broadcast_to(pad_value, (5,) + xa.shape[1:]), xa], axis=0)
    n = xa.shape[0]
    s = [xp[5 - k : 5 - k + n] for k in range(6)]  # s[k] = x(kh - k h)
    return (5.0 * (s[0] - s[5]) + 3.0 * (s[1] - s[4]) + (s[2] - s[3])) / (35.0 * h)


def gma(u: ArrayLike, *, alpha: float = GMA_ALPHA, initial: float | None = None) -> NDArray[np.float64]:
    """Eq. 6.3 applied along axis 0 of an array (offline version).

    Parameters
    ----------
    u : array_like, shape (n, ...)
        Input samples along axis 0.
    alpha : float, keyword-only
        α_gma in (0, 1] (default 0.04).
    initial : float or None, keyword-only
        y(-1); ``None`` uses u(0) (matches an unprimed :class:`GMAFilter`).

    Returns
    -------
    ndarray, shape (n, ...)
    """
    a = _check_alpha(alpha)
    ua = np.asarray(u, dtype=float)
    if ua.ndim == 0 or ua.shape[0] == 0:
        raise ValueError(f"u must be a non-empty array with samples along axis 0, got shape {ua.shape}")
    y0 = ua[0] if initial is None else np.full_like(ua[0], float(initial))
    zi = np.asarray((1.0 - a) * y0)[np.newaxis, ...]
    from scipy.signal import lfilter  # here, not at import: scipy.signal costs ~1 s and no run needs it

    y, _ = lfilter([a], [1.0, a - 1.0], ua, axis=0, zi=zi)
    return y


class AlphaBetaFilter:
    """α-β tracking filter: position and rate from a quantised encoder.

    Gains from the bandwidth ``w = 2π f h``: ``α = min(1, 2w)``, ``β = w²``;
    predict ``x̂ = x + h v``, correct with the residual ``r = z − x̂``:
    ``x = x̂ + α r``, ``v = v + (β/h) r``.

    Parameters
    ----------
    bandwidth_hz : float
        f (Hz).
    sample_time_s : float
        h (s).
    """

    __slots__ = ("alpha", "beta", "dt", "x", "v")

    def __init__(self, bandwidth_hz: float, sample_time_s: float) -> None:
        dt = _check_sample_time(sample_time_s)
        if not (math.isfinite(bandwidth_hz) and bandwidth_hz > 0.0):
            raise ValueError(f"bandwidth_hz must be a finite number > 0, got {bandwidth_hz!r}")
        w = 2.0 * math.pi * bandwidth_hz * dt
        self.alpha = min(1.0, 2.0 * w)
        self.beta = w * w
        self.dt = dt
        self.x = 0.0
        self.v = 0.0

    def reset(self, x: float) -> None:
        """At rest at ``x``."""
        self.x, self.v = x, 0.0

    def step(self, z: float) -> tuple[float, float]:
        """Push the reading ``z``; the (position, rate) estimate."""
        xp = self.x + self.dt * self.v
        r = z - xp
        self.x = xp + self.alpha * r
        self.v = self.v + self.beta / self.dt * r
        return self.x, self.v


class FirstOrderLag:
    """``y⁺ = c y + (1 − c) u``, ``c = e^{−r h}`` (seed 001 eq. 35-36, ``φ̃̇ = c_f (φ − φ̃)`` discretised).

    Parameters
    ----------
    rate_per_s : float
        r (1/s), > 0.
    sample_time_s : float
        h (s).
    """

    __slots__ = ("c", "value")

    def __init__(self, rate_per_s: float, sample_time_s: float) -> None:
        if not (math.isfinite(rate_per_s) and rate_per_s > 0.0):
            raise ValueError(f"rate_per_s must be a finite number > 0, got {rate_per_s!r}")
        self.c = math.exp(-rate_per_s * _check_sample_time(sample_time_s))
        #: The output y (units of the input).
        self.value = 0.0

    def reset(self, value: float) -> None:
        self.value = value

    def update(self, u: float) -> float:
        self.value = self.c * self.value + (1.0 - self.c) * u
        return self.value
