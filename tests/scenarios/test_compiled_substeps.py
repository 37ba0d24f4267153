"""The boom plant's compiled sub-steps (:meth:`systems.boom.plant.BoomPlant.advance`) against ``step``.

The kernel is :meth:`BoomPlant.step` line by line (the compiled hydraulic
step, whose own test compares it with the Python core bit for bit, then
MuJoCo's ``mj_step2``/``mj_step1`` through the C library) followed by
:meth:`BoomPlant.truth`; so the check is equality (``==``) of the whole
state after every control period: qpos, qvel, the actuator's state,
forces and volume counters, and the truth row, on a command that sweeps
the valve range and saturates it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from scenarios.registry import SCENARIOS  # noqa: E402
from scenarios.runner import RunConfig  # noqa: E402

ACT_FIELDS = ("p_a_pa", "p_b_pa", "spool_position_v", "spool_velocity_v_per_s", "bristle_z_m", "xdot_filtered_m_s",
              "presliding_deflection_m", "force_output_n", "force_pressure_n", "force_friction_n",
              "volume_orifice_a_m3", "volume_orifice_b_m3", "volume_leakage_a_m3", "volume_leakage_b_m3",
              "volume_limit_a_m3", "volume_limit_b_m3", "supply_pressure_effective_pa", "substeps")


def _plants(scenario="valve-step", controller=None):
    config = RunConfig(scenario, controller=controller, write=False, record=False)
    return SCENARIOS[scenario].setup(config).plant, SCENARIOS[scenario].setup(config).plant


def _state(plant):
    act = plant.actuator
    return (plant.data.qpos.copy(), plant.data.qvel.copy(), plant.data.ctrl.copy(),
            tuple(getattr(act, f) for f in ACT_FIELDS))


def _command(k: int) -> tuple[float]:
    u = 12.0 * math.sin(2.0 * math.pi * k / 400.0)  # beyond ±10 V: the valve saturates
    return (u if k % 97 else -u,)


@pytest.mark.parametrize("scenario,controller", [("valve-step", None), ("measurement2", "vdc")])
def test_advance_is_n_steps_bit_for_bit(scenario, controller):
    fast, slow = _plants(scenario, controller)
    fast.start()
    slow.start()
    for k in range(600):
        cmd = _command(k)
        fast.advance(cmd, 4)
        for _ in range(4):
            slow.step(cmd)
        a, b = _state(fast), _state(slow)
        assert all(np.array_equal(x, y) for x, y in zip(a[:3], b[:3])), k
        assert a[3] == b[3], (k, [f for f, x, y in zip(ACT_FIELDS, a[3], b[3]) if x != y])
        assert fast._truth_valid and not slow._truth_valid
        assert fast.truth().tolist() == list(slow.truth()), k
    assert fast._fast is not False, "the compiled sub-steps did not run"


def test_truth_after_advance_is_the_python_truth():
    plant, _ = _plants()
    plant.start()
    for k in range(50):
        plant.advance(_command(k), 4)
    compiled = plant.truth()
    plant._truth_valid = False
    assert compiled.tolist() == list(plant.truth())


def test_a_python_step_invalidates_the_compiled_truth():
    plant, _ = _plants()
    plant.start()
    plant.advance((1.0,), 4)
    plant.step((1.0,))
    assert not plant._truth_valid
    plant.advance((1.0,), 4)
    plant.set_state(plant.get_state())
    assert not plant._truth_valid


def test_bad_command_raises_as_the_python_step():
    fast, slow = _plants()
    fast.start()
    slow.start()
    with pytest.raises(ValueError) as e_fast:
        fast.advance((math.nan,), 4)
    with pytest.raises(ValueError) as e_slow:
        slow.step((math.nan,))
    assert str(e_fast.value) == str(e_slow.value)


def test_python_hydraulics_step_one_by_one():
    """An actuator with the pure-Python core has no kernel inputs: advance() loops step()."""
    from unittest import mock

    import hydraulics.actuator as actuator

    select = actuator._select_core
    with mock.patch.object(actuator, "_select_core", lambda p, v, n_max, n_min, compiled: select(p, v, n_max, n_min,
                                                                                                  False)):
        plant, _ = _plants()
    plant.start()
    plant.advance((2.0,), 4)
    assert plant._fast is False and not plant._truth_valid


def test_digests_are_current():
    """After a change to a kernel source or to the Python step it copies: rerun this file's tests, then put
    `python -m systems.boom._substeps` into systems/boom/_substeps.py (numba's cache sees only that file's
    changes; an outdated REFERENCE_DIGEST makes the plant step from Python)."""
    from systems.boom import _substeps

    assert _substeps.SOURCES_DIGEST == _substeps._digest(_substeps.KERNEL_SOURCES)
    assert _substeps.REFERENCE_DIGEST == _substeps._digest(_substeps.REFERENCE_SOURCES)


def test_an_edited_python_step_runs_in_python(monkeypatch):
    from systems.boom import _substeps

    monkeypatch.setattr(_substeps, "REFERENCE_DIGEST", "not the sources")
    _substeps.reference_current.cache_clear()
    try:
        plant, _ = _plants()
        plant.start()
        plant.advance((1.0,), 4)
        assert plant._fast is False
    finally:
        _substeps.reference_current.cache_clear()
