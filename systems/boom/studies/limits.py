"""The boom's real sine limits, found on the plant open loop (issue 26).

``python -m systems.boom.studies.limits [--frequencies 0.5 1 2 3 5 10] [--json PATH]``

For each frequency f this drives the simulated plant (the MuJoCo closed chain
and the cylinder's hydraulics, :class:`systems.boom.plant.BoomPlant`, no
controller) from the static hold at measurement 2's operating point (θ0 = 50°)
with a periodic valve input

    u(t) = U0 + U_p·1[t_p0, t_p1](t) + e(t) Σ_h (a_h cos hωt + b_h sin hωt),  h = 1..H,

e(t) a raised-cosine ramp, and solves (quasi-Newton on the plant itself, the
Jacobian by finite differences once per frequency, Broyden updates after) for
the coefficients that make the boom angle over the last periods a pure sine
θ0 + A sin(ωt + φ): no drift, the mean at θ0 (U_p, a short pre-offset, places
it), harmonics 2..H zero.  An amplitude is *admissible* when that input stays
within the ±10 V command, the chambers draw no cavitation refill and spill
nothing through the relief valve over the evaluated periods (the actuator's
own volume counters, :class:`hydraulics.HydraulicActuator`).  The limit is
the largest admissible amplitude, by bisection; the limiting mechanism is
the constraint the smallest inadmissible amplitude of the bracket violates.

This is independent of :mod:`systems.boom.studies.feasibility` (a steady
harmonic model of the same machine from the parameter objects): here the
plant's own equations run, and the model only supplies the first bracket.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from types import SimpleNamespace

import mujoco
import numpy as np

import hydraulics
from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.studies.limit_results import PeriodicSolution, SineLimit, limits_table

__all__ = ["LimitFinder", "PeriodicSolution", "SineLimit", "FREQUENCIES_HZ", "OPERATING_ANGLE_DEG", "main"]

#: The frequencies of the issue's table (Hz).
FREQUENCIES_HZ = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0)
#: Measurement 2's operating point (deg): the boom angle the sines are centred on.
OPERATING_ANGLE_DEG = 50.0
#: Highest harmonic frequency the input shapes (Hz): above the oil column's ~8 Hz the angle barely
#: answers and the harmonics there are tiny.
_MAX_HARMONIC_HZ = 35.0
#: Piston speed per volt of valve command at the boom's load (m/s/V; the valve-step scenario: 39 mm/s at
#: 0.5 V), for the first guess and the trim's gain only.
_SPEED_PER_VOLT_M_S = 0.078
#: Crossover of the mean-angle trim before the window (rad/s): far below every frequency studied.
_TRIM_RAD_S = 1.0
#: Integral corner of the trim over its crossover (-): a PI that leaves no mean offset.
_TRIM_INTEGRAL_RATIO = 0.25
#: Shortest ramp of the input's harmonic part (s): its spectrum (width ~1/ramp) then stays off the
#: first bending mode (1.15 Hz) for a 1 Hz sine, which rings down slowly open loop.
_RAMP_S = 6.0
#: Time between the ramp's end and the window (s): the open-loop first mode's transient (decay time
#: ~3.6 s measured at 1 Hz) and the trim settle; 10 s leaves < 0.2 % of the amplitude (measured
#: against 30 s by tests/systems/boom/test_limits.py).
_SETTLE_S = 10.0

#: Relative accuracy of the periodic solution (of A): the fundamental's amplitude and harmonics 2..H.
_SOLVE_RTOL = 2e-3
#: Largest offset of the window's mean from θ0 (rad): 0.1°, the PI trim's residual at the window
#: (≤ 0.07° measured); the limits move < 0.5 % per 0.1° of operating angle.
_MEAN_TOL_RAD = math.radians(0.1)


@dataclass
class LimitFinder:
    """Open-loop periodic inputs and their admissibility on the boom plant (see the module docstring).

    Parameters
    ----------
    theta0_deg : float
        Operating angle (deg).
    command_limit_v : float
        Valve command limit (V); default the valve's.
    tip_mass_kg : float or None
        Plant tip load (kg); ``None``: the thesis' 60 kg.
    """

    theta0_deg: float = OPERATING_ANGLE_DEG
    command_limit_v: float | None = None
    tip_mass_kg: float | None = None
    _built: object = field(init=False, repr=False, default=None)

    def __post_init__(self) -> None:
        from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics
        from systems.boom.options import BoomPlantOptions
        from systems.boom.params import ClosedChainGeometry
        from systems.boom.scenarios import _hydraulics, _plant, held_state

        th = float(self.theta0_deg)
        if not math.isfinite(th):
            raise ValueError(f"theta0_deg must be finite, got {self.theta0_deg!r}")
        cfg = SimpleNamespace(plant=BoomPlantOptions(tip_mass_kg=self.tip_mass_kg))
        self._built = _plant(cfg)
        self.hydraulics_params = _hydraulics(self._built, cfg.plant)
        kin = ClosedChainKinematics(ClosedChainGeometry(), self.hydraulics_params.cylinder)
        if not kin.theta_min < math.radians(th) < kin.theta_max:
            raise ValueError(f"theta0_deg must be inside the stroke ({math.degrees(kin.theta_min):.2f}, "
                             f"{math.degrees(kin.theta_max):.2f}) deg, got {self.theta0_deg!r}")
        self.theta0_rad = math.radians(th)
        x0 = kin.state(self.theta0_rad).x
        data, self._p_a0, self._p_b0 = held_state(self._built, self.hydraulics_params, x0)
        self._qpos0 = data.qpos.copy()
        if self.command_limit_v is None:
            self.command_limit_v = float(self.hydraulics_params.valve.command_limit_v)
        self._substeps = int(round(SAMPLE_TIME_S / float(self._built.model.opt.timestep)))
        self.runs = 0
        self._lever = lever = abs(kin.state(self.theta0_rad).dx_dq)  # ∂x/∂θ at θ0 (m/rad)
        self._trim_gain = _TRIM_RAD_S * lever / _SPEED_PER_VOLT_M_S

    # -- one run -----------------------------------------------------------------

    @staticmethod
    def harmonics(frequency_hz: float) -> int:
        """Harmonics H the input shapes at ``frequency_hz`` (1 ≤ H ≤ 5, H f ≤ 35 Hz)."""
        return max(1, min(5, int(_MAX_HARMONIC_HZ // frequency_hz)))

    @staticmethod
    def schedule(frequency_hz: float) -> tuple[float, float, float]:
        """(ramp start, window start, run end) (s): the ramp ≥ 3 periods and ≥ :data:`_RAMP_S`,
        :data:`_SETTLE_S` to settle, the evaluated window a whole number of periods ≥ 3 periods and ≥ 2 s."""
        period = 1.0 / frequency_hz
        ramp = max(3.0 * period, _RAMP_S)
        window = period * math.ceil(max(3.0 * period, 2.0) / period - 1e-9)
        t_win = 0.5 + ramp + _SETTLE_S
        return 0.5, t_win, t_win + window

    def command(self, z: np.ndarray, frequency_hz: float, t: np.ndarray) -> np.ndarray:
        """The open-loop part of the valve input (V) of coefficients ``z`` at times ``t`` (s), the trim left out."""
        t0, _, _ = self.schedule(frequency_hz)
        ramp = max(3.0 / frequency_hz, _RAMP_S)
        w = 2.0 * math.pi * frequency_hz
        env = np.clip((t - t0) / ramp, 0.0, 1.0)
        env = 0.5 - 0.5 * np.cos(math.pi * env)
        tau = t - t0
        u = np.full_like(t, z[0])
        for h in range((len(z) - 1) // 2):
            u = u + env * (z[1 + 2 * h] * np.cos((h + 1) * w * tau) + z[2 + 2 * h] * np.sin((h + 1) * w * tau))
        return u

    def simulate(self, z: np.ndarray, frequency_hz: float) -> dict:
        """Run the plant under the input ``z``; the window's series (``t``, ``theta``, ``u``, ``p_a``, ``p_b``, ...).

        Before the window a slow trim (proportional on the true angle's one-period mean, crossover
        :data:`_TRIM_RAD_S`) holds the mean near θ0 against the slow drift a periodic input
        leaves on the integrating cylinder; at the window's start it is frozen, so over the window
        the input is exactly the periodic u(t) + constant: open loop.
        """
        from systems.boom.model import BOOM_PIVOT
        from systems.boom.plant import BoomPlant

        built = self._built
        data = mujoco.MjData(built.model)
        data.qpos[:] = self._qpos0
        mujoco.mj_forward(built.model, data)
        act = hydraulics.HydraulicActuator(self.hydraulics_params, p_a_pa=self._p_a0, p_b_pa=self._p_b0)
        plant = BoomPlant(built, act, data)
        plant.start()
        _, t_win, t_end = self.schedule(frequency_hz)
        n = int(round(t_end / SAMPLE_TIME_S))
        k_win = int(round(t_win / SAMPLE_TIME_S))
        t = np.arange(n) * SAMPLE_TIME_S
        u_ol = self.command(np.asarray(z, dtype=float), frequency_hz, t)
        per = max(1, int(round(1.0 / frequency_hz / SAMPLE_TIME_S)))
        theta_adr = int(built.model.jnt_qposadr[built.model.joint(BOOM_PIVOT).id])
        hist = np.full(per, self.theta0_rad)
        acc = self.theta0_rad * per
        kp = self._trim_gain_at(frequency_hz)
        ki = _TRIM_INTEGRAL_RATIO * kp * kp / self._trim_gain * _TRIM_RAD_S  # ω_i = ratio × ω_c (1/s)
        integral = 0.0
        trim = 0.0
        rows = np.empty((n - k_win, 8))
        vol0 = (0.0, 0.0)
        for k in range(n):
            if k < k_win:
                e = self.theta0_rad - acc / per
                integral += e * SAMPLE_TIME_S
                trim = kp * e + ki * integral
            elif k == k_win:
                vol0 = (act.volume_limit_a_m3, act.volume_limit_b_m3)
            u = float(u_ol[k] + trim)
            plant.advance((u,), self._substeps)
            th = float(data.qpos[theta_adr])
            j = k % per
            acc += th - hist[j]
            hist[j] = th
            if k >= k_win:
                tr = plant.truth()
                rows[k - k_win] = (tr[0], tr[7], tr[8], tr[13], tr[11], u, tr[4], tr[15])
        self.runs += 1
        if not np.all(np.isfinite(rows)):
            raise FloatingPointError(f"the plant diverged at f={frequency_hz} Hz, z={list(z)}")
        dv = (act.volume_limit_a_m3 - vol0[0], act.volume_limit_b_m3 - vol0[1])
        return {"t": t[k_win:] + SAMPLE_TIME_S, "theta": rows[:, 0], "p_a": rows[:, 1], "p_b": rows[:, 2],
                "f_c": rows[:, 3], "w": rows[:, 4], "u": rows[:, 5], "x": rows[:, 6], "endstop": rows[:, 7], "dvol_a": dv[0], "dvol_b": dv[1],
                "trim_v": trim}

    def _fit(self, s: dict, frequency_hz: float, harmonics: int) -> np.ndarray:
        """Least-squares [mean, drift over the window, (cos, sin) of harmonics 1..H] of θ − θ0 over the window."""
        t = s["t"]
        tm = 0.5 * (t[0] + t[-1])
        span = t[-1] - t[0]
        w = 2.0 * math.pi * frequency_hz
        t0 = self.schedule(frequency_hz)[0]
        cols = [np.ones_like(t), (t - tm) / span]
        for h in range(1, harmonics + 1):
            cols += [np.cos(h * w * (t - t0)), np.sin(h * w * (t - t0))]
        coef, *_ = np.linalg.lstsq(np.column_stack(cols), s["theta"] - self.theta0_rad, rcond=None)
        return coef

    # -- the solve ---------------------------------------------------------------

    def initial_guess(self, amplitude_rad: float, frequency_hz: float) -> np.ndarray:
        """A first input: the rigid integrator (ẋ = k u, k = :data:`_SPEED_PER_VOLT_M_S`)."""
        z = np.zeros(1 + 2 * self.harmonics(frequency_hz))
        z[1] = amplitude_rad * 2.0 * math.pi * frequency_hz * self._lever / _SPEED_PER_VOLT_M_S
        return z

    def _jacobian(self, z: np.ndarray, frequency_hz: float, c0: np.ndarray) -> np.ndarray:
        """∂(θ's harmonics 1..H)/∂(the input's harmonics) at ``z`` (rad/V), by forward differences."""
        h = self.harmonics(frequency_hz)
        d = max(0.05, 0.02 * abs(z[1]) + 0.02)
        cols = []
        for i in range(1, 1 + 2 * h):
            zi = z.copy()
            zi[i] += d
            si = self.simulate(zi, frequency_hz)
            cols.append((self._fit(si, frequency_hz, h)[2:] - c0[2:]) / d)
        return np.column_stack(cols)

    def _trim_gain_at(self, frequency_hz: float) -> float:
        # the one-period mean lags by half a period: the crossover stays a quarter of ω below it
        return self._trim_gain * min(1.0, 0.25 * 2.0 * math.pi * frequency_hz / _TRIM_RAD_S)

    def solve(self, amplitude_rad: float, frequency_hz: float, z0: np.ndarray | None = None,
              jacobian: np.ndarray | None = None, *, max_iterations: int = 14) -> tuple[PeriodicSolution, np.ndarray, np.ndarray]:
        """The input whose response is the pure sine of ``amplitude_rad``; (solution, input, Jacobian).

        The harmonics: quasi-Newton on θ's fitted harmonics (:meth:`_fit`), the target
        (A cos φ, A sin φ, 0, ...) with φ the present fundamental phase (the phase is free); the
        Jacobian by forward differences when none is given, Broyden-updated after every step and
        differenced again when two steps in a row do not improve.  The mean: under the trim the
        window's mean is the PI trim's (U0 stays as given).
        """
        a = float(amplitude_rad)
        f = float(frequency_hz)
        if not (math.isfinite(a) and a > 0.0):
            raise ValueError(f"amplitude_rad must be > 0, got {amplitude_rad!r}")
        if not (math.isfinite(f) and 0.05 <= f <= 50.0):
            raise ValueError(f"frequency_hz must be in [0.05, 50] Hz, got {frequency_hz!r}")
        h = self.harmonics(f)
        runs0 = self.runs
        if z0 is None:
            # the linear response about the hold, probed at a tenth of the amplitude, gives the first input
            zp = self.initial_guess(0.1 * a, f)
            cp = self._fit(self.simulate(zp, f), f, h)
            J = self._jacobian(zp, f, cp) if jacobian is None else jacobian.copy()
            t = np.zeros(2 * h)
            t[1] = a
            z = np.zeros(1 + 2 * h)
            z[1:] = np.linalg.lstsq(J, t, rcond=None)[0]
        else:
            z = np.array(z0, dtype=float)
            J = None if jacobian is None else jacobian.copy()
        s = self.simulate(z, f)
        c = self._fit(s, f, h)
        if J is None:
            J = self._jacobian(z, f, c)
        converged = False
        best = (math.inf, z, s, c)
        stalls = 0
        for _ in range(max_iterations):
            err = self._error(c, a)
            size = float(np.max(np.abs(err[1:])))
            if size <= _SOLVE_RTOL * a and abs(err[0]) <= _MEAN_TOL_RAD:
                converged = True
                break
            if size < best[0]:
                best, stalls = (size, z, s, c), 0
            else:
                stalls += 1
                z, s, c = best[1], best[2], best[3]
                err = self._error(c, a)
                if stalls >= 2:
                    J = self._jacobian(z, f, c)
                    stalls = 0
            dz = -np.linalg.lstsq(J, err[1:], rcond=None)[0]
            # a trust region: at most 30 % of the input's harmonic norm per step
            cap = 0.3 * max(1.0, float(np.linalg.norm(z[1:])))
            norm = float(np.linalg.norm(dz))
            if norm > cap:
                dz *= cap / norm
            z_new = z.copy()
            z_new[1:] += dz
            s_new = self.simulate(z_new, f)
            c_new = self._fit(s_new, f, h)
            J = J + np.outer(c_new[2:] - c[2:] - J @ dz, dz) / float(dz @ dz)
            z, s, c = z_new, s_new, c_new
        if not converged and best[0] < float(np.max(np.abs(self._error(c, a)[1:]))):
            z, s, c = best[1], best[2], best[3]
        sol = self._solution(a, f, z, s, converged, self.runs - runs0)
        return sol, z, J

    @staticmethod
    def _error(c: np.ndarray, a: float) -> np.ndarray:
        """The targets' errors (rad): the mean, then θ's harmonics 1..H against (A cos φ, A sin φ, 0, ...),
        φ θ's own fundamental phase; the window's drift is left to the trim (reported)."""
        target = np.zeros_like(c)
        a1 = math.hypot(c[2], c[3])
        cphi, sphi = (c[2] / a1, c[3] / a1) if a1 > 0 else (0.0, 1.0)
        target[2], target[3] = a * cphi, a * sphi
        return np.delete(c - target, 1)

    def _solution(self, a: float, f: float, z: np.ndarray, s: dict, converged: bool, runs: int) -> PeriodicSolution:
        c = self._fit(s, f, 10)
        fund = math.hypot(c[2], c[3])
        harm = math.sqrt(sum(c[2 * k] ** 2 + c[2 * k + 1] ** 2 for k in range(2, 11)))
        hyd = self.hydraulics_params
        limit = float(self.command_limit_v)
        max_u = float(np.max(np.abs(s["u"])))
        refill_a, refill_b = max(s["dvol_a"], 0.0), max(s["dvol_b"], 0.0)
        spill_a, spill_b = max(-s["dvol_a"], 0.0), max(-s["dvol_b"], 0.0)
        viol = []
        if max_u > limit:
            viol.append("valve command")
        if refill_a > 0.0:
            viol.append("cavitation refill A")
        if refill_b > 0.0:
            viol.append("cavitation refill B")
        if spill_a > 0.0:
            viol.append("relief spill A")
        if spill_b > 0.0:
            viol.append("relief spill B")
        if np.any(s["endstop"] != 0.0):
            viol.append("stroke end")
        # the volume counters book both directions of the limits; the pressure extremes say which one bound
        p_lo, p_hi = hyd.fluid.cavitation_pressure_pa, hyd.supply.relief_pressure_pa
        if min(s["p_a"].min(), s["p_b"].min()) <= p_lo and not any(v.startswith("cavitation") for v in viol):
            viol.append("cavitation floor")
        if max(s["p_a"].max(), s["p_b"].max()) >= p_hi and not any(v.startswith("relief") for v in viol):
            viol.append("relief pressure")
        w = s["w"]
        return PeriodicSolution(
            amplitude_rad=a, frequency_hz=f, coefficients=tuple(float(v) for v in z), converged=converged,
            iterations=runs, fundamental_rad=fund, distortion=harm / fund if fund > 0 else float("nan"),
            mean_offset_rad=float(c[0]), drift_rad=float(c[1]), max_command_v=max_u,
            min_p_a_pa=float(s["p_a"].min()), min_p_b_pa=float(s["p_b"].min()),
            max_p_a_pa=float(s["p_a"].max()), max_p_b_pa=float(s["p_b"].max()),
            refill_a_m3=refill_a, refill_b_m3=refill_b, spill_a_m3=spill_a, spill_b_m3=spill_b,
            force_min_n=float(s["f_c"].min()), force_max_n=float(s["f_c"].max()),
            tip_deflection_amplitude_m=0.5 * float(w.max() - w.min()), violations=tuple(viol))

    # -- the limit -----------------------------------------------------------------

    def limit(self, frequency_hz: float, *, guess_rad: float | None = None, rtol: float = 0.005) -> SineLimit:
        """Bisection on the amplitude for the largest admissible pure sine at ``frequency_hz``.

        ``guess_rad`` (default: the feasibility model's) opens the bracket [0.8, 1.25] × guess, widened
        until it holds the limit; the bracket is halved until its width is ``rtol`` of its lower end.
        """
        f = float(frequency_hz)
        runs0 = self.runs
        if guess_rad is None:
            guess_rad = model_limit_rad(f, self.theta0_rad)
        cache: dict = {}

        def admissible(a: float, z0=None, J=None):
            sol, z, J = self.solve(a, f, z0, J)
            cache[a] = (sol, z, J)
            return sol

        def nearest(a: float):
            if not cache:
                return None, None
            b = min(cache, key=lambda k: abs(k - a))
            sol, z, J = cache[b]
            z = z.copy()
            z[1:] *= a / b
            return z, J

        lo, hi = 0.8 * guess_rad, 1.25 * guess_rad
        s_lo = admissible(lo)
        while not s_lo.admissible:
            if not s_lo.converged and not s_lo.violations:
                raise RuntimeError(f"no pure sine of {math.degrees(lo):.3f} deg at {f} Hz converged")
            hi, lo = lo, 0.7 * lo
            s_lo = admissible(lo, *nearest(lo))
        s_hi = admissible(hi, *nearest(hi))
        while s_hi.admissible:
            lo, s_lo = hi, s_hi
            hi = 1.3 * hi
            s_hi = admissible(hi, *nearest(hi))
        while hi - lo > rtol * lo:
            mid = 0.5 * (lo + hi)
            s_mid = admissible(mid, *nearest(mid))
            if s_mid.admissible:
                lo, s_lo = mid, s_mid
            else:
                hi, s_hi = mid, s_mid
        mech = ", ".join(s_hi.violations) if s_hi.violations else "no pure sine converged"
        return SineLimit(frequency_hz=f, amplitude_rad=lo, upper_rad=hi, mechanism=mech, at_limit=s_lo,
                         runs=self.runs - runs0)


def model_limit_rad(frequency_hz: float, theta0_rad: float) -> float:
    """The FE feasibility model's limit (rad; the governor's model before issue 26), the bisection's first bracket."""
    from hydraulics.params import HydraulicsParams
    from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
    from systems.boom.studies.feasibility import SineFeasibility

    feas = SineFeasibility.from_params(HydraulicsParams(), ClosedChainGeometry(), BoomParams(), ClosedChainBodies(),
                                       mode1_damping_ratio=0.02, margin=1.0)
    return feas.max_amplitude_rad(theta0_rad, frequency_hz)


def tip_response(finder: LimitFinder, amplitude_rad: float, frequency_hz: float) -> complex:
    """The plant's tip deflection per unit boom angle (m/rad, complex; the convention of
    :meth:`SineFeasibility.tip_response`) under the pure sine of ``amplitude_rad``."""
    sol, z, _ = finder.solve(amplitude_rad, frequency_hz)
    if not sol.converged:
        raise RuntimeError(f"no pure sine of {math.degrees(amplitude_rad):.3f} deg at {frequency_hz} Hz converged")
    s = finder.simulate(z, frequency_hz)
    t = s["t"]
    w = 2.0 * math.pi * frequency_hz
    tau = t - finder.schedule(frequency_hz)[0]
    m = np.column_stack([np.ones_like(t), t - t.mean(), np.cos(w * tau), np.sin(w * tau)])
    th = np.linalg.lstsq(m, s["theta"], rcond=None)[0]
    wt = np.linalg.lstsq(m, s["w"], rcond=None)[0]
    return complex(wt[2] - 1j * wt[3]) / complex(th[2] - 1j * th[3])


def plant_mode1_frequency_hz(finder: LimitFinder | None = None, *, amplitude_deg: float = 0.3,
                             frequency_hz: float = 1.0) -> float:
    """The first clamped mode (Hz) that puts the feasibility model's tip response on the plant's.

    The plant is driven open loop with a pure sine of ``amplitude_deg`` at ``frequency_hz`` (small:
    linear; near the mode: sensitive); the model's :meth:`SineFeasibility.tip_response` with the
    plant's structural damping is matched in its real part by ``scipy.optimize.brentq`` on the
    mode's frequency.
    """
    from scipy.optimize import brentq

    from hydraulics.params import HydraulicsParams
    from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
    from systems.boom.studies.feasibility import SineFeasibility

    finder = LimitFinder() if finder is None else finder
    measured = tip_response(finder, math.radians(amplitude_deg), frequency_hz).real
    boom = BoomParams()

    def mismatch(f1: float) -> float:
        feas = SineFeasibility.from_params(HydraulicsParams(), ClosedChainGeometry(), boom, ClosedChainBodies(),
                                           mode1_damping_ratio=boom.damping_ratios[0], mode1_frequency_hz=f1)
        return feas.tip_response(finder.theta0_rad, frequency_hz).real - measured

    return float(brentq(mismatch, 1.05 * frequency_hz, 1.5 * frequency_hz, xtol=1e-5))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m systems.boom.studies.limits", description=__doc__.splitlines()[0])
    ap.add_argument("--frequencies", type=float, nargs="+", default=list(FREQUENCIES_HZ), help="Hz")
    ap.add_argument("--theta0-deg", type=float, default=OPERATING_ANGLE_DEG)
    ap.add_argument("--json", default=None, help="write the limits as JSON to this path")
    ap.add_argument("--identify", action="store_true",
                    help="only identify the plant's first clamped mode (Hz) from its tip response at 1 Hz")
    args = ap.parse_args(argv)
    finder = LimitFinder(theta0_deg=args.theta0_deg)
    if args.identify:
        print(f"plant first clamped mode: {plant_mode1_frequency_hz(finder):.4f} Hz")
        return 0
    limits = [finder.limit(f) for f in args.frequencies]
    print(limits_table(limits))
    print(f"plant runs: {finder.runs}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump([s.as_dict() for s in limits], fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
