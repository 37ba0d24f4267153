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

import importlib

# Eager: the function shares its submodule's name, and a later ``import fem.state_space`` must not rebind it.
from fem.state_space import INPUT_NAMES, OUTPUT_KINDS, output_matrix, state_space

#: Public name -> the submodule that defines it.  Imported on first use (PEP 562), so that a module that needs
#: one constant (``fem.constants``) does not pay for scipy.optimize and scipy.integrate (``analytic``,
#: ``simulate``): a run's start-up.
_WHERE = {
    "FEModel": "assembly", "assemble": "assembly",
    "BeamFE": "beam",
    "modal_damping_ratios": "damping", "rayleigh_coefficients": "damping", "rayleigh_damping": "damping",
    "element_gravity_load": "elements", "element_mass_matrix": "elements", "element_stiffness_matrix": "elements",
    "tip_mass_matrix": "elements",
    "DEFAULT_GRAVITY_M_S2": "loads", "gravity_load": "loads", "gravity_potential_j": "loads",
    "tip_force_load": "loads",
    "Modes": "modal", "modal_analysis": "modal",
    "BeamResponse": "simulate", "mechanical_energy_j": "simulate", "simulate_clamped": "simulate",
    "simulate_rotating": "simulate",
    "StaticDeflection": "static", "static_deflection": "static",
}


def __getattr__(name: str):
    if name == "analytic":
        return importlib.import_module("fem.analytic")
    if name in _WHERE:
        value = getattr(importlib.import_module(f"fem.{_WHERE[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'fem' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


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
