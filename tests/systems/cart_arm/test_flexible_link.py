"""The cart arm's segmented flexible link against the FE beam and the analytic cantilever.

The arm is seed 004's steel strip (Table 4: L = 1 m, EI = 0.71 N m²,
ρ = 0.47916 kg/m) bending in the horizontal x-y plane about +z, built with
the generic :mod:`mjcf.flexible_link` (prefix ``arm1``).  References
independent of the tuning code: the clamped-free frequency equation
(:mod:`fem.analytic`), a 40-element Hermite FE model (:mod:`fem`), and the
closed-form static deflection, against MuJoCo's own linear modes and its
nonlinear static equilibrium of the compiled chain.
"""

import mujoco
import numpy as np
import pytest

import fem
from mjcf.analysis import linear_modes, solve_static_hinges
from systems.cart_arm.model import ARM1, DEFAULT_SEGMENTS, arm_beam_fe, arm_section
from mjcf.flexible_link import (
    XY_PLANE,
    XZ_PLANE,
    LinkNames,
    LinkPlane,
    SegmentLayout,
    cantilever_spec,
    tune_link_hinges,
)
from systems.cart_arm.params import FlexibleArmParams

ARM = FlexibleArmParams()
N = DEFAULT_SEGMENTS


def _cantilever(tip_mass_kg=0.0, load_m_s2=0.01):
    tuning = tune_link_hinges(
        arm_beam_fe(ARM), arm_section(ARM), segments=N, names=ARM1, plane=XY_PLANE, rayleigh=ARM.rayleigh
    )
    spec = cantilever_spec(
        names=ARM1,
        plane=XY_PLANE,
        layout=tuning.layout,
        section=arm_section(ARM),
        mass_per_length_kg_m=ARM.mass_per_length_kg_m,
        tip_mass_kg=tip_mass_kg,
        tip_inertia_kg_m2=0.0,
        hinges=tuning.hinges,
        gravity_m_s2=load_m_s2,
    )
    model = spec.compile()
    return tuning, model, mujoco.MjData(model)


@pytest.fixture(scope="module")
def bare():
    return _cantilever()


def test_analytic_clamped_free_frequencies_of_table_4_beam():
    """ω_n = β_n² sqrt(EI/ρL⁴): 4.280, 26.822, 75.10 rad/s (the units check of the fit)."""
    w = fem.analytic.clamped_free_frequencies_rad_s(1.0, 0.71, 0.47916, n_modes=3)
    np.testing.assert_allclose(w, [4.27996, 26.82205, 75.10251], rtol=1e-5)
    np.testing.assert_allclose(ARM.clamped_free_omega_rad_s, w[:2], rtol=1e-12)


def test_modes_match_fe_and_analytic(bare):
    _, model, data = bare
    mj = linear_modes(model, data, ARM1.hinges(N)).omega_rad_s
    fe_w = fem.modal_analysis(fem.assemble(arm_beam_fe(ARM), 40), n_modes=5).omega_rad_s
    an = fem.analytic.clamped_free_frequencies_rad_s(1.0, 0.71, 0.47916, n_modes=5)
    # Modes 1-3 are tuned to the FE (measured at N = 16: -5.5e-6, -1.4e-7, -2.7e-8; < 1e-8 at
    # N = 10); the FE is converged against the analytic (measured: 1e-6 at mode 3).
    np.testing.assert_allclose(mj[:3], fe_w[:3], rtol=2e-5)
    np.testing.assert_allclose(mj[:3], an[:3], rtol=2e-5)
    # Modes 4-5 are not tuned: +0.17 % and +0.34 % at N = 16 (-0.6 % and -1.0 % at N = 10).
    np.testing.assert_allclose(mj[3:5], an[3:5], rtol=0.03)


def test_static_deflection_under_uniform_in_plane_load(bare):
    """MuJoCo's (nonlinear) static equilibrium under a small uniform load vs ρgL⁴/(8EI)."""
    _, model, data = bare
    solve_static_hinges(model, data, ARM1.hinges(N))
    tip_y = data.site(ARM1.tip_site_name).xpos[1]
    expected = fem.analytic.static_tip_deflection_m(1.0, 0.71, 0.47916, gravity_m_s2=0.01)
    assert tip_y < 0.0
    assert -tip_y == pytest.approx(expected, rel=1e-5)  # measured 6e-7


def test_tip_mass_not_in_the_tuning_is_still_carried():
    """Arm 1 with a 0.2 kg elbow mass (the tuning is for the bare beam) vs the FE with that tip mass."""
    _, model, data = _cantilever(tip_mass_kg=0.2)
    mj = linear_modes(model, data, ARM1.hinges(N)).omega_rad_s
    fe_w = fem.modal_analysis(fem.assemble(arm_beam_fe(ARM, tip_mass_kg=0.2), 40), n_modes=3).omega_rad_s
    np.testing.assert_allclose(mj[:3], fe_w[:3], rtol=0.01)  # measured -0.01 %, -0.24 %, -0.15 % (N = 16)
    solve_static_hinges(model, data, ARM1.hinges(N))
    expected = fem.analytic.static_tip_deflection_m(1.0, 0.71, 0.47916, tip_mass_kg=0.2, gravity_m_s2=0.01)
    assert -data.site(ARM1.tip_site_name).xpos[1] == pytest.approx(expected, rel=0.01)  # measured +0.03 % (N = 16)


def test_structural_damping_ratios_are_the_params(bare):
    tuning, _, _ = bare
    np.testing.assert_allclose(tuning.damping_ratios[:2], ARM.damping_ratios, rtol=1e-5)


def test_bending_plane_and_names():
    assert XZ_PLANE.axis == (0.0, -1.0, 0.0) and XZ_PLANE.transverse_index == 2
    assert XY_PLANE.axis == (0.0, 0.0, 1.0) and XY_PLANE.transverse_index == 1
    with pytest.raises(ValueError, match="transverse"):
        LinkPlane((0.0, 0.0, 1.0), (0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="prefix"):
        LinkNames("")
    n = LinkNames("arm2", sensor_prefix="arm2_gauge")
    assert (n.segment(0), n.hinge(3), n.tip_site_name, n.sensor_site(1), n.damping_tendon(2)) == (
        "arm2_seg_0",
        "arm2_hinge_3",
        "arm2_tip",
        "arm2_gauge_1",
        "arm2_damping_2",
    )


def test_the_link_bends_in_its_plane(bare):
    """A positive hinge angle about +z moves the tip toward +y, never out of the x-y plane."""
    _, model, data = bare
    data.qpos[:] = 0.01
    mujoco.mj_kinematics(model, data)
    tip = data.site(ARM1.tip_site_name).xpos
    assert tip[1] > 0.0 and tip[2] == pytest.approx(0.0, abs=1e-15)


def test_curvature_weights_reproduce_a_linear_curvature():
    layout = SegmentLayout(1.0, N)
    a, b = 0.3, -0.2  # κ(s) = a + b s (1/m)
    theta = layout.h * (a + b * layout.hinge_positions_m)  # integrated curvature per element
    for s in (0.0, 0.05, 0.3, 0.5, layout.hinge_positions_m[-1]):
        assert layout.curvature_weights(s) @ theta == pytest.approx(a + b * s, rel=1e-12, abs=1e-12)
    assert layout.curvature_weights(1.0) @ theta == 0.0  # free end carries no moment
    with pytest.raises(ValueError, match="s_m"):
        layout.curvature_weights(1.5)
