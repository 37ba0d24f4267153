"""The object in contact: seed 002 eq. 24-27 assembled into one per-sample state.

:mod:`vdc.subsystems.contact` has the pieces (the filter, the dead zone, the
hybrid required velocity, the force design vector).  An object in contact
carries three states between samples: the filtered force coordinates
``η = [η_m; η_f]`` (eq. 24), the force design vector ``χ_fr`` (text after
Remark 3.2: ``χ̇_fr + C_f χ_fr = A_f C_f Y_f# ^O F*_r``) and the previous
``χ*_r`` (for the required acceleration of eq. 10-11 by a backward
difference).  :class:`HybridObject` holds them and runs one sample in the
order the equations need:

1. η ← filter of ``[Tᵀ; Y_f#] ^O U_C ^C F`` (eq. 24);
2. ``η_mz`` = dead zone of η_m (eq. 25);
3. ``χ*_r = χ_r − A_m η_mz`` (eq. 27), ``^O X*_r = T χ*_r`` (eq. 11);
4. the caller's ``^O F*_r`` (eq. 9, it needs ``X*_r`` and its rate) drives χ_fr;
5. ``^O X_r = T χ*_r + Y_f#ᵀ (χ_fr − A_f η_f)`` (eq. 26).

Steps 1-3 are :meth:`HybridObject.motion`, 4-5 :meth:`HybridObject.close`.
All gains are diagonals (1-D arrays); units as :mod:`vdc.subsystems.contact`.
No MuJoCo import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from vdc.subsystems import contact as ct

__all__ = ["HybridGains", "HybridObject"]


def _diag(name: str, x: ArrayLike, n: int, *, positive: bool) -> NDArray[np.float64]:
    a = np.broadcast_to(np.asarray(x, dtype=float), (n,)).copy()
    if not np.all(np.isfinite(a)) or np.any(a <= 0.0 if positive else a < 0.0):
        raise ValueError(f"{name} must be {n} finite numbers {'> 0' if positive else '>= 0'}, got {a.tolist()!r}")
    return a


@dataclass(frozen=True)
class HybridGains:
    """Diagonal gains of seed 002 eq. 24-27 for a constraint of dimension γ.

    Attributes
    ----------
    c_m_per_s : array_like, shape (6−γ,)
        ``C_m`` (1/s), the motion-space filter of eq. 24.
    c_f_per_s : array_like, shape (γ,)
        ``C_f`` (1/s), the constraint-space filter of eq. 24 and of χ_fr.
    a_m : array_like, shape (6−γ,)
        ``A_m`` ((m/s)/N or (rad/s)/(N m)), eq. 26.
    a_f : array_like, shape (γ,)
        ``A_f``, eq. 26.
    dead_zone : array_like, shape (6−γ,)
        ``Z`` (N or N m), eq. 25.
    """

    c_m_per_s: tuple
    c_f_per_s: tuple
    a_m: tuple
    a_f: tuple
    dead_zone: tuple

    def __post_init__(self) -> None:
        m = len(np.atleast_1d(self.c_m_per_s))
        f = len(np.atleast_1d(self.c_f_per_s))
        if m + f != 6 or not 0 < f < 6:
            raise ValueError(f"c_m_per_s and c_f_per_s must have 6−γ and γ entries (0 < γ < 6), got {m} and {f}")
        object.__setattr__(self, "c_m_per_s", tuple(_diag("c_m_per_s", self.c_m_per_s, m, positive=True)))
        object.__setattr__(self, "c_f_per_s", tuple(_diag("c_f_per_s", self.c_f_per_s, f, positive=True)))
        object.__setattr__(self, "a_m", tuple(_diag("a_m", self.a_m, m, positive=False)))
        object.__setattr__(self, "a_f", tuple(_diag("a_f", self.a_f, f, positive=True)))
        object.__setattr__(self, "dead_zone", tuple(_diag("dead_zone", self.dead_zone, m, positive=False)))

    @property
    def gamma(self) -> int:
        """γ, the dimension of the constraint."""
        return len(self.c_f_per_s)


class HybridObject:
    """The states of eq. 24-27 between samples (module docstring).

    Parameters
    ----------
    gains : HybridGains
    dt_s : float
        Sample time of the object's part (s), > 0.
    """

    def __init__(self, gains: HybridGains, dt_s: float) -> None:
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"dt_s must be a finite number > 0, got {dt_s!r}")
        self.gains = gains
        self.dt_s = float(dt_s)
        self._c = np.array(gains.c_m_per_s + gains.c_f_per_s)
        self._a_m = np.array(gains.a_m)
        self._a_f = np.array(gains.a_f)
        self._c_f = np.array(gains.c_f_per_s)
        self._z = np.array(gains.dead_zone)
        self._gamma = gains.gamma
        self.reset()

    def reset(self, eta: ArrayLike | None = None, chi_fr: ArrayLike | None = None) -> None:
        """States to ``eta`` (6,) and ``chi_fr`` (γ,) (default zero); no previous ``χ*_r``."""
        self.eta = np.zeros(6) if eta is None else np.asarray(eta, dtype=float).copy()
        self.chi_fr = np.zeros(self._gamma) if chi_fr is None else np.asarray(chi_fr, dtype=float).copy()
        self.chi_star_prev: NDArray[np.float64] | None = None

    @property
    def eta_m(self) -> NDArray[np.float64]:
        return self.eta[: 6 - self._gamma]

    @property
    def eta_f(self) -> NDArray[np.float64]:
        return self.eta[6 - self._gamma:]

    def motion(self, t: NDArray[np.float64], y_f_pinv: NDArray[np.float64], f_o: NDArray[np.float64],
               chi_r: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Steps 1-3: filter ``^O F`` (eq. 24), dead zone (eq. 25), ``χ*_r`` (eq. 27) and its backward difference.

        Parameters
        ----------
        t : ndarray, shape (6, 6−γ)
        y_f_pinv : ndarray, shape (γ, 6)
        f_o : ndarray, shape (6,)
            ``^O U_C ^C F``: the measured force the chain exerts on the object, in {O}.
        chi_r : ndarray, shape (6−γ,)
            Required free-motion coordinates (e.g. ``χ_d + Λ E``).

        Returns
        -------
        chi_star : ndarray, shape (6−γ,)
            ``χ*_r`` (eq. 27).
        chi_star_rate : ndarray, shape (6−γ,)
            ``(χ*_r − χ*_r⁻) / T`` (zero at the first sample).
        """
        self.eta = ct.filter_step(self.eta, ct.force_coordinates(t, y_f_pinv, f_o), self._c, self.dt_s)
        chi_star = chi_r - self._a_m * ct.dead_zone(self.eta_m, self._z)
        rate = np.zeros_like(chi_star) if self.chi_star_prev is None else (chi_star - self.chi_star_prev) / self.dt_s
        self.chi_star_prev = chi_star
        return chi_star, rate

    def close(self, t: NDArray[np.float64], y_f_pinv: NDArray[np.float64], chi_star: NDArray[np.float64],
              f_star_r: NDArray[np.float64]) -> NDArray[np.float64]:
        """Steps 4-5: χ_fr driven by ``Y_f# ^O F*_r``, then ``^O X_r`` of eq. 26, shape (6,)."""
        self.chi_fr = ct.force_design_step(self.chi_fr, y_f_pinv, f_star_r, self._a_f, self._c_f, self.dt_s)
        return t @ chi_star + y_f_pinv.T @ (self.chi_fr - self._a_f * self.eta_f)

    def constraint_velocity_error(self) -> NDArray[np.float64]:
        """``χ_fr − A_f η_f`` (γ,): the constraint part of ``X_r`` (eq. 31's left side without χ_f)."""
        return self.chi_fr - self._a_f * self.eta_f
