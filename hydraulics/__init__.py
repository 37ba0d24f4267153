"""Valve-controlled hydraulic cylinder: valve, chambers, friction, supply, transducers.

Plain Python/numpy (no mujoco): state in, state out.  Thesis Sec. 5.6
(friction eq. 5.119-5.131, fluid dynamics eq. 5.132-5.148) with Table 6.2
and 6.3; the coupling to the MuJoCo plant lives in :mod:`scenarios.loop`
(contract: :meth:`HydraulicActuator.step`).

Modules: :mod:`~hydraulics.params` (frozen parameter dataclasses),
:mod:`~hydraulics.valve` (orifice flows, spool), :mod:`~hydraulics.chamber`
(pressure dynamics and their exact sub-step solution),
:mod:`~hydraulics.friction` (friction model and regressor),
:mod:`~hydraulics.actuator` (the per-step plant update),
:mod:`~hydraulics.compiled` (the same functions compiled with numba),
:mod:`~hydraulics.transducers`, :mod:`~hydraulics.describe`,
:mod:`~hydraulics.reference` (continuous-time reference for solve_ivp) and
:mod:`~hydraulics.bench` (``python -m hydraulics.bench``).

One source per equation: each per-sample equation of the plant's step is
written once, as a plain function of floats and float arrays in the module
its physics belongs to; the step (:func:`hydraulics.actuator.actuator_update`)
runs those functions interpreted, or compiled by numba where it is
installed (:func:`hydraulics.compiled.jit`), with the same floats bit for
bit.  The functions taking the parameter dataclasses are their Python
wrappers.
"""

from hydraulics.actuator import (
    STATE_FIELDS,
    HydraulicActuator,
    chamber_volumes_m3,
    make_step_function,
)
from hydraulics.chamber import (
    advance_chamber_pressure,
    advance_chamber_pressure_flow_limited,
    effective_bulk_modulus,
)
from hydraulics.describe import describe
from hydraulics.friction import (
    advance_friction_state,
    advance_presliding_deflection,
    friction_force,
    friction_regressor,
    friction_theta,
    plant_friction_force,
    sliding_friction,
)
from hydraulics.params import (
    ATMOSPHERIC_PRESSURE_PA,
    CylinderParams,
    FluidParams,
    FrictionParams,
    HydraulicsParams,
    SupplyParams,
    TransducerParams,
    ValveParams,
)
from hydraulics.transducers import PressureTransducer, PressureTransducers
from hydraulics.valve import orifice_flows, pressure_drop_function, spool_transition

__all__ = [
    "ATMOSPHERIC_PRESSURE_PA",
    "CylinderParams",
    "FluidParams",
    "FrictionParams",
    "HydraulicActuator",
    "HydraulicsParams",
    "PressureTransducer",
    "PressureTransducers",
    "STATE_FIELDS",
    "SupplyParams",
    "TransducerParams",
    "ValveParams",
    "advance_chamber_pressure",
    "advance_chamber_pressure_flow_limited",
    "advance_friction_state",
    "advance_presliding_deflection",
    "chamber_volumes_m3",
    "describe",
    "effective_bulk_modulus",
    "friction_force",
    "friction_regressor",
    "friction_theta",
    "make_step_function",
    "orifice_flows",
    "plant_friction_force",
    "pressure_drop_function",
    "sliding_friction",
    "spool_transition",
]
