"""Two-rate VDC: dynamics at a slow rate, feedback at a fast one (seed 002 Sec. 4).

Seed 002 computes "the feedback control part" at 400 Hz and "all dynamics
compensation, parameter adjustment, kinematics, and filtered force feedback"
at 100 Hz.  For an open chain the split is exact algebra: the backward pass
(seed 002 eq. 17) is linear in the net forces and the tip force, so the
required joint moments are the sum of

* the feed-forward part, ``zᵀ`` of the pass of ``Y θ̂`` net forces and the
  object's ``F*_r`` (slow, held between slow samples), and
* the feedback part, ``zᵀ`` of the pass of ``K (V_r − V)`` net forces and
  ``K_O (X_r − X)`` at the tip, with the fresh velocities and the held
  transforms (fast).

:class:`Multirate` says which fast samples are slow ones;
:func:`split_torques` adds the two parts.  No MuJoCo import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from vdc.subsystems.open_chain import backward_forces

__all__ = ["Multirate", "split_torques"]


@dataclass(frozen=True)
class Multirate:
    """A fast period and a slow one that is a whole multiple of it.

    Attributes
    ----------
    fast_period_s, slow_period_s : float
        E.g. 0.0025 and 0.01 (400/100 Hz), s.
    """

    fast_period_s: float
    slow_period_s: float

    def __post_init__(self) -> None:
        for name in ("fast_period_s", "slow_period_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        r = self.slow_period_s / self.fast_period_s
        if abs(r - round(r)) > 1e-9 * r or round(r) < 1:
            raise ValueError(f"slow_period_s {self.slow_period_s!r} must be a whole multiple of fast_period_s "
                             f"{self.fast_period_s!r} (ratio {r!r})")

    @property
    def ratio(self) -> int:
        """Fast samples per slow one."""
        return int(round(self.slow_period_s / self.fast_period_s))

    def is_slow(self, k: int) -> bool:
        """Whether fast sample ``k`` (0, 1, …) also runs the slow part (k = 0, ratio, 2·ratio, …)."""
        return k % self.ratio == 0


def split_torques(u: NDArray[np.float64], tau_feedforward: NDArray[np.float64], nets_feedback: NDArray[np.float64],
                  tip_feedback: NDArray[np.float64]) -> NDArray[np.float64]:
    """``τ_ff + zᵀ F_fb``: the held feed-forward joint moments plus those of the feedback net forces.

    Parameters
    ----------
    u : ndarray, shape (n, 6, 6)
        ``^{B_{k−1}}U_{B_k}`` (held from the slow sample).
    tau_feedforward : ndarray, shape (n,)
        ``zᵀ ^{B_k}F`` of the feed-forward pass (N m).
    nets_feedback : ndarray, shape (n, 6)
        ``K_k (V_rk − V_k)`` per link, in {B_k}.
    tip_feedback : ndarray, shape (6,)
        The feedback part of the tip force, in {B_n}.

    Returns
    -------
    ndarray, shape (n,)
        The required joint moments ``zᵀ ^{B_k}F_r`` (N m), a new array.
    """
    return tau_feedforward + backward_forces(u, nets_feedback, tip_feedback)[:, 5]
