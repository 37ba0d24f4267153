"""The shipped reconstructed values are what ``python -m systems.cart_arm.studies.fit`` prints.

Exactly (to the printed digits) in the numeric environment they were fitted in
(``params.FITTED_IN``, :mod:`scenarios.numerics`), within the fit's measured
reproducibility spread (:data:`SPREAD`) in another.

The fit takes ~1 s (one model build per variant, then small eigenproblems),
so it runs in the normal suite.
"""

import json
from dataclasses import replace

import numpy as np
import pytest

from systems.cart_arm.params import FITTED_IN, CartArmParams
from systems.cart_arm.studies.fit import (
    TABLE1,
    TABLE2,
    FitParameters,
    drive_hypotheses,
    evaluate,
    fit,
    linear_pieces,
    main,
    match,
    residuals,
)


@pytest.fixture(scope="module")
def result():
    return fit()


#: How far the fit's result moves with the numeric environment (a reproducibility statement, not a
#: physics tolerance): the Table-1 fit has a weak direction (r against the extra cart mass), along
#: which another BLAS kernel's last digits take the optimizer elsewhere.  Measured between
#: 48737fc32badf9e4 (OpenBLAS SkylakeX kernel, the shipped values) and 0f5b69ce55b7acd2 (Haswell):
#: r 0.599289 vs 0.600473 (2.0e-3), extra cart mass 8.1e-3, C_v1 4.5e-4, α 2.1e-3, forearm motor
#: mass 4.3e-3; the values the fit holds or puts on a bound (cart C_v, β, elbow mass 0) do not move.
#: The bounds are twice the measured spread.
SPREAD = {"pulley_radius_m": 4e-3, "extra_cart_mass_kg": 1.6e-2, "arm_viscous_drag_n_m_s_rad": 1e-3,
          "rayleigh_alpha_1_s": 4.2e-3, "forearm_motor_mass_kg": 8.6e-3}


def _tolerance(name: str) -> dict:
    """Exact (the printed digits) where the shipped values were fitted, else the measured spread."""
    from scenarios.numerics import fingerprint

    if fingerprint() == FITTED_IN:
        return {"rel": 1e-5, "abs": 1e-12}
    return {"rel": SPREAD.get(name, 0.0), "abs": 1e-12}


def test_defaults_equal_the_fit(result):
    shipped = FitParameters.from_params(CartArmParams())
    for name, value in vars(result.values).items():
        assert getattr(shipped, name) == pytest.approx(value, **_tolerance(name)), name
    assert CartArmParams().arm.damping_ratios == pytest.approx(result.params_one_arm.arm.damping_ratios,
                                                               **_tolerance("rayleigh_alpha_1_s"))


def test_residual_at_the_shipped_values_is_the_minimum():
    """Residual norms at the defaults (16 segments; Table 1: 0.0335, Table 2: 0.427 incl. damping; at 10
    segments they were 0.0285 and 0.762) and no better neighbour (the extra cart mass is on its bound 0)."""
    p1, p2 = linear_pieces(False), linear_pieces(True)
    x = FitParameters.from_params(CartArmParams())
    m1, m2 = evaluate(x, p1, p2)
    r1 = np.linalg.norm(residuals(m1, TABLE1))
    assert r1 == pytest.approx(0.03346, abs=2e-4)
    assert np.linalg.norm(residuals(m2, TABLE2)) == pytest.approx(0.4273, abs=5e-3)
    for name in ("pulley_radius_m", "extra_cart_mass_kg", "arm_viscous_drag_n_m_s_rad", "rayleigh_alpha_1_s"):
        for f in (0.99, 1.01):
            if getattr(x, name) == 0.0 and f < 1.0:
                continue
            y = replace(x, **{name: getattr(x, name) * f if getattr(x, name) else 0.01 * (f - 0.99) / 0.02})
            assert np.linalg.norm(residuals(evaluate(y, p1, p2)[0], TABLE1)) >= r1 - 1e-9, name


def test_units_rad_s_the_motor_pole_is_independent_of_the_reconstruction():
    """K_t K_b/(R_a I_m) of the arm motor is 33.82 1/s: Table 1's 33.79 and Table 2's 33.71/34.14 in rad/s."""
    m = CartArmParams().arm_motor
    pole = m.torque_constant_n_m_a * m.back_emf_v_s_rad / (m.resistance_ohm * m.rotor_inertia_kg_m2)
    assert pole == pytest.approx(33.82, abs=0.01)
    for value in (TABLE1["real"][1], *TABLE2["real"][1:]):
        assert abs(value / pole - 1.0) < 0.02


def test_command_line_json(capsys):
    assert main(["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["table1"]["zeros"] == 2 and out["table2"]["zeros"] == 3
    assert out["values"]["pulley_radius_m"] == pytest.approx(CartArmParams().pulley_radius_m,
                                                             **_tolerance("pulley_radius_m"))
    assert set(out["numerics"]) == {"fingerprint", "environment"}


def test_table2_needs_the_absolute_wire_drive():
    """Pinned numbers of the module docstring's table: only the drive of φ2 = θ1 + ψ1'(L) q1 + θ2 fits Table 2."""
    x = FitParameters.from_params(CartArmParams())
    tf = np.asarray(TABLE2["flexible"])[:, 0]
    err = {}
    for name, pieces in drive_hypotheses(linear_pieces(True)).items():
        for me in (0.0, 0.92):
            m = match(pieces.eigenvalues(replace(x, elbow_mass_kg=me)), TABLE2)
            err[name, me] = 100 * (m.frequencies_rad_s / tf - 1.0)
    # 16 segments (at 10 they were -2.6/-2.2/-2.3/-2.5, -43.2/6.2/-13.3/3.5, -43.3/7.3/-13.2/3.2,
    # -36.6/-24.2/-6.9/-20.2).
    np.testing.assert_allclose(err["absolute", 0.0], [-0.9, -0.5, -2.7, -2.2], atol=0.15)
    np.testing.assert_allclose(err["relative", 0.0], [-41.7, 7.4, -10.7, 4.6], atol=0.15)
    np.testing.assert_allclose(err["absolute_rigid", 0.0], [-41.8, 8.7, -10.7, 4.3], atol=0.15)
    np.testing.assert_allclose(err["absolute", 0.92], [-35.2, -23.7, -7.6, -20.4], atol=0.15)
    assert np.max(np.abs(err["absolute", 0.0])) < 5.0
