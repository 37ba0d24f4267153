"""Finite-element model of the rotating flexible boom (Mäkinen 2016, Ch. 4).

The physics reference of the project and the model inside the state observer
(thesis Appendix B).  Euler-Bernoulli beam, Hermite cubic elements, rigid
rotation θ coupled to the clamped flexible span; SI units throughout.  Pure
numpy/scipy: this package never imports mujoco.

Typical use::

    >>> import fem
    >>> from systems.boom import params
    >>> beam = fem.BeamFE.from_boom(params.BoomParams(), params.ClosedChainGeometry())
    >>> model = fem.assemble(beam, 20)
    >>> modes = fem.modal_analysis(model, n_modes=5)
    >>> static = fem.static_deflection(model, theta_rad=0.4)

DOF vector: ``[θ, v1, φ1, ..., vN, φN]`` (eq. 4.14); node 0 (the clamp) is
removed.  The flexible partition ``q = [v1, ..., φN]`` is what
:attr:`FEModel.m_qq`, :attr:`FEModel.k_qq` and the simulations use.
"""

from fem import analytic
from fem.assembly import FEModel, assemble
from fem.beam import BeamFE
from fem.damping import modal_damping_ratios, rayleigh_coefficients, rayleigh_damping
from fem.elements import (
    element_gravity_load,
    element_mass_matrix,
    element_stiffness_matrix,
    tip_mass_matrix,
)
from fem.loads import DEFAULT_GRAVITY_M_S2, gravity_load, gravity_potential_j, tip_force_load
from fem.modal import Modes, modal_analysis
from fem.simulate import BeamResponse, mechanical_energy_j, simulate_clamped, simulate_rotating
from fem.state_space import INPUT_NAMES, OUTPUT_KINDS, output_matrix, state_space
from fem.static import StaticDeflection, static_deflection

__all__ = [
    "DEFAULT_GRAVITY_M_S2",
    "INPUT_NAMES",
    "OUTPUT_KINDS",
    "BeamFE",
    "BeamResponse",
    "FEModel",
    "Modes",
    "StaticDeflection",
    "analytic",
    "assemble",
    "element_gravity_load",
    "element_mass_matrix",
    "element_stiffness_matrix",
    "gravity_load",
    "gravity_potential_j",
    "mechanical_energy_j",
    "modal_analysis",
    "modal_damping_ratios",
    "output_matrix",
    "rayleigh_coefficients",
    "rayleigh_damping",
    "simulate_clamped",
    "simulate_rotating",
    "state_space",
    "static_deflection",
    "tip_force_load",
    "tip_mass_matrix",
]
