"""Closed-loop simulation of the seed-004 assumed-modes model (no MuJoCo).

For checking the design on the paper's own nonlinear model (eq. 9 / 16):

* :func:`simulate_continuous`: E_a = sat(eq. 23(ξ, ξ̇, −G x)) with the true
  state (the paper's "full state feedback is required in this process of
  linearization"), :func:`scipy.integrate.solve_ivp`.
* :func:`simulate_sampled`: a :class:`scenarios.protocols.Controller` fed
  with the sensors' signals built from the model state (pots, tachos,
  strain ε = c_ε q, elbow angle to the tip tangent), zero-order hold,
  fixed-step RK4 sub-steps.
* :func:`settling_time`: the last time a tolerance is violated.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from systems.cart_arm.controllers.design import FLDesign
from systems.cart_arm.measurements import CartArmMeasurements
from systems.cart_arm.controllers.model import CartArmModel

__all__ = ["ModelMeasurements", "SimulationResult", "initial_state", "measure", "settling_time",
           "simulate_continuous", "simulate_sampled"]


#: The model simulation hands the controllers the same record as the MuJoCo sensors.
ModelMeasurements = CartArmMeasurements


@dataclass(frozen=True)
class SimulationResult:
    """Time histories (SI).

    Attributes
    ----------
    t_s : numpy.ndarray
    xi, xi_dot : numpy.ndarray
        (len(t), n) model coordinates and rates.
    voltage_v : numpy.ndarray
        (len(t), motors) applied voltages.
    tip_m : numpy.ndarray
        (len(t), arms) tip deflection w(L) of each arm.
    """

    t_s: np.ndarray
    xi: np.ndarray
    xi_dot: np.ndarray
    voltage_v: np.ndarray
    tip_m: np.ndarray


def initial_state(model: CartArmModel, y_m: float, theta1_rad: float, theta2_rad: float = 0.0) -> np.ndarray:
    """(ξ, ξ̇) at rest at the given rigid coordinates, arms undeformed."""
    x = np.zeros(2 * model.n)
    x[0], x[1] = y_m, theta1_rad
    if model.articulated:
        x[2] = theta2_rad
    return x


def measure(model: CartArmModel, t_s: float, x: np.ndarray, v_applied: tuple[float, ...] = ()) -> ModelMeasurements:
    """Ideal sensor signals of state x = (ξ, ξ̇) (seed 004 eq. 8 / 15)."""
    n = model.n
    xi, xd = x[:n], x[n:]
    th2 = th2d = 0.0
    if model.articulated:
        s1 = model.flex_slice(0)
        slope = model.arms[0].tip_slope_per_m
        th2 = xi[2] - float(slope @ xi[s1])
        th2d = xd[2]  # the forearm motor's tachometer less the arm motor's (systems.cart_arm.sensors)
    e1 = tuple(float(v) for v in model.strain(xi, 0))
    e2 = tuple(float(v) for v in model.strain(xi, 1)) if model.articulated else ()
    return ModelMeasurements(float(t_s), float(xi[0]), float(xi[1]), th2, float(xd[0]), float(xd[1]), th2d,
                             e1, e2, tuple(v_applied))


def _result(model: CartArmModel, t: np.ndarray, xs: np.ndarray, vs: np.ndarray) -> SimulationResult:
    n = model.n
    tips = np.array([[model.tip_deflection(x[:n], i) for i in range(len(model.arms))] for x in xs])
    return SimulationResult(t, xs[:, :n], xs[:, n:], vs, tips)


def simulate_continuous(design: FLDesign, x0: np.ndarray, t_end_s: float, *, saturate: bool = True,
                        feedback_linearization: bool = True, dt_out_s: float = 0.01,
                        shaping_time_s: float = 0.0) -> SimulationResult:
    """Continuous-time closed loop of the nonlinear model with the true state.

    ``shaping_time_s`` > 0 moves the rigid reference from x0 to the origin
    along the minimum-jerk profile of :func:`systems.cart_arm.controllers.fl.minimum_jerk`
    (0: the paper's step regulation).
    """
    from systems.cart_arm.controllers.fl import feedforward, minimum_jerk

    model, fl, g = design.model, design.fl, design.gain
    n, nr = model.n, model.n_rigid
    lim = np.array(model.voltage_limits_v)
    start = np.asarray(x0, dtype=float)[:nr].copy()

    def volts(x: np.ndarray, t: float = 0.0) -> np.ndarray:
        xr = np.zeros(2 * n)
        uff = 0.0
        if shaping_time_s > 0.0:
            s, sd, sdd = minimum_jerk(t, shaping_time_s)
            xr[:nr] = start * (1.0 - s)
            xr[n:n + nr] = -start * sd
            uff = feedforward(fl, xr[:nr], xr[n:n + nr], -start * sdd)
        u = uff - g @ (x - xr)
        e = fl.voltage(x[:n], x[n:], u) if feedback_linearization else u
        return np.clip(e, -lim, lim) if saturate else e

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        return np.concatenate([x[n:], model.accelerations(x[:n], x[n:], volts(x, t))])

    t_eval = np.arange(0.0, t_end_s + 0.5 * dt_out_s, dt_out_s)
    sol = solve_ivp(rhs, (0.0, t_end_s), np.asarray(x0, dtype=float), t_eval=t_eval, rtol=1e-7, atol=1e-9,
                    max_step=0.01)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    xs = sol.y.T
    vs = np.array([volts(x, t) for x, t in zip(xs, sol.t)])
    return _result(model, sol.t, xs, vs)


def simulate_sampled(controller: Any, model: CartArmModel, x0: np.ndarray, t_end_s: float, *,
                     substeps: int = 4, measurement: Callable[..., Any] = measure) -> SimulationResult:
    """A sampled controller on the nonlinear model (ZOH, RK4 sub-steps)."""
    n = model.n
    ts = float(controller.sample_time_s)
    h = ts / substeps
    x = np.asarray(x0, dtype=float).copy()
    v = np.zeros(model.n_inputs)

    def f(xx: np.ndarray) -> np.ndarray:
        return np.concatenate([xx[n:], model.accelerations(xx[:n], xx[n:], v)])

    steps = int(round(t_end_s / ts))
    ts_out, xs, vs = [], [], []
    controller.reset(measurement(model, 0.0, x, tuple(v)))
    for k in range(steps + 1):
        t = k * ts
        v = np.array(controller.step(t, measurement(model, t, x, tuple(v))))
        ts_out.append(t)
        xs.append(x.copy())
        vs.append(v.copy())
        for _ in range(substeps):
            k1 = f(x)
            k2 = f(x + 0.5 * h * k1)
            k3 = f(x + 0.5 * h * k2)
            k4 = f(x + h * k3)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(x)):
            raise FloatingPointError(f"state not finite at t = {t:.4f} s")
    return _result(model, np.array(ts_out), np.array(xs), np.array(vs))


def settling_time(result: SimulationResult, *, cart_m: float = 0.01, angle_rad: float = np.deg2rad(1.0),
                  tip_m: float = 1e-3, reference: tuple[float, ...] = (0.0, 0.0, 0.0)) -> float:
    """Last time the cart (|y − y_ref|), the angles or the tip deflections exceed their tolerance (s).

    Returns 0.0 if never violated and ``inf`` if still violated at the end.
    """
    nr = 3 if result.tip_m.shape[1] == 2 else 2  # articulated: two arms, three rigid coordinates
    bad = np.abs(result.xi[:, 0] - reference[0]) > cart_m
    for j in range(1, nr):
        bad |= np.abs(result.xi[:, j] - reference[j]) > angle_rad
    bad |= np.any(np.abs(result.tip_m) > tip_m, axis=1)
    if not bad.any():
        return 0.0
    last = int(np.nonzero(bad)[0][-1])
    return float("inf") if last == len(bad) - 1 else float(result.t_s[last + 1])
