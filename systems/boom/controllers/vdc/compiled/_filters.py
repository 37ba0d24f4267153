"""numba copies of the streaming filters of :mod:`vdc.filters` and :class:`systems.boom.controllers.vdc.flexible_link.SecondOrderLowPass`.

Each filter keeps its state in a slot of a float64 state vector ``s``
starting at index ``i`` (flags stored as 0.0 / 1.0); the operations are
those of the Python classes in the same order, so the floats are the same.

Layouts
-------
derivative (eq. 6.2, :class:`vdc.filters.DerivativeFilter`), 7 slots:
    ``x1, x2, x3, x4, x5, primed, last``; the constant ``inv = 1/(35 h)``
    is passed by the caller.
GMA (eq. 6.3, :class:`vdc.filters.GMAFilter`), 2 slots: ``y, primed``;
    constants ``a = α``, ``b = 1 - α``.
second-order low-pass (:class:`systems.boom.controllers.vdc.flexible_link.SecondOrderLowPass`),
    5 slots: ``x1, x2, y1, y2, primed``; constants ``b0, b1, b2, a1, a2``.
"""

from __future__ import annotations

import numba

DERIV_SLOTS = 7
GMA_SLOTS = 2
LOWPASS_SLOTS = 5


def deriv_pack(f, s, i: int) -> None:
    """Copy a :class:`vdc.filters.DerivativeFilter`'s state into ``s[i:i+7]`` (pure Python)."""
    s[i:i + 7] = (f._x1, f._x2, f._x3, f._x4, f._x5, 1.0 if f._primed else 0.0, f._last)


def gma_pack(f, s, i: int) -> None:
    """Copy a :class:`vdc.filters.GMAFilter`'s state into ``s[i:i+2]`` (pure Python)."""
    s[i:i + 2] = (f._y, 1.0 if f._primed else 0.0)


def lowpass_pack(f, s, i: int) -> None:
    """Copy a :class:`systems.boom.controllers.vdc.flexible_link.SecondOrderLowPass`'s state into ``s[i:i+5]`` (pure Python)."""
    s[i:i + 5] = (f._x1, f._x2, f._y1, f._y2, 1.0 if f._primed else 0.0)


@numba.njit(cache=True)
def deriv_reset(s, i, value):
    """``DerivativeFilter.reset(value)`` (a primed history of ``value``)."""
    s[i] = value
    s[i + 1] = value
    s[i + 2] = value
    s[i + 3] = value
    s[i + 4] = value
    s[i + 5] = 1.0
    s[i + 6] = 0.0


@numba.njit(cache=True)
def deriv_unprime(s, i):
    """``DerivativeFilter.reset(None)``."""
    for j in range(5):
        s[i + j] = 0.0
    s[i + 5] = 0.0
    s[i + 6] = 0.0


@numba.njit(cache=True)
def deriv_update(s, i, inv, sample):
    """``DerivativeFilter.update(sample)``: eq. 6.2."""
    if s[i + 5] == 0.0:
        deriv_reset(s, i, sample)
    x1 = s[i]
    x2 = s[i + 1]
    x3 = s[i + 2]
    x4 = s[i + 3]
    d = (5.0 * (sample - s[i + 4]) + 3.0 * (x1 - x4) + (x2 - x3)) * inv
    s[i + 4] = x4
    s[i + 3] = x3
    s[i + 2] = x2
    s[i + 1] = x1
    s[i] = sample
    s[i + 6] = d
    return d


@numba.njit(cache=True)
def gma_update(s, i, a, b, sample):
    """``GMAFilter.update(sample)``: eq. 6.3."""
    if s[i + 1] == 0.0:
        s[i] = sample
        s[i + 1] = 1.0
    y = b * s[i] + a * sample
    s[i] = y
    return y


@numba.njit(cache=True)
def lowpass_update(s, i, b0, b1, b2, a1, a2, x):
    """``SecondOrderLowPass.update(x)``."""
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
