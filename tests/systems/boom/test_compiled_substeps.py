"""The boom plant's compiled sub-steps (:meth:`systems.boom.plant.BoomPlant.advance`) against ``step``.

The kernel is the loop of :meth:`BoomPlant.step` around the same functions
(the actuator's :func:`hydraulics.actuator.actuator_update`, compiled, whose
own test compares it with the interpreted function bit for bit, then
MuJoCo's ``mj_step2``/``mj_step1`` through the C library) followed by
:func:`systems.boom.plant.boom_truth`, the function :meth:`BoomPlant.truth`
runs; so the check is equality (``==``) of the whole state after every
control period: qpos, qvel, the actuator's state, forces and volume
counters, and the truth row, on a command that sweeps the valve range and
saturates it.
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


def test_the_kernel_cache_is_stamped_with_every_source_compiled_in():
    """An edit to any of them (not only to _substeps.py, all numba itself checks) recompiles the kernel."""
    from pathlib import Path

    from hydraulics.compiled import kernel_sources
    from systems.boom import _substeps

    root = Path(__file__).resolve().parents[3]
    files = {str(root / f) for f in ("hydraulics/actuator.py", "hydraulics/chamber.py", "hydraulics/friction.py",
                                     "hydraulics/valve.py", "systems/boom/plant.py", "systems/boom/_substeps.py",
                                     "scenarios/mjc.py")}
    assert set(kernel_sources(_substeps._boom_substeps, (_substeps.scenarios.mjc.__file__,))) == files
    assert len(_substeps.boom_substeps._cache._cache_file._source_stamp) == 2


def test_advance_shares_the_actuator_state():
    """The kernel advances the actuator's own state vector: nothing copied in or out."""
    plant, _ = _plants()
    plant.start()
    hs = plant.actuator._hs
    plant.advance((3.0,), 4)
    assert plant.actuator._hs is hs and plant.actuator.substeps >= 1
    assert plant.actuator.p_a_pa == hs[0]
