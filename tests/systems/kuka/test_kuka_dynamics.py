"""The plant's rigid dynamics against KU Leuven's published identified model of the KUKA 361.

The reference is :mod:`systems.kuka.identified`, the published expression of
``kuka361InvDynnf.cpp`` (not derived from the plant).  Poses are drawn with
a seed other than the fit's (:mod:`systems.kuka.studies.fit_inertia`), so this
checks the reconstruction where it was not fitted.  Measured (seed 7, 200
poses; ``docs/kuka.md``): wrist straight, the axes-1-3 block of M within
2.0 % (entry error / sqrt(M_ii M_jj)), the static torque of axis 2 within
0.72 N m (0.2 % of its 346.8 N m gravity amplitude), axis 3 within 0.016 N m;
with random wrist angles the 1-3 block within 2.5 %, axis 2's torque within
1.9 N m, axis 3's within 1.24 N m (4.2 % of 29.6 N m: the published model has
no wrist dependence), the 4-6 diagonal within 0.03 % and the 1-3 ↔ 4-6
coupling (0 in the published model) up to 2.9 %.  The same numbers are
``docs/kuka.md``'s generated table (:func:`systems.kuka.docs.dynamics_table`).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from systems.kuka import identified
from systems.kuka.params import spring_torque_nm
from systems.kuka.plant import KukaPlant
from systems.kuka.studies.fit_inertia import sample_poses


def _plant_dynamics(plant, q):
    plant.set_state(np.concatenate((q, np.zeros(6))))
    M = np.zeros((6, 6))
    mujoco.mj_fullM(plant.model, plant.data, M)
    tau = plant.data.qfrc_bias.copy()  # at rest: gravity
    tau[1] -= spring_torque_nm(plant.params, float(q[1]))  # the drive holds gravity minus the spring
    return M, tau


def _errors(wrist: bool, n: int = 200):
    plant = KukaPlant(friction=False)
    rng = np.random.default_rng(7)
    m_err = np.zeros((6, 6))
    t_err = np.zeros(6)
    for q in sample_poses(n, rng, wrist=wrist):
        M, tau = _plant_dynamics(plant, q)
        Mp = identified.mass_matrix(q)
        m_err = np.maximum(m_err, np.abs(M - Mp) / np.sqrt(np.outer(np.diag(Mp), np.diag(Mp))))
        t_err = np.maximum(t_err, np.abs(tau - identified.static_torque(q)))
    return m_err, t_err


def test_transcription_of_the_static_torque_keeps_every_term():
    """The simplified static torque equals the C code's full expression at rest (two transcriptions)."""
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.uniform(-2.5, 2.5, 6)
        assert identified.static_torque(q) == pytest.approx(identified.static_torque_from_invdyn(q), abs=1e-10)


def test_transcribed_diagonal_at_zero_is_the_issues():
    """15.7, 44.0, 8.26, 3.41, 3.26, 2.24 kg m² (issue 23, to its rounding: 15.66 is "about 15.7")."""
    assert np.diag(identified.mass_matrix(np.zeros(6))) == pytest.approx((15.7, 44.0, 8.26, 3.41, 3.26, 2.24), rel=3e-3)


def test_mass_matrix_and_gravity_of_axes_1_to_3_match_the_identified_model():
    m_err, t_err = _errors(wrist=False)
    assert m_err[:3, :3].max() < 0.05  # measured 0.020 (the issue: "within a few %")
    assert t_err[1] < 2.0 and t_err[2] < 0.1  # N m; measured 0.72, 0.016
    assert t_err[0] == 0.0  # axis 1 carries no gravity in either


def test_with_the_wrist_turned_axes_1_to_3_stay_within_a_few_percent_and_4_to_6_on_the_diagonal():
    m_err, t_err = _errors(wrist=True)
    assert m_err[:3, :3].max() < 0.06  # measured 0.025
    assert t_err[1] < 5.0 and t_err[2] < 3.0  # N m; measured 1.91, 1.24 (wrist gravity the published model lacks)
    assert np.diag(m_err)[3:].max() < 0.001  # measured 0.0003
    assert m_err[:3, 3:].max() < 0.08  # measured 0.029 (published: no coupling)


def test_plant_mass_matrix_is_positive_definite_and_includes_the_armature():
    plant = KukaPlant(friction=False)
    rng = np.random.default_rng(11)
    for q in sample_poses(20, rng, wrist=True):
        M, _ = _plant_dynamics(plant, q)
        assert np.linalg.eigvalsh(M).min() > 0.0
        arm = np.array([d.armature_kg_m2 for d in plant.params.drives])
        assert np.all(np.diag(M) > arm)
