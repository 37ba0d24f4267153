"""The segmented MuJoCo boom against the FE reference (textbook cantilever).

The thesis beam's modes and statics (and a 3 m / 20 kg beam's) are checked
independently of the tuning in ``test_boom_modes_independent.py``; here the
docs/boom.md's other two beams, 2.5 m / 20 kg and 5 m / 40 kg (N = 9, Δt = 0.5 ms,
40 FE elements), and the free vibration.  Measured (MuJoCo 4.0) and the
tolerances (about 3× the measured):

* step frequency vs FE, modes 1-3: 2.5 m / 20 kg -5.7e-5 / +2.2e-4 / +2.9e-3
  (tol 2e-4 / 7e-4 / 9e-3); 5 m / 40 kg -1.5e-5 / -1.3e-4 / -1.17e-3 (tol
  5e-5 / 4e-4 / 3.5e-3).
* static tip deflection vs the elastica: -1.2e-8 (tol 5e-8) and -5.7e-6
  (tol 2e-5).
* free vibration released from the static shape, 4 s: tip-history NRMSE
  against the Rayleigh-damped FE Newmark simulation 0.297 % / 0.500 % /
  0.318 % (thesis / 2.5 m / 5 m beam; tol 0.45 % / 0.75 % / 0.5 %); mode-1
  decay rate -6.8e-4 / -1.2e-4 / -1.0e-3 (tol 2e-3 / 5e-4 / 3e-3).
* modes 4-5 (not tuned) at N = 24: worst 2.5e-4 (tol 7.5e-4).
"""

import mujoco
import numpy as np
import pytest

import fem
from mjcf.analysis import linear_modes, solve_static_hinges
from systems.boom.model_link import SegmentLayout, hinge_joint_name
from systems.boom.model import DEFAULT_SEGMENTS
from systems.boom.studies.modes import TextbookCase, build_cantilever, compare

SHORT_LIGHT = TextbookCase.default(length_m=2.5, tip_mass_kg=20.0)
LONG_LIGHT = TextbookCase.default(length_m=5.0, tip_mass_kg=40.0)


@pytest.mark.parametrize(
    "case, mode_tol, static_tol",
    [(SHORT_LIGHT, (2e-4, 7e-4, 9e-3), 5e-8), (LONG_LIGHT, (5e-5, 4e-4, 3.5e-3), 2e-5)],
    ids=["short-light", "long-light"],
)
def test_modes_and_static_match_fem(case, mode_tol, static_tol):
    result = compare(case)
    errors = result["errors"]["frequency_rel"]
    for mode, tol in enumerate(mode_tol):
        assert abs(errors[mode]) <= tol, f"mode {mode + 1}: {errors[mode]:+.2e} (tol {tol:.1e})"
    # MuJoCo's static equilibrium is nonlinear (finite rotations): against the elastica.
    assert abs(result["errors"]["static_tip_deflection_rel_elastica"]) <= static_tol
    assert result["mujoco"]["static_tip_deflection_m"] < 0.0


def test_hinges_sit_at_element_midpoints():
    layout = SegmentLayout(4.0, 8)
    np.testing.assert_allclose(layout.hinge_positions_m, (np.arange(8) + 0.5) * 0.5)
    lengths = layout.segment_lengths_m
    assert lengths[0] == lengths[-1] == pytest.approx(0.25)
    assert lengths.sum() == pytest.approx(4.0)


def test_midpoint_hinges_beat_root_hinges():
    """Untuned rigid-FE chains: hinges at element midpoints vs at segment roots.

    Same N, same k = EI/h: the midpoint layout's static tip error is
    -1/(4N²); a root layout (hinges at (i-1) h) is first-order, ~3/(2N).
    """
    case = TextbookCase.default()
    beam = case.beam()
    n = 8
    layout = SegmentLayout(beam.length_m, n)
    p = beam.tip_mass_kg * 9.81
    exact = p * beam.length_m**3 / (3 * beam.bending_stiffness_n_m2)
    k = beam.bending_stiffness_n_m2 / layout.h
    mid = np.sum((beam.length_m - layout.hinge_positions_m) ** 2) * p / k
    root = np.sum((beam.length_m - np.arange(n) * layout.h) ** 2) * p / k
    err_mid, err_root = abs(mid / exact - 1), abs(root / exact - 1)
    assert err_mid == pytest.approx(1 / (4 * n * n), rel=1e-9)
    assert err_root > 10 * err_mid


def test_convergence_toward_fem_as_segments_grow():
    """Modes 4-5 are not tuning targets: their error must shrink with N."""
    fe = fem.modal_analysis(fem.assemble(TextbookCase.default().beam(), 40), n_modes=5).frequencies_hz
    worst = []
    for n in (6, 12, 24):
        model, tuning = build_cantilever(TextbookCase.default(segments=n))
        f = linear_modes(model, mujoco.MjData(model), [hinge_joint_name(i) for i in range(1, n + 1)]).frequencies_hz
        worst.append(np.max(np.abs(f[3:5] / fe[3:5] - 1)))
    assert worst[0] > worst[1] > worst[2]
    assert worst[2] < 7.5e-4  # measured 2.5e-4


def _release_from_static(case, t_end_s=4.0):
    """Static shape under gravity, then gravity switched off: free vibration."""
    model, tuning = build_cantilever(case)
    data = mujoco.MjData(model)
    names = [hinge_joint_name(i) for i in range(1, case.segments + 1)]
    solve_static_hinges(model, data, names)
    model.opt.gravity[:] = 0.0
    n = int(round(t_end_s / model.opt.timestep))
    tip = np.empty(n)
    for k in range(n):
        mujoco.mj_step(model, data)  # site positions refer to the state before the step
        tip[k] = data.site("tip").xpos[2]
    beam_model = fem.assemble(case.beam(), case.elements)
    static = fem.static_deflection(beam_model, 0.0)
    ref = fem.simulate_clamped(
        beam_model,
        t_end_s=t_end_s,
        dt_s=model.opt.timestep,
        q0=static.q,
        qd0=np.zeros_like(static.q),
        theta_rad=0.0,
        rayleigh=tuning.targets.rayleigh,
        gravity_m_s2=0.0,
    )
    m = min(n, len(ref.tip_deflection_m))
    return ref.t_s[:m], tip[:m], np.asarray(ref.tip_deflection_m[:m])


def _decay_rate(t, y):
    i = np.where((y[1:-1] > y[:-2]) & (y[1:-1] > y[2:]) & (y[1:-1] > 0))[0] + 1
    return -np.polyfit(t[i], np.log(y[i]), 1)[0]


@pytest.mark.parametrize(
    "case, nrmse_tol, decay_tol",
    [(TextbookCase.default(), 0.0045, 2e-3), (SHORT_LIGHT, 0.0075, 5e-4), (LONG_LIGHT, 0.005, 3e-3)],
    ids=["thesis", "short-light", "long-light"],
)
def test_free_vibration_matches_fem_time_simulation(case, nrmse_tol, decay_tol):
    t, mj, ref = _release_from_static(case)
    nrmse = np.sqrt(np.mean((mj - ref) ** 2) / np.mean(ref**2))
    assert nrmse < nrmse_tol, f"tip history NRMSE {nrmse:.3%}"
    # Rayleigh-damped FE vs MuJoCo: the mode-1 decay rate.
    assert _decay_rate(t, mj) == pytest.approx(_decay_rate(t, ref), rel=decay_tol)


def test_default_segments_is_a_multiple_of_three():
    # The three IMUs (1/3, 2/3, end) then sit at segment centres.
    assert DEFAULT_SEGMENTS % 3 == 0
