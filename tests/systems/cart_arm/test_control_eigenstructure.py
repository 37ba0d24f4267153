"""Robust eigenstructure assignment and the output feedback of seed 004 eq. 26."""

from __future__ import annotations

import numpy as np
import pytest

from systems.cart_arm.controllers.design import measured_state_matrix, pd_design
from systems.cart_arm.controllers.eigenstructure import (
    PAPER_TABLE3_ONE_ARM,
    PoleTargets,
    modal_table,
    paper_targets,
    place_state_feedback,
    pole_errors,
    target_poles,
)


@pytest.fixture(scope="module", params=["one_arm", "articulated"])
def design(request, design_one, design_art):
    return design_one if request.param == "one_arm" else design_art


def test_targets_follow_the_tables(design):
    m = design.model
    real, w, z = modal_table(design.target_poles)
    real_ol, w_ol, _ = modal_table(design.open_loop_poles)
    np.testing.assert_allclose(w, w_ol, rtol=1e-12)  # frequencies kept
    if m.articulated:
        np.testing.assert_allclose(z, [0.17, 0.17, 0.005, 0.005])
        np.testing.assert_allclose(np.sort(-real)[:3], [2.0613, 2.1332, 3.1701])
    else:
        np.testing.assert_allclose(z, [0.15, 0.005])
        np.testing.assert_allclose(np.sort(-real)[:2], [1.5782, 2.3333])
    np.testing.assert_allclose(np.sort(-real)[-m.n_rigid:], np.sort(-real_ol)[-m.n_rigid:])  # motor poles kept


def test_full_state_and_output_feedback_reach_the_targets(design):
    ss = design.fl.linear_state_space()
    ev_k = np.linalg.eigvals(ss.a - ss.b @ design.full_state_gain)
    assert max(pole_errors(ev_k, design.target_poles)) < 1e-6
    n, nr = design.model.n, design.model.n_rigid
    gm = design.gain @ np.linalg.inv(measured_state_matrix(design.model))
    assert np.all(np.abs(gm[:, n + nr:]) < 1e-9 * np.max(np.abs(gm)))  # modal velocities not fed back (Table 3)
    # The tachometers read ξ̇_r (the forearm's on its motor): no gain on any modal rate, in ξ either.
    assert np.all(np.abs(design.gain[:, n + nr:]) < 1e-9 * np.max(np.abs(design.gain)))
    ev_g = np.linalg.eigvals(ss.a - ss.b @ design.gain)
    ferr, zerr = pole_errors(ev_g, design.target_poles)
    assert ferr < 1e-6 and zerr < 1e-6
    assert design.frequency_error < 1e-6


def test_robust_to_one_percent_parameter_errors(design):
    """Lead's check is 5 % in |s| and 2 points of ζ on the MuJoCo model."""
    worst_f = max(e[1] for e in design.perturbation_errors)
    worst_z = max(e[2] for e in design.perturbation_errors)
    assert worst_f < (0.03 if not design.model.articulated else 0.06)
    assert worst_z < 0.02


def test_literal_table_targets_place_too():
    """Table 1 with the ×2 multiplicities (split ±2 %) is assignable with full state."""
    tg = paper_targets(articulated=False, keep_motor_poles=False)
    assert tg.rigid_poles_rad_s == (1.5782, 1.5782, 2.3333, 2.3333)
    from systems.cart_arm.controllers.model import build_model
    from systems.cart_arm.controllers.feedback_linearization import build_feedback_linearization
    from systems.cart_arm.params import CartArmParams

    ss = build_feedback_linearization(build_model(CartArmParams())).linear_state_space()
    p = target_poles(tg, np.linalg.eigvals(ss.a), 2)
    assert np.sum(np.isclose(p, -1.5782 * 0.98)) == 1 and np.sum(np.isclose(p, -1.5782 * 1.02)) == 1
    k = place_state_feedback(ss.a, ss.b, p)
    assert max(pole_errors(np.linalg.eigvals(ss.a - ss.b @ k), p)) < 1e-6


def test_table3_comparison_shape(design_one):
    """Same structure as Table 3 (1): 2 × 8 with the modal-velocity columns zero."""
    gp = design_one.gain_in_paper_coordinates()
    assert gp.shape == PAPER_TABLE3_ONE_ARM.shape
    np.testing.assert_array_equal(gp[:, 6:], 0.0)
    assert "Table 3" in design_one.summary()


def test_pd_baseline_stable(design):
    pd = pd_design(design.model)
    assert np.all(pd.kp > 0.0) and np.all(pd.kd > 0.0)
    ss = design.fl.linear_state_space()
    ev = np.linalg.eigvals(ss.a - ss.b @ pd.gain)
    assert np.max(ev.real) < 0.0


def test_bad_targets():
    with pytest.raises(ValueError, match="positive"):
        PoleTargets((-1.0, 2.0), (0.1, 0.1))
    with pytest.raises(ValueError, match="damping"):
        PoleTargets((1.0, 2.0), (1.5, 0.1))
