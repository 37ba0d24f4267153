"""The pendulum's MuJoCo model (an MJCF string filled from the parameters).

A rod hangs from the hinge ``pendulum_hinge`` (axis −y, so the tip is at
x = L sin θ, z = z_pivot − L cos θ; θ = 0 hanging down).  Its inertia is
given explicitly (:attr:`RodParams.pivot_inertia_kg_m2` about the hinge);
the geoms are for the picture only (no contacts).  The motor's rotor,
reflected through the gear, is joint armature; the actuator ``motor`` is a
plain torque input that the plant sets every step from the DC motor law.
The sensors ``encoder`` and ``tachometer`` are exact here; quantisation and
noise are added by :mod:`systems.pendulum.sensors`.
"""

from __future__ import annotations

import mujoco

from motors import DCMotor
from systems.pendulum.params import GRAVITY_M_S2, TIMESTEP_S, PendulumParams

#: Height of the hinge above the ground (m).
PIVOT_HEIGHT_M = 0.5


def build_model(params: PendulumParams, *, timestep_s: float = TIMESTEP_S) -> mujoco.MjModel:
    """The compiled model of ``params`` with physics step ``timestep_s`` (s)."""
    rod = params.rod
    m, L, r = rod.mass_kg, rod.length_m, rod.radius_m
    i_com = rod.pivot_inertia_kg_m2 - m * (L / 2) ** 2  # across the rod, about its centre of mass
    armature = DCMotor(params.motor).reflected_inertia
    xml = f"""
<mujoco model="pendulum">
  <option timestep="{timestep_s!r}" gravity="0 0 {-GRAVITY_M_S2!r}"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <light pos="0 -1 1.5" dir="0 1 -1"/>
    <geom name="ground" type="plane" size="1 1 0.01" rgba="0.8 0.8 0.8 1"/>
    <geom name="motor_housing" type="cylinder" pos="0 0.03 {PIVOT_HEIGHT_M}" euler="90 0 0" size="0.02 0.02"/>
    <body name="pendulum" pos="0 0 {PIVOT_HEIGHT_M}">
      <joint name="pendulum_hinge" type="hinge" axis="0 -1 0" armature="{armature!r}"/>
      <inertial pos="0 0 {-L / 2!r}" mass="{m!r}" diaginertia="{i_com!r} {i_com!r} {m * r**2 / 2!r}"/>
      <geom name="rod" type="cylinder" fromto="0 0 0 0 0 {-L!r}" size="{r!r}" rgba="0.7 0.7 0.75 1"/>
      <site name="tip" pos="0 0 {-L!r}" size="0.01"/>
    </body>
  </worldbody>
  <actuator><motor name="motor" joint="pendulum_hinge"/></actuator>
  <sensor>
    <jointpos name="encoder" joint="pendulum_hinge"/>
    <jointvel name="tachometer" joint="pendulum_hinge"/>
  </sensor>
</mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)
