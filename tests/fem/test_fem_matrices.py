"""Element and global matrices of the rotating beam (thesis eq. 4.15-4.30).

Every element block is checked against Gauss-Legendre quadrature of its
defining integral (exact for these polynomials, so tolerance 1e-12 relative);
global matrices against closed-form rigid-body quantities.
"""

import numpy as np
import pytest

from systems.boom import params
import fem

RTOL = 1e-12


def _hermite(xi, h):
    """Hermite cubics eq. 4.9-4.12 and their second derivatives at local ξ."""
    s = xi / h
    phi = np.array([1 - 3 * s**2 + 2 * s**3, xi - 2 * xi**2 / h + xi**3 / h**2, 3 * s**2 - 2 * s**3, -(xi**2) / h + xi**3 / h**2])
    d2 = np.array([(-6 + 12 * s) / h**2, (-4 + 6 * s) / h, (6 - 12 * s) / h**2, (-2 + 6 * s) / h])
    return phi, d2


def _quadrature(h, n=6):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * h * (x + 1), 0.5 * h * w


@pytest.fixture(scope="module")
def beam():
    return fem.BeamFE.from_boom(params.BoomParams(), params.ClosedChainGeometry())


@pytest.mark.parametrize("a", [0.0, 0.47, 2.3])
def test_element_mass_equals_kinetic_energy_integral(a):
    # M_e[i, j] = ∫ ρ ψ_i ψ_j dξ with ψ = [X, Φ1..Φ4], X = a + ξ: T_e = ½ q̇ᵀ M_e q̇
    # (eq. 4.6 with its missing ½), which fixes eq. 4.18-4.22.
    rho, h = 5.37, 0.31
    xi, w = _quadrature(h)
    phi, _ = _hermite(xi, h)
    psi = np.vstack([a + xi, phi])
    expected = rho * (psi * w) @ psi.T
    got = fem.element_mass_matrix(rho, h, a)
    np.testing.assert_allclose(got, expected, rtol=RTOL, atol=RTOL * np.abs(expected).max())
    np.testing.assert_array_equal(got, got.T)


def test_element_stiffness_equals_strain_energy_integral():
    ei, h = 7.8e4, 0.31
    xi, w = _quadrature(h)
    _, d2 = _hermite(xi, h)
    expected = np.zeros((5, 5))
    expected[1:, 1:] = ei * (d2 * w) @ d2.T
    got = fem.element_stiffness_matrix(ei, h)
    np.testing.assert_allclose(got, expected, rtol=RTOL, atol=RTOL * np.abs(expected).max())


def test_element_gravity_load_is_consistent_line_load():
    # ∫ ρ Φ dξ = ρh/12 [6, h, 6, -h]; eq. 4.34 as printed has an extra factor h.
    rho, h = 5.37, 0.31
    xi, w = _quadrature(h)
    phi, _ = _hermite(xi, h)
    np.testing.assert_allclose(fem.element_gravity_load(rho, h), rho * phi @ w, rtol=RTOL)


def test_hrz_element_lumping_conserves_translational_mass():
    rho, h = 5.37, 0.31
    m = fem.element_mass_matrix(rho, h, 0.5, lumped=True)[1:, 1:]
    assert np.count_nonzero(m - np.diag(np.diag(m))) == 0
    assert m[0, 0] + m[2, 2] == pytest.approx(rho * h, rel=1e-15)
    np.testing.assert_allclose(np.diag(m), [rho * h / 2, rho * h**3 / 78, rho * h / 2, rho * h**3 / 78], rtol=1e-14)


@pytest.mark.parametrize("lumped", [False, True])
@pytest.mark.parametrize("n", [1, 3, 20])
def test_global_matrices_symmetric_positive_definite(beam, n, lumped):
    model = fem.assemble(beam, n, lumped=lumped)
    assert model.mass.shape == (2 * n + 1, 2 * n + 1)
    np.testing.assert_array_equal(model.mass, model.mass.T)
    np.testing.assert_array_equal(model.stiffness, model.stiffness.T)
    assert np.linalg.eigvalsh(model.mass).min() > 0.0  # full M incl. θ (eq. 4.15)
    assert np.linalg.eigvalsh(model.k_qq).min() > 0.0  # clamped K_qq
    assert not np.any(model.stiffness[0]) and not np.any(model.stiffness[:, 0])  # eq. 4.16


@pytest.mark.parametrize(
    "kw",
    [
        {},
        {"point_tip": True},
        {"hub_inertia_kg_m2": 3.5},
    ],
)
def test_rigid_inertia_matches_closed_form(kw):
    beam = fem.BeamFE.from_boom(params.BoomParams(), params.ClosedChainGeometry(), **kw)
    l0, l = beam.hub_radius_m, beam.length_m
    expected = (
        beam.mass_per_length_kg_m * ((l0 + l) ** 3 - l0**3) / 3
        + beam.tip_mass_kg * (l0 + l) ** 2
        + beam.tip_inertia_kg_m2
        + beam.hub_inertia_kg_m2
    )
    assert beam.rigid_inertia_kg_m2 == pytest.approx(expected, rel=1e-15)
    # consistent mass: exact (eq. 4.27)
    assert fem.assemble(beam, 7).m_thetatheta == pytest.approx(expected, rel=1e-13)
    # lumped mass: Σ nodes (m X² + J) with m = ρh/2, J = ρh³/78 per element end;
    # exceeds the exact value by ρ l h² (1/6 + 1/39), O(h²).
    n = 8
    h = l / n
    rho = beam.mass_per_length_kg_m
    lumped = fem.assemble(beam, n, lumped=True).m_thetatheta
    assert lumped - expected == pytest.approx(rho * l * h**2 * (1 / 6 + 1 / 39), rel=1e-9)
    assert lumped == pytest.approx(expected, rel=1e-3)


def test_lumped_first_moment_and_coupling_are_point_masses(beam):
    n = 6
    model = fem.assemble(beam, n, lumped=True)
    h, rho = beam.length_m / n, beam.mass_per_length_kg_m
    node_mass = np.full(n, rho * h)
    node_mass[-1] = rho * h / 2 + beam.tip_mass_kg
    np.testing.assert_allclose(model.m_qtheta[0::2], node_mass * model.node_radius_m[1:], rtol=1e-14)
    # Σ m X over all nodes (clamp node included) is the exact first moment
    first = model.m_qtheta[0::2].sum() + rho * h / 2 * beam.hub_radius_m
    assert first == pytest.approx(model.first_moment_kg_m, rel=1e-14)


def test_coupling_vector_is_first_moment_of_shape_functions(beam):
    # M_qθ · q = ∫ ρ X w dX + m_tip R v_N + I_t φ_N (eq. 4.28) for a field the
    # clamped mesh represents exactly, w = (X - l0)² ψ (v_j = x_j² ψ, φ_j = 2 x_j ψ).
    model = fem.assemble(beam, 9)
    psi = 0.01
    x = model.node_x_m[1:]
    q = np.column_stack([x**2 * psi, 2 * x * psi]).ravel()
    l0, l, rho, ei = beam.hub_radius_m, beam.length_m, beam.mass_per_length_kg_m, beam.bending_stiffness_n_m2
    integral = rho * psi * (l**4 / 4 + l0 * l**3 / 3)
    expected = integral + beam.tip_mass_kg * (l0 + l) * l**2 * psi + beam.tip_inertia_kg_m2 * 2 * l * psi
    assert model.m_qtheta @ q == pytest.approx(expected, rel=1e-13)
    # its strain energy ½∫EI(w'')² = 2 EI ψ² l
    assert 0.5 * q @ model.k_qq @ q == pytest.approx(2 * ei * psi**2 * l, rel=1e-12)
    # the lumped coupling (point masses at the nodes) is a quadrature of it
    lumped = fem.assemble(beam, 9, lumped=True)
    assert lumped.m_qtheta @ q == pytest.approx(expected, rel=5e-3)


def test_translational_mass_of_flexible_partition(beam):
    # Deflection DOFs carry the beam mass minus the clamp node's share ρh/2, plus m_tip
    # (exact with lumping; the consistent matrix gives the same rigid translational mass).
    n = 10
    h = beam.length_m / n
    expected = beam.beam_mass_kg - beam.mass_per_length_kg_m * h / 2 + beam.tip_mass_kg
    lumped = fem.assemble(beam, n, lumped=True)
    assert np.diag(lumped.m_qq)[0::2].sum() == pytest.approx(expected, rel=1e-14)
    assert lumped.unit_load_kg[0::2].sum() == pytest.approx(expected, rel=1e-14)
    # consistent: a unit rigid translation (all v = 1, φ = 0) of the whole
    # beam including node 0 has kinetic mass ρl + m_tip.
    full = fem.assemble(beam, n)
    u = np.zeros(full.n_flexible)
    u[0::2] = 1.0
    m_u = u @ full.m_qq @ u
    clamp_share = beam.mass_per_length_kg_m * h * (156 / 420)  # node-0 diagonal
    cross = 2 * beam.mass_per_length_kg_m * h * (54 / 420)  # node-0 / node-1 coupling
    assert m_u + clamp_share + cross == pytest.approx(beam.beam_mass_kg + beam.tip_mass_kg, rel=1e-13)


def test_model_arrays_read_only(beam):
    model = fem.assemble(beam, 4)
    with pytest.raises(ValueError):
        model.mass[0, 0] = 1.0
    with pytest.raises(ValueError):
        model.m_qq[0, 0] = 1.0


def test_dof_indexing(beam):
    model = fem.assemble(beam, 5)
    assert model.dof_index(1, "deflection") == 0
    assert model.dof_index(1, "slope") == 1
    assert model.dof_index(5, "deflection") == model.tip_deflection_index == 8
    assert model.dof_index(5, "slope") == model.tip_slope_index == 9
    np.testing.assert_allclose(model.node_x_m, np.linspace(0, beam.length_m, 6), rtol=1e-14)
