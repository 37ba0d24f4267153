"""The boom's binding of the valve-controlled cylinder law (thesis Sec. 5.6, eq. 5.129-5.153) to its gains.

The law itself, its departures (effective chamber lengths) and its
univalence guards are in :mod:`vdc.subsystems.valve_cylinder`
(:func:`~vdc.subsystems.valve_cylinder.actuator_step`, one sample over float
vectors).  :class:`ActuatorController` packs those vectors from the boom's
:class:`hydraulics.params.HydraulicsParams`, :class:`VDCGains`,
:class:`SignalConditioning` and :class:`VDCOptions`; the names re-exported
here keep the boom's imports working.
"""

from __future__ import annotations

from hydraulics.friction import friction_regressor, friction_theta
from hydraulics.params import HydraulicsParams
from systems.boom.params.constants import SAMPLE_TIME_S
import numpy as np

from vdc.filters import derivative_unprime
from vdc.subsystems.valve_cylinder import (  # the per-sample law lives in the VDC library
    DP_MIN_PA,
    P_D_INV,
    P_FLOW_A,
    P_FLOW_B,
    P_KFP,
    P_KX,
    P_DT,
    S_Z,
    S_XT,
    P_FRIC,
    P_FRICTION,
    P_GMA,
    P_INV_BETA,
    P_SLOTS,
    P_THETA_F,
    P_TRACK,
    P_VM,
    S_DERIV,
    S_GMA,
    S_SLOTS,
    _GMA_SWITCHES,
    ActuatorOutput,
    FrictionConstants,
    ValveModel,
    actuator_step,
    effective_lengths,
    valve_forward,
    valve_gains,
    valve_inverse,
)
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions

__all__ = [
    "ActuatorController",
    "ActuatorOutput",
    "FrictionConstants",
    "ValveModel",
    "actuator_step",
    "effective_lengths",
    "valve_forward",
    "valve_gains",
    "valve_inverse",
]

class ActuatorController:
    """Sec. 5.6 control of the valve-controlled cylinder (see the module docstring).

    :meth:`step` is :func:`actuator_step` on the vectors :attr:`p`
    (constants) and :attr:`s` (state); the controller
    (:class:`~systems.boom.controllers.vdc.controller.VDCController`) keeps
    them inside its own (:meth:`bind`).

    Parameters
    ----------
    hydraulics : hydraulics.params.HydraulicsParams
        Valve coefficients (Table 6.2), return pressure, areas, stroke, dead
        volumes, bulk modulus, friction parameters (Table 6.3) — the
        controller's model of the actuator.
    gains : VDCGains
        K_Fp, K_x.
    sample_time_s : float
    conditioning : SignalConditioning
        GMA switches (Table 2).
    options : VDCOptions
        ``friction_compensation``.
    """

    __slots__ = ("hp", "gains", "dt", "conditioning", "options", "fp", "p", "s", "regressors")

    def __init__(
        self,
        hydraulics: HydraulicsParams,
        gains: VDCGains,
        *,
        sample_time_s: float = SAMPLE_TIME_S,
        conditioning: SignalConditioning | None = None,
        options: VDCOptions | None = None,
    ) -> None:
        if not isinstance(hydraulics, HydraulicsParams):
            raise ValueError(f"hydraulics must be a HydraulicsParams, got {hydraulics!r}")
        self.hp = hydraulics
        vm = ValveModel.from_params(hydraulics)
        self.gains = gains
        self.dt = float(sample_time_s)
        c = self.conditioning = conditioning or SignalConditioning()
        self.options = options or VDCOptions()
        fp = self.fp = hydraulics.friction
        p = self.p = np.zeros(P_SLOTS)
        p[P_VM:P_INV_BETA] = vm
        # θ_d of eq. 5.152-5.153 (seed 001 eq. 116): 1/β and the flow areas; f_p keeps the known areas.
        p[P_INV_BETA] = 1.0 / vm.beta
        p[P_FLOW_A] = vm.area_a
        p[P_FLOW_B] = vm.area_b
        p[P_KFP] = gains.k_fp
        p[P_KX] = gains.k_x
        p[P_DT] = self.dt
        p[P_FRIC] = self.options.friction_compensation
        p[P_FRICTION:P_THETA_F] = (fp.z_ss_m, fp.phi, fp.delta_per_n, fp.delta1_s_per_m, fp.speed_filter_rate_per_s)
        p[P_THETA_F:P_THETA_F + 7] = friction_theta(fp)  # 5.131
        p[P_D_INV] = 1.0 / (35.0 * self.dt)
        for g, name in enumerate(_GMA_SWITCHES):
            if getattr(c, name):
                a = float(c.gma_alpha)
                if not 0.0 < a <= 1.0:
                    raise ValueError(f"alpha must be in (0, 1], got {a!r}")
                p[P_GMA + 3 * g:P_GMA + 3 * g + 3] = (1.0, a, 1.0 - a)
        self.s = np.zeros(S_SLOTS)
        #: With ``track_regressors`` every step leaves ``regressors = (Y_f, Y_d, Y_v(u), f_pr - f_p, saturated)``
        #: for the adaptation (:mod:`systems.boom.controllers.vdc.adaptive`).
        self.regressors = None
        self.reset()

    @property
    def vm(self) -> ValveModel:
        """The valve model in use (its coefficients as adapted)."""
        return ValveModel(*(float(v) for v in self.p[P_VM:P_INV_BETA]))

    @property
    def theta_f(self) -> tuple[float, ...]:
        """θ_f of eq. 5.131 in use (7)."""
        return tuple(self.p[P_THETA_F:P_THETA_F + 7].tolist())

    @property
    def flow_area_a(self) -> float:
        return float(self.p[P_FLOW_A])

    @property
    def flow_area_b(self) -> float:
        return float(self.p[P_FLOW_B])

    @property
    def track_regressors(self) -> bool:
        """Whether :meth:`step` forms the adaptation's regressors (:attr:`regressors`)."""
        return bool(self.p[P_TRACK] != 0.0)

    @track_regressors.setter
    def track_regressors(self, on: bool) -> None:
        self.p[P_TRACK] = 1.0 if on else 0.0

    def bind(self, p: np.ndarray, s: np.ndarray) -> None:
        """Keep the constants and the state in ``p``, ``s`` (views into a controller's vectors)."""
        p[:] = self.p
        s[:] = self.s
        self.p, self.s = p, s

    def reset(self) -> None:
        """Unprime every filter; friction state z = 0, x̃ = 0."""
        self.s[:] = 0.0
        derivative_unprime(self.s, S_DERIV)

    def set_parameters(self, theta_f, inv_beta: float, area_a: float, area_b: float, valve) -> None:
        """Adapted θ_f (7), 1/β (1/Pa), flow areas (m²) and valve coefficients (c_p1, c_n1, c_p2, c_n2)."""
        p = self.p
        p[P_THETA_F:P_THETA_F + 7] = tuple(theta_f)
        p[P_INV_BETA] = inv_beta
        p[P_FLOW_A] = area_a
        p[P_FLOW_B] = area_b
        p[P_VM:P_VM + 4] = tuple(valve)

    def friction(self, f_d: float, xdot: float) -> float:
        """``f_f = Y_f θ_f`` (eq. 5.129-5.130) at the current friction state, F_d = f_d."""
        y = friction_regressor(float(self.s[S_Z]), xdot, float(self.s[S_XT]), f_d, self.fp)
        t = self.theta_f
        return y[0] * t[0] + y[1] * t[1] + y[2] * t[2] + y[3] * t[3] + y[4] * t[4] + y[5] * t[5] + y[6] * t[6]

    def step(
        self,
        f_cr: float,
        xdot_r: float,
        xdot: float,
        x: float,
        p_a: float,
        p_b: float,
        p_s: float,
    ) -> ActuatorOutput:
        """One sample of eq. 5.129-5.153 and 5.148 (:func:`actuator_step`).

        Parameters
        ----------
        f_cr : float
            Required cylinder force (eq. 5.115), N.
        xdot_r : float
            Required piston velocity (eq. 5.150), m/s, before its GMA.
        xdot : float
            Piston velocity estimate ``(∂x/∂q) θ̇`` (eq. 5.37), before its GMA.
        x : float
            Piston position (eq. 5.34), m.
        p_a, p_b, p_s : float
            Raw transducer pressures (Pa gauge).
        """
        out, regs = actuator_step(self.p, self.s, f_cr, xdot_r, xdot, x, p_a, p_b, p_s)
        self.regressors = regs if self.track_regressors else None
        return out
