"""Baseline P controller of the boom's piston position (thesis Sec. 7, Fig. 7.4).

``u = K_p (x_d - x)``, saturated to ±10 V, with ``x = x(θ)`` from the encoder
by eq. 5.34 and ``x_d = x(θ_d)`` from the same trajectory the VDC follows.
The thesis compares the VDC with "a simple P-controller" driving the same
path but gives no gain; :class:`PGains` says how the default was chosen
(:mod:`systems.boom.studies.tune_p`, which uses :func:`select_kp`).  If an observer is
given it runs passively (its estimate never enters u), so the record also
carries the tip arc ``L θ + ŷ_t`` for the comparison plots.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

from hydraulics.params import CylinderParams
from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.params.geometry import ClosedChainGeometry
from systems.boom.controllers.vdc.controller import THETA_MARGIN_RAD, TipObserver, tip_from_estimate
from dataclasses import dataclass

from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics
from systems.boom.measurements import Measurements
from vdc.trajectory import Trajectory

__all__ = ["P_GAIN_SETS", "PController", "PGains", "evaluate_kp_candidates", "get_p_gains", "select_kp"]


@dataclass(frozen=True)
class PGains:
    """Baseline P controller u = K_p (x_d - x) (thesis Sec. 7, Fig. 7.4).

    The thesis gives no value for K_p.  The default, **200 V/m**, is what
    the procedure of :mod:`systems.boom.studies.tune_p` selects (``python -m
    systems.boom.studies.tune_p``; rerun it after changing the plant and update this
    value; ``tests/systems/boom/test_boom_p_baseline.py`` checks that they agree).
    The valve saturates at 50 mm of stroke error.

    Procedure.  Candidates 50-1000 V/m, each

    1. run on every closed-loop scenario (measurement 1-4, payload) with
       seeds 0, 1, 2 and checked *at rest*: over the last 5 s before the sine
       starts (measurement 1: the last 5 s of the run) the valve voltage RMS
       ≤ 0.1 V and the piston speed RMS ≤ 5 mm/s; finite; piston inside
       [-1 mm, 300 mm];
    2. linearised while the piston *slides* (viscous friction on, stiction
       off; ideal encoder), at the static equilibria from the rest angle to
       50° with 60 and 90 kg on the tip: no pole with damping ratio ≤ 0.

    Admissible: 1 and 2.  Objective: the RMS boom-angle error on the
    measurement-1 path (worst seed), smallest wins.

    Why not a higher gain (the former 800 V/m limit-cycled in the boom's second
    mode while the piston slides), the stable window and the default's results
    (measured): docs/boom.md (controllers/p.py, "Why 200 V/m").
    """

    kp_v_per_m: float = 200.0

    def __post_init__(self) -> None:
        v = self.kp_v_per_m
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0.0:
            raise ValueError(f"kp_v_per_m must be a finite number >= 0, got {v!r}")


P_GAIN_SETS: dict[str, PGains] = {"default": PGains()}


def get_p_gains(name: "str | PGains" = "default") -> PGains:
    """A :class:`PGains` by name, or pass one through."""
    if isinstance(name, PGains):
        return name
    try:
        return P_GAIN_SETS[name]  # type: ignore[index]
    except (KeyError, TypeError):
        raise ValueError(f"unknown P gain set {name!r}; choose one of {sorted(P_GAIN_SETS)}") from None


class PController:
    """Proportional piston-position controller (a :class:`scenarios.protocols.Controller`).

    Parameters
    ----------
    geometry : params.ClosedChainGeometry
        For eq. 5.34 (x from θ).
    gains : float or PGains
        K_p (V/m), or a :class:`PGains`.
    trajectory : vdc.trajectory.Trajectory
        θ_d(t).
    observer : TipObserver or None
        Optional, passive (record only).
    boom_length_m : float, keyword-only
        L of eq. 5.22 for the recorded tip arc (default 4.5 m).
    static_tip : callable, keyword-only
        θ ↦ static tip deflection y_t(θ) (m) for the recorded tip reference
        ``tip_ref = L θ_d + y_t(θ_d)``, the same desired tip as the VDC's
        (:class:`systems.boom.controllers.vdc.flexible_link.StaticDeflectionTable`); default none
        (``L θ_d``).  Record only: P control ignores the tip.
    sample_time_s : float, keyword-only
        Control period (s).
    u_max_v : float, keyword-only
        Saturation (V).
    cylinder : hydraulics.params.CylinderParams, keyword-only
        The cylinder whose stroke bounds eq. 5.34 (default: the thesis'
        Ø35/25-300).
    """

    def __init__(
        self,
        geometry: ClosedChainGeometry,
        gains: float | PGains,
        trajectory: Trajectory,
        observer: TipObserver | None = None,
        *,
        boom_length_m: float = 4.5,
        sample_time_s: float = SAMPLE_TIME_S,
        u_max_v: float = 10.0,
        static_tip: Callable[[float], float] | None = None,
        cylinder: CylinderParams | None = None,
    ) -> None:
        kp = gains.kp_v_per_m if isinstance(gains, PGains) else float(gains)
        if not (math.isfinite(kp) and kp >= 0.0):
            raise ValueError(f"K_p must be a finite number >= 0, got {gains!r}")
        if not hasattr(trajectory, "evaluate"):
            raise ValueError(f"trajectory must have evaluate(t), got {trajectory!r}")
        self.kp_v_per_m = kp
        self.kin = ClosedChainKinematics(geometry) if cylinder is None else ClosedChainKinematics(geometry, cylinder)
        self.trajectory = trajectory
        self.observer = observer
        self.boom_length_m = float(boom_length_m)
        self.sample_time_s = float(sample_time_s)
        self.u_max_v = float(u_max_v)
        self.static_tip = static_tip
        self._lo = self.kin.theta_min - THETA_MARGIN_RAD
        self._hi = self.kin.theta_max + THETA_MARGIN_RAD
        self._record: dict[str, float] = {}

    @property
    def record(self) -> dict[str, float]:
        """``theta``, ``theta_ref``, ``x``, ``x_ref``, ``u``, ``saturated``, ``tip_ref``, ``tip_est``, ``y_t``."""
        return self._record

    def _clamp(self, th: float) -> float:
        return self._lo if th < self._lo else (self._hi if th > self._hi else th)

    def reset(self, meas: Measurements) -> None:
        if self.observer is not None:
            self.observer.reset(meas)
        self._record = {}

    def step(self, t_s: float, meas: Measurements) -> tuple[float]:
        """One control period; returns ``(u,)``, the valve voltage (V), saturated."""
        th = self._clamp(meas.theta_rad)
        th_d = self.trajectory.evaluate(t_s)[0]
        x = self.kin.state(th).x  # 5.34
        x_d = self.kin.state(self._clamp(th_d)).x
        u = self.kp_v_per_m * (x_d - x)
        lim = self.u_max_v
        sat = 1.0 if abs(u) > lim else 0.0
        u = lim if u > lim else (-lim if u < -lim else u)
        y_t = 0.0
        if self.observer is not None:
            y_t = tip_from_estimate(self.observer.update(meas))[0]
        L = self.boom_length_m
        # a governed trajectory (systems.boom.controllers.vdc.reference.GovernedTrajectory) is followed; its request is recorded
        requested = getattr(self.trajectory, "requested_position", None)
        th_req = th_d if requested is None else requested(t_s)
        self._record = {
            "theta": th, "theta_ref": th_req, "theta_gov": th_d, "x": x, "x_ref": x_d, "u": u, "saturated": sat,
            "tip_ref": L * th_req + (0.0 if self.static_tip is None else self.static_tip(th_req)),
            "tip_est": L * th + y_t, "y_t": y_t,
        }  # fmt: skip
        return (u,)


def evaluate_kp_candidates(
    evaluate: Callable[[float], float], candidates: Iterable[float]
) -> dict[float, float]:
    """``{K_p: cost}`` for every candidate (cost ``inf`` where ``evaluate`` raises or returns NaN)."""
    out: dict[float, float] = {}
    for kp in candidates:
        k = float(kp)
        try:
            c = float(evaluate(k))
        except (FloatingPointError, ArithmeticError, ValueError, RuntimeError):
            c = math.inf
        out[k] = c if c == c else math.inf
    return out


def select_kp(evaluate: Callable[[float], float], candidates: Iterable[float]) -> float:
    """Choose K_p: the candidate with the lowest cost among the stable ones.

    Procedure (the thesis gives no K_p): for each candidate gain, run the
    scenario in closed loop and score it — the caller supplies that as
    ``evaluate(kp) -> cost``, e.g. the RMS boom-angle tracking error of a
    simulation of the same path the VDC drives, returning ``inf`` (or NaN,
    or raising ``FloatingPointError`` / ``ArithmeticError`` / ``ValueError`` /
    ``RuntimeError``) when the loop is unstable (diverged, limit cycle, end
    stop hit — whatever the caller deems unstable).  Non-finite costs mark
    unstable candidates; the smallest finite cost wins (ties: the smaller
    gain).

    Returns
    -------
    float
        The selected K_p (V/m).

    Raises
    ------
    ValueError
        If there is no candidate or none is stable.
    """
    costs = evaluate_kp_candidates(evaluate, candidates)
    if not costs:
        raise ValueError("no K_p candidates given")
    stable = [(c, k) for k, c in costs.items() if math.isfinite(c)]
    if not stable:
        raise ValueError(f"no stable K_p among {sorted(costs)}")
    return min(stable)[1]
