"""The ball-plate contact: a static press gives the right normal forces, no penetration, no bounce.

The arm starts at rest at the working pose with the balls just touching the
level plate; the drives hold gravity (minus the spring) and press with a
vertical force F through the ball circle's centre (J_pᵀ F by ``mj_jac``, an
independent path to the contact).  By statics and the symmetry of the
equilateral ball triangle each ball carries F/3.  Measured (F = 40 N): each
ball within 1.0e-7 N of F/3 after 1 s, penetration 4.3e-9 m (peak 3.2e-7 m);
the onset step carries one impulse sample (the arm's velocity from the first
free step is stopped), after it the total rises monotonically to F
(decreases ≤ 2.3e-6 N, never above F by more than 3e-8 of it) and reaches 1 % of F in 4.5 ms: the contact's own
critical damping, no bounce.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from systems.kuka.params import KukaParams
from systems.kuka.plant import KukaPlant, hold_torques
from systems.kuka.scenarios import _place_plate, working_pose

F_N = 40.0


def _press(f_n: float, steps: int = 2000, offset_m=(0.0, 0.0)):
    q0 = working_pose()
    params = _place_plate(KukaParams(), q0, 0.0, 0.0)
    plant = KukaPlant(params, friction=False)
    tau = hold_torques(plant, q0)
    plant.reset(q0)
    plant.start()
    m, d = plant.model, plant.data
    ee = m.body("end_effector").id
    R = d.xmat[ee].reshape(3, 3)
    point = d.xpos[ee] + R @ np.array((0.0, 0.0, params.end_effector.ball_center_z_m))
    point[:2] += offset_m
    jac = np.zeros((3, 6))
    mujoco.mj_jac(m, d, jac, None, point, ee)
    currents = (tau + jac.T @ np.array((0.0, 0.0, -f_n))) / np.array([x.torque_per_amp_nm_a for x in params.drives])
    forces, penetration = [], []
    top = params.plate.top_center_m[2]
    r = params.end_effector.ball_radius_m
    for _ in range(steps):
        plant.step(currents)
        forces.append(plant.ball_normal_forces())
        penetration.append(top - min(d.geom(f"ball{b}").xpos[2] for b in (1, 2, 3)) + r)
    return plant, np.array(forces), np.array(penetration)


def test_static_press_gives_a_third_of_the_force_per_ball_without_penetration():
    plant, fn, pen = _press(F_N)
    assert fn[-1] == pytest.approx((F_N / 3,) * 3, abs=5e-7)  # measured 1.0e-7
    assert pen[-1] < 2e-8 and pen.max() < 1e-6  # m; measured 4.3e-9, 3.2e-7
    fz, mx, my = plant.contact_wrench_on_plate()  # the second path: contact frames and points
    assert fz == pytest.approx(F_N, abs=2e-7) and abs(mx) < 1e-7 and abs(my) < 1e-7  # measured 3.4e-8, 1e-8
    # the wrist sensor (sensors.Measurement): the arm holds the EE's weight up and pushes it down with F
    from systems.kuka.sensors import KukaSensors

    ee = plant.params.end_effector
    _, R = plant.end_effector_pose()
    wrench = KukaSensors(plant, np.random.default_rng(0), ideal=True).sample(1.0, plant.data).wrench_c
    assert wrench[:3] == pytest.approx(R.T @ np.array((0.0, 0.0, ee.mass_kg * 9.81 - F_N)), abs=2e-7)  # measured 3.5e-8


def test_press_onset_does_not_bounce():
    _, fn, _ = _press(F_N, steps=400)
    first = int(np.argmax(fn.sum(axis=1) > 0.0))
    assert first <= 1
    assert np.all(fn[first:] > 0.0)  # no ball ever lifts
    total = fn.sum(axis=1)[first + 1:]  # after the onset impulse sample
    assert np.diff(total).min() > -1e-5  # monotone rise (measured -2.3e-6 N)
    assert total.max() < F_N * (1 + 1e-7)  # no overshoot (measured 3.1e-8)
    settled = np.nonzero(np.abs(total - F_N) < 0.01 * F_N)[0]
    assert len(settled) and settled[0] * 0.0005 < 0.01  # s; measured 4.5 ms


def test_off_centre_press_splits_by_statics_and_gives_the_moment():
    """F at e = 10 mm along world x off the ball centre: the three forces solve the 3×3 statics, m_y = e F."""
    e = 0.010
    plant, fn, _ = _press(F_N, offset_m=(e, 0.0))
    d = plant.data
    xy = np.array([d.geom(f"ball{b}").xpos[:2] for b in (1, 2, 3)])
    c = xy.mean(axis=0)
    A = np.vstack((np.ones(3), xy[:, 0] - c[0], xy[:, 1] - c[1]))  # Σf = F, Σ x f = e F, Σ y f = 0
    expected = np.linalg.solve(A, (F_N, e * F_N, 0.0))
    assert fn[-1] == pytest.approx(expected, abs=1e-5)  # measured 1.6e-6
    fz, mx, my = plant.contact_wrench_on_plate()
    assert fz == pytest.approx(F_N, abs=3e-6)  # measured 5.2e-7
    assert my == pytest.approx(e * F_N, abs=1e-6) and abs(mx) < 1e-7  # measured 1.6e-7, 1.2e-8


def test_lift_report_measures_the_gap_of_a_ball_off_the_plate():
    """systems.kuka.studies.contact_lift.lifts at the start pose, where the scenario put the plate gap_m below the
    balls: the reported gap is that distance (mj_geomDistance against the placement's kinematics), per lifted ball."""
    import numpy as np

    from systems.kuka.params import KukaParams
    from systems.kuka.scenarios import _place_plate, working_pose
    from systems.kuka.studies.contact_lift import lifts, tipping_margin_n_m

    base = KukaParams()
    q0 = working_pose(base)
    params = _place_plate(base, q0, 0.004, 0.0)
    n = 5
    series = {"t": 0.0025 * np.arange(n), "f_z_true": np.full(n, 30.0), "f_z_ref": np.full(n, 30.0),
              **{f"q{k + 1}": np.full(n, q0[k]) for k in range(6)},
              **{f"fn_ball{b}": np.full(n, 10.0) for b in (1, 2, 3)}}
    series["fn_ball2"][3] = 0.0
    found = lifts(series, params)
    assert [(x["t_s"], x["ball"]) for x in found] == [(0.0075, 2)]
    assert abs(found[0]["gap_m"] - 0.004) < 1e-9, found[0]["gap_m"]
    assert tipping_margin_n_m(40.0, 0.0625) == 1.25
