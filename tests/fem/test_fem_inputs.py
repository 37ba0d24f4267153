"""Beam description, params coupling, input validation and package hygiene."""

import math
import subprocess
import sys

import numpy as np
import pytest

from systems.boom import params
import fem

EI, RHO = 7.8e4, 5.37


def test_from_boom_uses_params():
    boom, geom = params.BoomParams(), params.ClosedChainGeometry()
    beam = fem.BeamFE.from_boom(boom, geom)
    assert beam.length_m == pytest.approx(boom.flexible_length_m(geom))
    assert beam.hub_radius_m == pytest.approx(boom.clamp_offset_m(geom))
    assert beam.outer_radius_m == pytest.approx(boom.total_length_m)
    assert beam.bending_stiffness_n_m2 == boom.bending_stiffness_n_m2
    assert beam.mass_per_length_kg_m == boom.mass_per_length_kg_m
    assert beam.tip_mass_kg == boom.tip.mass_kg
    assert beam.tip_inertia_kg_m2 == pytest.approx(boom.tip.rotary_inertia_kg_m2)
    assert beam.hub_inertia_kg_m2 == 0.0
    point = fem.BeamFE.from_boom(boom, geom, point_tip=True, hub_inertia_kg_m2=2.0)
    assert point.tip_inertia_kg_m2 == 0.0 and point.hub_inertia_kg_m2 == 2.0
    assert beam.mass_ratio == pytest.approx(boom.tip.mass_kg / (beam.mass_per_length_kg_m * beam.length_m))


def test_beam_is_frozen():
    beam = fem.BeamFE(4.0, EI, RHO)
    with pytest.raises(AttributeError):
        beam.length_m = 3.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(length_m=0.0), "length_m"),
        (dict(length_m=-1.0), "length_m"),
        (dict(bending_stiffness_n_m2=float("nan")), "bending_stiffness_n_m2"),
        (dict(mass_per_length_kg_m=0.0), "mass_per_length_kg_m"),
        (dict(tip_mass_kg=-1.0), "tip_mass_kg"),
        (dict(tip_inertia_kg_m2=float("inf")), "tip_inertia_kg_m2"),
        (dict(hub_radius_m=-0.1), "hub_radius_m"),
        (dict(hub_inertia_kg_m2="heavy"), "hub_inertia_kg_m2"),
        (dict(length_m=True), "length_m"),
    ],
)
def test_beam_rejects_bad_values(kw, name):
    args = dict(length_m=4.0, bending_stiffness_n_m2=EI, mass_per_length_kg_m=RHO)
    args.update(kw)
    with pytest.raises(ValueError, match=name) as info:
        fem.BeamFE(**args)
    assert repr(kw[name]) in str(info.value)


@pytest.fixture(scope="module")
def model():
    return fem.assemble(fem.BeamFE(4.0, EI, RHO, tip_mass_kg=60.0), 4)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda m: fem.assemble(m.beam, 0), "n_elements"),
        (lambda m: fem.assemble(m.beam, 2.5), "n_elements"),
        (lambda m: fem.assemble(m.beam, True), "n_elements"),
        (lambda m: fem.assemble("beam", 4), "beam"),
        (lambda m: fem.element_mass_matrix(RHO, -0.1, 0.0), "element_length_m"),
        (lambda m: fem.element_mass_matrix(RHO, 0.1, -1.0), "start_radius_m"),
        (lambda m: fem.element_stiffness_matrix(0.0, 0.1), "bending_stiffness_n_m2"),
        (lambda m: fem.tip_mass_matrix(-1.0, 0.0, 1.0), "tip_mass_kg"),
        (lambda m: fem.rayleigh_coefficients(5.0, 5.0, 0.01, 0.01), "omega"),
        (lambda m: fem.rayleigh_coefficients(-5.0, 6.0, 0.01, 0.01), "omega1_rad_s"),
        (lambda m: fem.rayleigh_coefficients(5.0, 6.0, -0.01, 0.01), "zeta1"),
        (lambda m: fem.rayleigh_damping(m, float("nan"), 0.0), "alpha"),
        (lambda m: fem.modal_damping_ratios([0.0, 1.0], 0.1, 0.1), "omega_rad_s"),
        (lambda m: fem.modal_analysis(m, n_modes=9), "n_modes"),
        (lambda m: fem.modal_analysis(m, n_modes=0), "n_modes"),
        (lambda m: fem.gravity_load(m, float("nan")), "theta_rad"),
        (lambda m: fem.gravity_load(m, 0.0, np.zeros(3)), "q"),
        (lambda m: fem.static_deflection(m, 0.0, tip_force_n=float("inf")), "force_n"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.0, dt_s=1e-3), "t_end_s"),
        (lambda m: fem.simulate_clamped(m, t_end_s=1.0, dt_s=-1e-3), "dt_s"),
        (lambda m: fem.simulate_clamped(m, t_end_s=1.0, dt_s=2.0), "dt_s"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.1, dt_s=1e-3, q0=np.zeros(3)), "q0"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.1, dt_s=1e-3, qd0=np.full(8, np.nan)), "qd0"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.1, dt_s=1e-3, method="rk4"), "method"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.1, dt_s=1e-3, rayleigh=(0.1,)), "rayleigh"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.1, dt_s=1e-3, theta_rad=lambda t: (0.0, 0.0)), "theta_rad"),
        (lambda m: fem.simulate_clamped(m, t_end_s=0.1, dt_s=1e-3, tip_force_n=lambda t: math.nan), "tip_force_n"),
        (lambda m: fem.simulate_rotating(m, t_end_s=0.1, dt_s=1e-3, theta0_rad=math.inf), "theta0_rad"),
        (lambda m: fem.simulate_rotating(m, t_end_s=0.1, dt_s=1e-3, hub_torque_n_m="big"), "hub_torque_n_m"),
        (lambda m: m.dof_index(0, "slope"), "node"),
        (lambda m: m.dof_index(1, "rotation"), "kind"),
    ],
)
def test_bad_inputs_raise_value_error(model, call, name):
    with pytest.raises(ValueError, match=name):
        call(model)


def test_fem_does_not_import_mujoco():
    code = "import sys, fem; assert 'mujoco' not in sys.modules, 'fem imported mujoco'"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_public_api_exports():
    for name in fem.__all__:
        assert hasattr(fem, name), name
