"""The generic pieces of the architecture: signal tables, typed options, the loop's refusals.

No system's physics here beyond a one-body MuJoCo model (and one boom setup
for the command-count check on a real plant).
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from scenarios.loop import Simulation, substeps
from scenarios.protocols import Controller, Plant, Sensors
from scenarios.signals import Signal, SignalTable
from scenarios.system import NoOptions, coerce_options
from systems.boom.options import BoomPlantOptions, FreeVibrationOptions, PathOptions, ValveStepOptions

N = 5


# ---------------------------------------------------------------- signal table


def _table() -> SignalTable:
    return SignalTable(
        (
            Signal("t", "s", "sample time", "time"),
            Signal("ref", "m", "reference", "controller", tab="Main", view="Position", entity="sig/ref"),
            Signal("a", "m", "true position", tab="Main", view="Position"),
            Signal("err", "m", "ref - a", "derived", csv=False, tab="Main", view="Error",
                   formula=lambda s: s["ref"] - s["a"]),
            Signal("u", "V", "command", "command", tab="Drive", view="Voltage"),
            Signal("opt", "N", "an optional record entry", "controller", key="k_opt", optional=True),
            Signal("vpf_*", "W", "virtual power flows", "controller", tab="Flows", view="VPFs", entity="vpf"),
            Signal("hidden_truth", "rad", "truth not in the CSV", csv=False),
            Signal("b", "m/s", "second truth, after the pattern"),
        ),
        layout=(("Drive", ("Voltage",)),),
    )


def _series(table: SignalTable, *, record: dict | None = None, truth_extra: dict | None = None) -> dict:
    t = np.arange(N) * 0.1
    truth = {"a": np.full(N, 1.0), "hidden_truth": np.zeros(N), "b": np.full(N, 2.0), **(truth_extra or {})}
    rec = {"ref": np.full(N, 1.5), "vpf_z": np.full(N, 3.0), "vpf_a": np.full(N, 4.0), "extra": np.ones(N)}
    if record is not None:
        rec = record
    return table.series(t=t, truth=truth, commands={"u": np.full(N, -1.0)}, record=rec)


def test_series_holds_the_table_then_the_truth_then_ctrl_prefixed_record():
    table = _table()
    s = _series(table, truth_extra={"loose": np.full(N, 7.0)})
    assert list(s) == ["t", "ref", "a", "u", "vpf_a", "vpf_z", "hidden_truth", "b", "err", "loose", "ctrl_extra"]
    np.testing.assert_allclose(s["t"], np.arange(N) * 0.1)
    np.testing.assert_allclose(s["u"], -1.0)
    np.testing.assert_allclose(s["ctrl_extra"], 1.0)
    assert "opt" not in s  # optional and not recorded: left out


def test_derived_signals_are_computed_from_the_series():
    s = _series(_table())
    np.testing.assert_allclose(s["err"], 0.5)


def test_missing_controller_signal_is_nan_and_optional_one_appears_when_recorded():
    table = _table()
    s = _series(table, record={})
    assert np.all(np.isnan(s["ref"])) and np.all(np.isnan(s["err"]))
    assert "opt" not in s and not any(k.startswith("vpf_") for k in s)
    s = _series(table, record={"ref": np.zeros(N), "k_opt": np.full(N, 9.0)})
    np.testing.assert_allclose(s["opt"], 9.0)  # the table's name, not the record key
    assert "k_opt" not in s and "ctrl_k_opt" not in s


def test_csv_columns_follow_the_table_with_patterns_expanded_in_place():
    table = _table()
    s = _series(table)
    assert table.csv_columns(s) == ["t", "ref", "a", "u", "vpf_a", "vpf_z", "b"]
    s = _series(table, record={"ref": np.zeros(N), "k_opt": np.ones(N), "vpf_m": np.ones(N)})
    assert table.csv_columns(s) == ["t", "ref", "a", "u", "opt", "vpf_m", "b"]
    assert table.unit("vpf_m") == "W" and table.unit("opt") == "N" and table.unit("nope") == ""


def test_plot_specs_and_figures():
    table = _table()
    assert table.plot_spec("ref").path == "sig/ref"
    assert table.plot_spec("a").path == "signals/position/a"
    assert table.plot_spec("a").label == "a [m]"
    assert table.plot_spec("vpf_a").path == "vpf/a" and table.plot_spec("vpf_a").label == "a [W]"
    assert table.plot_spec("something else").path == "other/something_else"
    assert table.plotted(_series(table)) == ["ref", "a", "err", "u", "vpf_a", "vpf_z"]
    assert table.figures() == (
        ("Drive", (("Voltage", ("signals/voltage/u",)),)),  # the layout's tab first
        ("Main", (("Position", ("sig/ref", "signals/position/a")), ("Error", ("signals/error/err",)))),
        ("Flows", (("VPFs", ("vpf/**",)),)),
    )


def test_markdown_lists_the_csv_signals_with_units():
    lines = _table().markdown().splitlines()
    assert lines[:2] == ["| column | unit | description |", "|---|---|---|"]
    assert lines[2:] == [
        "| `t` | s | sample time |",
        "| `ref` | m | reference |",
        "| `a` | m | true position |",
        "| `u` | V | command |",
        "| `opt` | N | an optional record entry |",
        "| `vpf_*` | W | virtual power flows |",
        "| `b` | m/s | second truth, after the pattern |",
    ]


def test_bad_tables_are_refused():
    with pytest.raises(ValueError, match="duplicate signal names"):
        SignalTable((Signal("a", "m", "x"), Signal("a", "m", "y")))
    with pytest.raises(ValueError, match="needs a formula"):
        Signal("d", "m", "x", "derived")
    with pytest.raises(ValueError, match="must come from the controller record"):
        Signal("p_*", "m", "x", "truth")
    with pytest.raises(ValueError, match="source must be one of"):
        Signal("a", "m", "x", "sensor")
    with pytest.raises(ValueError, match="both tab and view"):
        Signal("a", "m", "x", view="V")


def test_boom_table_gives_the_fixed_csv_columns():
    from systems.boom.signals import SIGNALS, TRUTH_NAMES

    csv = [s.name for s in SIGNALS if s.csv]
    assert csv[: csv.index("p_s") + 1] == [
        "t", "theta_ref", "theta", "tip_ref", "tip_est", "tip_true", "tip_x_world", "tip_z_world",
        "x_ref", "x", "xdot_ref", "xdot", "f_ref", "f", "u", "p_a", "p_b", "p_s",
    ]  # fmt: skip
    assert "t" not in TRUTH_NAMES and "u" not in TRUTH_NAMES
    assert SIGNALS.names("command") == ("u",)


# ---------------------------------------------------------------- options


def test_coerce_options_defaults_instances_and_mappings():
    assert coerce_options(PathOptions, None, what="option") == PathOptions()
    opts = PathOptions(transition_s=5.0)
    assert coerce_options(PathOptions, opts, what="option") is opts
    assert coerce_options(ValveStepOptions, {"u_v": 2.0}, what="option") == ValveStepOptions(u_v=2.0)
    assert coerce_options(NoOptions, {}, what="option") == NoOptions()


def test_coerce_options_refuses_an_unknown_key_naming_it_and_the_known_ones():
    with pytest.raises(ValueError) as err:
        coerce_options(PathOptions, {"noise_scale": 2.0, "transition_s": 4.0}, what="option of measurement1")
    msg = str(err.value)
    assert msg == ("unknown option of measurement1 'noise_scale'; known: transition_s, sensor_noise_scale, "
                   "path_order, governor, governor_margin, sine_amplitude_deg, sine_frequency_hz, sine_start_s")
    with pytest.raises(ValueError, match="unknown plant option 'x'; known: none"):
        coerce_options(NoOptions, {"x": 1}, what="plant option")
    with pytest.raises(ValueError, match="must be a PathOptions or a mapping"):
        coerce_options(PathOptions, 3.0, what="option")


def test_option_values_are_validated_by_the_dataclass():
    with pytest.raises(ValueError, match="segments must be an integer"):
        coerce_options(BoomPlantOptions, {"segments": 1}, what="plant option")
    with pytest.raises(ValueError, match="tip_mass_kg"):
        BoomPlantOptions(tip_mass_kg=-1.0)
    with pytest.raises(ValueError, match="x0_m"):
        FreeVibrationOptions(x0_m=0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        PathOptions().transition_s = 1.0  # type: ignore[misc]


def test_run_config_coerces_and_refuses_options():
    from scenarios.runner import RunConfig

    config = RunConfig("measurement1", write=False, plant={"segments": 6}, options={"sensor_noise_scale": 2.0})
    assert config.plant == BoomPlantOptions(segments=6)
    assert config.options == PathOptions(sensor_noise_scale=2.0)
    with pytest.raises(ValueError, match="'noise_scale'"):
        RunConfig("measurement1", write=False, options={"noise_scale": 2.0})
    with pytest.raises(ValueError, match="'segmnts'"):
        RunConfig("measurement1", write=False, plant={"segmnts": 6})


# ---------------------------------------------------------------- the loop


def test_substeps_are_whole_physics_steps():
    assert substeps(0.002, 0.0005) == 4
    assert substeps(0.002, 0.002) == 1
    assert substeps(0.003, 0.001) == 3  # 0.003 / 0.001 is not exactly 3 in floating point
    for period in (0.0021, 0.0001, 0.0):
        with pytest.raises(ValueError, match="whole number of physics steps"):
            substeps(period, 0.0005)


_XML = """
<mujoco>
  <option timestep="0.001"/>
  <worldbody>
    <body name="cart"><joint name="slide" type="slide" axis="1 0 0"/><geom type="box" size="0.1 0.1 0.1"/></body>
  </worldbody>
  <actuator><motor name="m0" joint="slide"/><motor name="m1" joint="slide"/></actuator>
</mujoco>
"""


class _TwoMotorPlant:
    """A minimal :class:`scenarios.protocols.Plant`: one slide joint, two motors."""

    command_names = ("v0", "v1")
    truth_names = ("x",)

    def __init__(self) -> None:
        self.model = mujoco.MjModel.from_xml_string(_XML)
        self.data = mujoco.MjData(self.model)

    def start(self) -> None:
        mujoco.mj_step1(self.model, self.data)

    def step(self, command) -> None:
        self.data.ctrl[:] = command
        mujoco.mj_step2(self.model, self.data)
        mujoco.mj_step1(self.model, self.data)

    def truth(self) -> tuple[float, ...]:
        return (float(self.data.qpos[0]),)

    def check(self, t_s: float) -> None:
        if not np.all(np.isfinite(self.data.qpos)):
            raise FloatingPointError(f"diverged at t={t_s:.4f} s")


class _Sensors:
    def sample(self, t_s, data):
        return float(data.qpos[0])


class _Fixed:
    """A controller returning a fixed command tuple."""

    sample_time_s = 0.002

    def __init__(self, command) -> None:
        self.command = tuple(command)

    def reset(self, meas) -> None:
        pass

    def step(self, t_s, meas):
        return self.command

    @property
    def record(self) -> dict:
        return {"x_seen": 0.0}


def test_the_fakes_satisfy_the_protocols():
    assert isinstance(_TwoMotorPlant(), Plant)
    assert isinstance(_Sensors(), Sensors)
    assert isinstance(_Fixed((0.0, 0.0)), Controller)


def test_loop_runs_a_plant_with_two_commands():
    log = Simulation(_TwoMotorPlant(), _Sensors(), _Fixed((1.0, 0.5))).run(0.01)
    assert log.command_names == ("v0", "v1") and log.truth_names == ("x",)
    assert log.commands.shape == (6, 2) and np.all(log.commands == [1.0, 0.5])
    np.testing.assert_allclose(log.column("t"), np.arange(6) * 0.002, atol=1e-12)
    assert log.column("v1")[0] == 0.5 and log.column("x")[-1] > 0.0
    assert set(log.controller) == {"x_seen"}
    with pytest.raises(KeyError, match="no logged column 'nope'"):
        log.column("nope")


@pytest.mark.parametrize("command", [(1.0,), (1.0, 0.0, 0.0), ()], ids=["too few", "too many", "none"])
def test_loop_refuses_the_wrong_number_of_commands(command):
    sim = Simulation(_TwoMotorPlant(), _Sensors(), _Fixed(command))
    with pytest.raises(FloatingPointError, match=r"expected 2 finite values \('v0', 'v1'\)") as err:
        sim.run(0.01)
    assert "t=0.0000 s" in str(err.value) and repr(command) in str(err.value)


def test_loop_refuses_a_non_finite_command():
    with pytest.raises(FloatingPointError, match="expected 2 finite values"):
        Simulation(_TwoMotorPlant(), _Sensors(), _Fixed((0.0, float("nan")))).run(0.01)


def test_boom_loop_refuses_two_commands_for_its_one_valve():
    from scenarios.registry import SCENARIOS
    from scenarios.runner import RunConfig

    setup = SCENARIOS["valve-step"].setup(RunConfig("valve-step", write=False, record=False))
    assert isinstance(setup.plant, Plant) and setup.plant.command_names == ("u",)
    with pytest.raises(FloatingPointError, match=r"expected 1 finite values \('u',\)"):
        Simulation(setup.plant, setup.sensors, _Fixed((0.0, 0.0))).run(0.01)


def test_loop_refuses_a_control_period_that_is_not_whole_physics_steps():
    controller = _Fixed((0.0, 0.0))
    controller.sample_time_s = 0.0015
    with pytest.raises(ValueError, match="whole number of physics steps"):
        Simulation(_TwoMotorPlant(), _Sensors(), controller)
