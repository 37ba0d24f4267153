"""Scalar metrics of a run, computed from the logged series (SI inputs).

Angles are reported in degrees and lengths in millimetres where a person
reads them (the key says so); everything is computed from the CSV series, so
the numbers can be re-derived from ``timeseries.csv``.
"""

from __future__ import annotations

import numpy as np


def window(t: np.ndarray, start: float, stop: float) -> np.ndarray:
    """Boolean mask of ``start <= t <= stop`` (with a 1e-12 s tolerance)."""
    return (t >= start - 1e-12) & (t <= stop + 1e-12)


def rms(x: np.ndarray) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x))) if x.size else float("nan")


def max_abs(x: np.ndarray) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.max(np.abs(x))) if x.size else float("nan")


def mean(x: np.ndarray) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.mean(x)) if x.size else float("nan")


def peak_to_peak_detrended(t: np.ndarray, y: np.ndarray) -> float:
    """Peak-to-peak of ``y`` after removing its least-squares line (m)."""
    if len(t) < 3:
        return float("nan")
    coeff = np.polyfit(t - t[0], y, 1)
    resid = y - np.polyval(coeff, t - t[0])
    return float(resid.max() - resid.min())
