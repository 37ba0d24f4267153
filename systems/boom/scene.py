"""Where the boom's tip reference and estimate are drawn in the 3-D scene."""

from __future__ import annotations

import numpy as np


def tip_arc_to_xz(
    theta: np.ndarray, tip_arc: np.ndarray, *, length_m: float, pivot_xz: tuple[float, float] | np.ndarray
) -> np.ndarray:
    """World (x, z) of a tip given as boom angle θ and tip arc y = L θ + w (eq. 5.22).

    The deflection w = y - L θ is normal to the undeformed boom, which leaves
    the pivot at angle θ: p = pivot + L (cos θ, sin θ) + w (-sin θ, cos θ).
    This inverts how :class:`systems.boom.plant.BoomPlant` defines
    ``tip_true`` (w is the tip's offset normal to the rigid boom); the point
    sits at L along the rigid boom, i.e. without the axial shortening of the
    bent boom that the arc drops (a few mm at the rest deflection).
    ``pivot_xz`` is one point or one per sample.  Returns shape (n, 2).
    """
    theta = np.asarray(theta, dtype=float)
    arc = np.asarray(tip_arc, dtype=float)
    pivot = np.asarray(pivot_xz, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    w = arc - length_m * theta
    x = length_m * c - w * s
    z = length_m * s + w * c
    return np.stack([x, z], axis=-1) + pivot


def xz_to_world(xz: np.ndarray) -> np.ndarray:
    """(n, 2) world (x, z) → (n, 3) world points in the y = 0 plane."""
    xz = np.asarray(xz, dtype=float)
    out = np.zeros((len(xz), 3))
    out[:, 0] = xz[:, 0]
    out[:, 2] = xz[:, 1]
    return out
