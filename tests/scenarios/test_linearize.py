"""scenarios.linearize: the finite-difference eigenvalues against analytic ones, and the eig command."""

from __future__ import annotations

import json
import math

import mujoco
import numpy as np
import pytest

from scenarios.cli import main
from scenarios.linearize import continuous_eigen, transition_jacobian

_XML = """
<mujoco>
  <option timestep="{dt}" integrator="implicitfast" gravity="0 0 0"/>
  <worldbody>
    <body name="mass">
      <joint name="x" type="slide" axis="1 0 0" stiffness="{k}" damping="{c}"/>
      <geom type="box" size=".05 .05 .05" mass="{m}"/>
    </body>
  </worldbody>
  <actuator><motor joint="x" name="f"/></actuator>
</mujoco>
"""


class _OscillatorPlant:
    """Mass-spring-damper with an extra Python velocity feedback -b ẋ applied every step (an 'actuator law')."""

    command_names = ("f",)
    truth_names = ()

    def __init__(self, m, k, c, b, dt):
        self.model = mujoco.MjModel.from_xml_string(_XML.format(dt=dt, k=k, c=c, m=m))
        self.data = mujoco.MjData(self.model)
        self.b = b

    def start(self):
        mujoco.mj_step1(self.model, self.data)

    def step(self, command):
        self.data.ctrl[0] = command[0] - self.b * self.data.qvel[0]
        mujoco.mj_step2(self.model, self.data)
        mujoco.mj_step1(self.model, self.data)

    def get_state(self):
        return np.concatenate([self.data.qpos, self.data.qvel])

    def set_state(self, x):
        self.data.qpos[:] = x[:1]
        self.data.qvel[:] = x[1:]
        mujoco.mj_forward(self.model, self.data)


@pytest.mark.parametrize("dt, n_sub", [(2.5e-4, 8), (5e-4, 4)])
def test_oscillator_matches_the_analytic_eigenvalues(dt, n_sub):
    m, k, c, b = 2.0, 800.0, 1.0, 3.0  # ω_n = 20 rad/s, ζ = (c + b)/(2 m ω_n) = 0.05
    plant = _OscillatorPlant(m, k, c, b, dt)
    plant.start()
    jac = transition_jacobian(plant, dt * n_sub, n_sub, command=(0.0,))
    eig = continuous_eigen(jac, dt * n_sub)
    assert len(eig.modes) == 1
    mode = eig.modes[0]
    # The explicit Python damping and MuJoCo's step shift ω_n and ζ by O(ω Δt): measured
    # +6.4e-5 / +6.1e-5 relative at Δt = 0.25 ms, +1.3e-4 / +1.2e-4 at 0.5 ms.
    assert mode.omega_rad_s == pytest.approx(20.0, rel=2.5e-4 * dt / 2.5e-4)
    assert mode.zeta == pytest.approx(0.05, rel=2.5e-4 * dt / 2.5e-4)
    assert mode.f_hz == pytest.approx(mode.omega_rad_s / (2 * math.pi), rel=1e-12)


def test_closed_loop_needs_either_command_or_controller():
    plant = _OscillatorPlant(1.0, 100.0, 0.0, 0.0, 1e-3)
    with pytest.raises(ValueError, match="either command"):
        transition_jacobian(plant, 2e-3, 2)


def test_eig_json_is_sorted_oscillatory_modes(capsys):
    assert main(["eig", "cart-arm", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    modes = out["open_loop"]
    assert modes and all(set(m) == {"omega_rad_s", "f_hz", "zeta"} for m in modes)
    w = [m["omega_rad_s"] for m in modes]
    assert w == sorted(w)
    assert all(m["f_hz"] == pytest.approx(m["omega_rad_s"] / (2 * math.pi)) for m in modes)
    # Table 1 (rad/s): the first two flexible modes within 5 %
    assert w[0] == pytest.approx(4.4287, rel=0.05) and w[1] == pytest.approx(27.8106, rel=0.05)
    assert "closed_loop" not in out


def test_eig_unknown_case_is_a_one_line_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["eig", "excavator"])
    assert exc.value.code == 2
    assert "unknown eig case 'excavator'" in capsys.readouterr().err


def test_unalias_recovers_a_mode_above_the_nyquist_rate():
    """ω = 2000 rad/s sampled every 2 ms (Nyquist π/T = 1571 rad/s): ln(μ)/T folds it to 1142 rad/s; the
    branch of the one-step (0.25 ms) map's eigenvalue puts it back (error measured 1.1 % from MuJoCo's step)."""
    from scenarios.linearize import unalias

    dt, n_sub = 2.5e-4, 8
    plant = _OscillatorPlant(1.0, 2000.0**2, 20.0, 0.0, dt)
    plant.start()
    period = dt * n_sub
    folded = continuous_eigen(transition_jacobian(plant, period, n_sub, command=(0.0,)), period)
    assert abs(folded.modes[0].omega_rad_s - 2000.0) > 500.0
    ref = continuous_eigen(transition_jacobian(plant, dt, 1, command=(0.0,)), dt).eigenvalues
    lam = unalias(folded.eigenvalues, period, ref)
    assert np.max(np.abs(lam.imag)) == pytest.approx(2000.0, rel=0.02)
    # the decay rate is the period's, untouched by the branch
    np.testing.assert_allclose(lam.real, folded.eigenvalues.real, rtol=1e-12)
    with pytest.raises(ValueError, match="one eigenvalue per"):
        unalias(folded.eigenvalues, period, ref[:1])


def test_eig_segments_option_and_no_false_modes(capsys):
    """``eig cart-arm --segments 30``: at the 2 ms period the chain's modes up to 5.4e3 rad/s fold onto
    false low modes (measured on the principal branch: 80.9 rad/s between the beam's 75.9 and 148 rad/s;
    the issue found 3.76, 11.9, 133 rad/s at 20-30 segments); with the branches of the one-step map
    the open loop has one mode per hinge in the beam's order, Table 1's two first."""
    assert main(["eig", "cart-arm", "--segments", "30", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    w = [m["omega_rad_s"] for m in out["open_loop"]]
    assert len(w) == 30
    assert w[0] == pytest.approx(4.4287, rel=0.02) and w[1] == pytest.approx(27.8106, rel=0.02)
    # the beam's third and fourth modes (75.9, 148 rad/s) with nothing folded in between
    assert w[2] == pytest.approx(75.9, rel=0.01) and w[3] == pytest.approx(148.0, rel=0.01)
    with pytest.raises(SystemExit) as exc:
        main(["eig", "pendulum", "--segments", "3"])
    assert exc.value.code == 2
    assert "has no segments" in capsys.readouterr().err
