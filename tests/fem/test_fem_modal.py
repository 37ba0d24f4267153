"""FE natural frequencies and static deflection vs the analytic cantilever (fem.analytic).

Tolerances: modes 1-3 within 0.5 % for >= 8 consistent-mass elements (the
observed errors are < 5e-4 at 8 elements); static tip deflection/slope within
0.5 % (Hermite elements are nodally exact for a uniform load, observed ~1e-11);
observed convergence rate of the consistent mass >= 3.5 (theory h⁴); lumped
(HRZ) mass within 0.5 % at >= 16 elements and converging (theory h²).
"""

import math

import numpy as np
import pytest

from systems.boom import params
import fem
from fem import analytic

BOOM = params.BoomParams()
GEOM = params.ClosedChainGeometry()
SECTION_EI = BOOM.bending_stiffness_n_m2
SECTION_RHO = BOOM.mass_per_length_kg_m
FLEX_LENGTH = BOOM.flexible_length_m(GEOM)

CASES = {
    # project section/material, flexible length from params, 60 kg point tip
    "project_60kg_point": fem.BeamFE(FLEX_LENGTH, SECTION_EI, SECTION_RHO, tip_mass_kg=60.0),
    "project_no_tip": fem.BeamFE(FLEX_LENGTH, SECTION_EI, SECTION_RHO),
    "short_10kg_point": fem.BeamFE(2.0, SECTION_EI, SECTION_RHO, tip_mass_kg=10.0),
    # full project beam from params: 60 kg cube with rotary inertia, hub offset
    "project_from_boom": fem.BeamFE.from_boom(BOOM, GEOM),
}


def _reference(beam, n_modes=3):
    return analytic.clamped_free_frequencies_rad_s(
        beam.length_m,
        beam.bending_stiffness_n_m2,
        beam.mass_per_length_kg_m,
        tip_mass_kg=beam.tip_mass_kg,
        tip_inertia_kg_m2=beam.tip_inertia_kg_m2,
        n_modes=n_modes,
    )


def _errors(beam, n, *, lumped=False, n_modes=3):
    omega = fem.modal_analysis(fem.assemble(beam, n, lumped=lumped), n_modes=n_modes).omega_rad_s
    return omega / _reference(beam, n_modes) - 1.0


@pytest.mark.parametrize("n", [8, 16, 32])
@pytest.mark.parametrize("case", sorted(CASES))
def test_modes_match_analytic(case, n):
    err = _errors(CASES[case], n)
    assert np.all(np.abs(err) < 5e-3), err
    # consistent mass is an upper bound (Rayleigh-Ritz), up to eigen round-off
    assert np.all(err > -5e-7), err


def test_project_default_frequencies():
    # 60 kg point tip on the params flexible span, 20 elements; analytic
    # reference f = β² sqrt(EI/(ρL⁴)) / 2π.
    beam = fem.BeamFE.from_boom(BOOM, GEOM, point_tip=True)
    f = fem.modal_analysis(fem.assemble(beam, 20), n_modes=5).frequencies_hz
    ref = _reference(beam, 5) / (2 * math.pi)
    np.testing.assert_allclose(f, ref, rtol=2e-4)
    assert 1.1 < f[0] < 1.3


def _rates(errors):
    errors = np.abs(np.asarray(errors))
    return np.log2(errors[:-1] / errors[1:])


def test_consistent_mass_convergence_rate():
    beam = CASES["project_60kg_point"]
    # mode 1 converges so fast that beyond 8 elements the error reaches the
    # eigen round-off floor (~1e-8): measure it on 2/4/8 elements, modes 2-3 on 4/8/16.
    e1 = [_errors(beam, n)[0] for n in (2, 4, 8)]
    e23 = np.array([_errors(beam, n)[1:] for n in (4, 8, 16)])
    rates = np.concatenate([_rates(e1), _rates(e23[:, 0]), _rates(e23[:, 1])])
    assert np.all(rates >= 3.5), rates
    assert np.all(rates <= 4.5), rates


def test_lumped_mass_converges_to_same_limit():
    beam = CASES["project_60kg_point"]
    errs = np.array([_errors(beam, n, lumped=True) for n in (8, 16, 32)])
    assert np.all(np.abs(errs[1:]) < 5e-3), errs
    assert np.all(np.abs(errs[1:]) < np.abs(errs[:-1])), errs  # monotone
    rates = _rates(errs[:, 1])
    assert np.all(rates > 1.7), rates  # HRZ: ~h²


def test_mode_shapes_mass_normalized():
    model = fem.assemble(CASES["project_from_boom"], 12)
    modes = fem.modal_analysis(model)
    phi = modes.shapes
    np.testing.assert_allclose(phi.T @ model.m_qq @ phi, np.eye(phi.shape[1]), atol=1e-9)
    # K-orthogonality to eigh's round-off, which is absolute on the scale of the largest eigenvalue:
    # |φᵢᵀ K φⱼ| ≲ n ε ω²_max (n DOF; 24 here: 5.3e-15 ω²_max = 1.5e-5 with ω²_max = 2.7e9).  Measured:
    # 4.6e-16 ω²_max (1.26e-6) with OpenBLAS's Haswell kernel, 3.3e-16 ω²_max (9.1e-7) with SkylakeX.
    omega2 = modes.omega_rad_s**2
    atol = phi.shape[0] * np.finfo(float).eps * omega2.max()
    np.testing.assert_allclose(phi.T @ model.k_qq @ phi, np.diag(omega2), rtol=1e-8, atol=atol)
    assert np.all(np.diff(modes.omega_rad_s) > 0)
    assert np.all(phi[model.tip_deflection_index] >= 0)
    np.testing.assert_allclose(modes.frequencies_hz, modes.omega_rad_s / (2 * np.pi))


@pytest.mark.parametrize("theta", [0.0, 0.4, -1.0])
@pytest.mark.parametrize("case", sorted(CASES))
def test_static_deflection_matches_analytic(case, theta):
    beam = CASES[case]
    g = 9.81
    res = fem.static_deflection(fem.assemble(beam, 8), theta, gravity_m_s2=g)
    kw = dict(tip_mass_kg=beam.tip_mass_kg, gravity_m_s2=g * math.cos(theta))
    args = (beam.length_m, beam.bending_stiffness_n_m2, beam.mass_per_length_kg_m)
    expected_v = -analytic.static_tip_deflection_m(*args, **kw)
    expected_phi = -analytic.static_tip_slope_rad(*args, **kw)
    assert res.tip_deflection_m == pytest.approx(expected_v, rel=5e-3)
    assert res.tip_slope_rad == pytest.approx(expected_phi, rel=5e-3)
    # nodally exact in fact
    assert res.tip_deflection_m == pytest.approx(expected_v, rel=1e-9)


def test_static_tip_force_and_hub_torque():
    beam = CASES["project_from_boom"]
    model = fem.assemble(beam, 10)
    f = 100.0
    res = fem.static_deflection(model, 0.3, gravity_m_s2=0.0, tip_force_n=f)
    assert res.tip_deflection_m == pytest.approx(f * beam.length_m**3 / (3 * beam.bending_stiffness_n_m2), rel=1e-10)
    assert res.hub_torque_n_m == pytest.approx(-f * beam.outer_radius_m, rel=1e-12)
    # gravity only: holding torque = g cos θ · first moment - g sin θ · rᵀq
    theta, g = 0.5, 9.81
    res = fem.static_deflection(model, theta, gravity_m_s2=g)
    rigid = g * math.cos(theta) * model.first_moment_kg_m
    assert res.hub_torque_n_m == pytest.approx(rigid - g * math.sin(theta) * model.unit_load_kg @ res.q, rel=1e-12)
    assert model.first_moment_kg_m == pytest.approx(
        beam.mass_per_length_kg_m * (beam.outer_radius_m**2 - beam.hub_radius_m**2) / 2 + beam.tip_mass_kg * beam.outer_radius_m
    )
