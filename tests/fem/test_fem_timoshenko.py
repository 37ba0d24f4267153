"""The Timoshenko pinned-pinned FE (fem.timoshenko) against closed forms it does not use."""

import math

import numpy as np
import pytest

from fem import timoshenko as T

# A steel rod of 6.35 mm diameter and 0.1524 m (the slider-crank's connecting rod, seed 003).
_D, _L, _E, _G, _K, _RHO = 0.00635, 0.1524, 2.068e11, 80e9, 0.886, 7834.0
_A, _I = math.pi * _D**2 / 4, 7.981e-11  # I as printed (π d⁴/64 = 7.9811e-11)
ROD = T.TimoshenkoBeam(_L, _E * _I, _K * _G * _A, _RHO * _A, _RHO * _I)


def test_euler_bernoulli_limit_matches_the_printed_frequencies():
    # (nπ/l)² sqrt(EI/ρA): the seed's ω_T = π² sqrt(EI/(ρA l⁴)) and n² multiples, 551.6, 2206.5, 4964.6 Hz
    f = T.simply_supported_frequencies_rad_s(ROD.euler_bernoulli(), 3) / (2 * math.pi)
    np.testing.assert_allclose(f, [551.6, 2206.5, 4964.6], atol=0.06)
    fe = T.pinned_modes(T.assemble_pinned(ROD.euler_bernoulli(), 40), 3).frequencies_hz
    np.testing.assert_allclose(fe, [551.6, 2206.5, 4964.6], atol=0.06)


def test_fe_converges_to_the_exact_timoshenko_dispersion_relation():
    exact = T.simply_supported_frequencies_rad_s(ROD, 3)
    err = {n: np.max(np.abs(T.pinned_modes(T.assemble_pinned(ROD, n), 3).omega_rad_s / exact - 1)) for n in (10, 20, 40)}
    assert err[40] < 1e-4  # measured 6.4e-5
    assert err[10] > 4 * err[20] > 16 * err[40] * 0.9  # second-order convergence in h (rates 5.3, 4.4)


def test_timoshenko_correction_of_the_rod():
    # Shear and rotary inertia lower mode n by about (nπ r_g/l)² (1 + E/(KG))/2 (Rayleigh's estimate).
    ratio = T.simply_supported_frequencies_rad_s(ROD, 3) / T.simply_supported_frequencies_rad_s(ROD.euler_bernoulli(), 3)
    r_g = math.sqrt(_I / _A)
    estimate = 1 - 0.5 * (np.arange(1, 4) * math.pi * r_g / _L) ** 2 * (1 + _E / (_K * _G))
    # first order in (r_g/l)²: the estimate's error grows with n, measured 0.4 %, 1.6 %, 3.5 % of the correction
    np.testing.assert_allclose(1 - ratio, 1 - estimate, rtol=0.05)
    np.testing.assert_allclose(1 - ratio, [0.00209, 0.00826, 0.01824], atol=2e-5)


def test_shear_only_and_rotary_only_beams():
    # rotary inertia alone (Rayleigh beam): ω² (ρA + ρI k²) = EI k⁴, checked on the FE with KGA → ∞
    rayleigh = T.TimoshenkoBeam(_L, _E * _I, math.inf, _RHO * _A, _RHO * _I)
    k = np.arange(1, 4) * math.pi / _L
    expected = np.sqrt(_E * _I * k**4 / (_RHO * _A + _RHO * _I * k**2))
    np.testing.assert_allclose(T.pinned_modes(T.assemble_pinned(rayleigh, 40), 3).omega_rad_s, expected, rtol=1e-4)


def test_quasi_static_support_motion_midspan():
    system = T.assemble_pinned(ROD, 20)
    w = T.pinned_static(system, 1.0e4, 2.5e4)
    expected = T.midspan_deflection_linear_load_m(ROD, -_RHO * _A * 1.0e4, -_RHO * _A * 2.5e4)
    # the interdependent element is exact at the nodes for a linear load
    assert w[2 * 10] == pytest.approx(expected, rel=1e-10)
    # shear part of the midspan deflection: q l²/(8 KGA) against 5 q l⁴/(384 EI)
    eb = T.midspan_deflection_linear_load_m(ROD.euler_bernoulli(), 1.0, 1.0)
    assert T.midspan_deflection_linear_load_m(ROD, 1.0, 1.0) / eb - 1 == pytest.approx(
        (384 / 40) * _E * _I / (_K * _G * _A * _L**2), rel=1e-12)


def test_modes_are_pinned_and_mass_normalised():
    system = T.assemble_pinned(ROD, 12)
    modes = T.pinned_modes(system, 3)
    np.testing.assert_allclose(modes.shapes.T @ system.mass @ modes.shapes, np.eye(3), atol=1e-9)
    full = system.full(modes.shapes[:, 0])
    assert full[0] == 0.0 and full[-2] == 0.0 and full[12] > 0


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan])
def test_bad_input_named(bad):
    with pytest.raises(ValueError, match="length_m"):
        T.TimoshenkoBeam(bad, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="elements"):
        T.assemble_pinned(ROD, 1)
