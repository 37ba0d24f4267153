"""Headless Rerun recordings (scenarios.recording): written, re-read, checked."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pyarrow as pa
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from systems.boom.model import BOOM_PIVOT, PISTON_STROKE, build_plant
from scenarios import recording
from scenarios.loop import SimulationLog
from scenarios.recording import TIMELINE, body_entity_path, plot_series
from scenarios.recording import write_recording as _write_recording
from systems.boom import SYSTEM
from systems.boom.scene import tip_arc_to_xz, xz_to_world
from systems.boom.signals import BODY_ENTITIES, BODY_PATTERNS, SIGNALS, TRUTH_NAMES


DT = 0.002
N = 101  # 0.2 s at the 2 ms control rate
VPFS = ("vpf_b11", "vpf_t1", "vpf_actuator")


def write_recording(path, **kwargs):
    """:func:`scenarios.recording.write_recording` with the boom's table, bodies and scene."""
    kwargs.setdefault("table", SIGNALS)
    kwargs.setdefault("body_entities", BODY_ENTITIES)
    kwargs.setdefault("body_patterns", BODY_PATTERNS)
    kwargs.setdefault("camera", SYSTEM.camera)
    kwargs.setdefault("scene_name", SYSTEM.scene_name)
    return _write_recording(path, **kwargs)


def _tip_points(ref_xz, est_xz) -> dict:
    return {"world/tip/ref": xz_to_world(ref_xz), "world/tip/estimate": xz_to_world(est_xz)}


@pytest.fixture(scope="module")
def plant():
    return build_plant()


def _synthetic_log(plant, *, closed_loop: bool = True, with_poses: bool = True) -> SimulationLog:
    """A 0.2 s run: the boom swings and the piston strokes; poses from MuJoCo kinematics."""
    model = plant.model
    data = mujoco.MjData(model)
    data.qpos[:] = plant.rest_qpos
    th_adr = model.jnt_qposadr[model.joint(BOOM_PIVOT).id]
    x_adr = model.jnt_qposadr[model.joint(PISTON_STROKE).id]
    th0 = data.qpos[th_adr]
    t = np.arange(N) * DT
    truth = np.zeros((N, len(TRUTH_NAMES)))
    commands = np.zeros((N, 1))
    poses = np.empty((N, model.nbody, 7))
    col = {name: i for i, name in enumerate(TRUTH_NAMES)}
    for k, tk in enumerate(t):
        data.qpos[th_adr] = th0 + 0.2 * math.sin(10.0 * tk)
        data.qpos[x_adr] = 0.05 + 0.04 * math.sin(10.0 * tk)
        mujoco.mj_kinematics(model, data)
        poses[k, :, :3] = data.xpos
        poses[k, :, 3:] = data.xquat
    truth[:, col["theta"]] = th0 + 0.2 * np.sin(10.0 * t)
    truth[:, col["tip_true"]] = 4.5 * truth[:, col["theta"]] - 0.05
    truth[:, col["x"]] = 0.05 + 0.04 * np.sin(10.0 * t)
    truth[:, col["xdot"]] = 0.4 * np.cos(10.0 * t)
    truth[:, col["f"]] = 2.0e4 + 1.0e3 * np.sin(3.0 * t)
    commands[:, 0] = np.clip(5.0 * np.sin(20.0 * t), -10, 10)
    truth[:, col["p_a"]] = 1.0e7
    truth[:, col["p_b"]] = 2.0e6
    truth[:, col["p_s"]] = 1.4e7
    controller: dict[str, np.ndarray] = {}
    if closed_loop:
        controller = {
            "theta_ref": truth[:, col["theta"]] + 0.01,
            "tip_ref": truth[:, col["tip_true"]] + 0.02,
            "tip_est": truth[:, col["tip_true"]] + 0.005,
            "x_ref": truth[:, col["x"]],
            "xdot_ref": truth[:, col["xdot"]],
            "f_ref": truth[:, col["f"]] * 1.1,
            "u": commands[:, 0],  # a controller name that is not plotted by default
            "friction_z": np.zeros(N),
        }
        for name in VPFS:
            controller[name] = np.full(N, 1.5)
        controller["vpf_t1"][:3] = np.nan  # not recorded at the start: those samples are dropped
    return SimulationLog(
        t=t,
        truth=truth,
        truth_names=TRUTH_NAMES,
        commands=commands,
        command_names=("u",),
        measurements=[],
        controller=controller,
        poses=poses if with_poses else None,
        control_period_s=DT,
        timestep_s=plant.model.opt.timestep,
    )


def _chunks(path, entity: str):
    return [ch for ch in RrdReader(path).store().stream() if ch.entity_path == entity]


def _column(path, entity: str, component: str) -> list:
    values = []
    for ch in _chunks(path, entity):
        rb = ch.to_record_batch()
        if component in rb.schema.names:
            values.extend(rb.column(component).to_pylist())
    return values


def _times(path, entity: str) -> np.ndarray:
    out = []
    for ch in _chunks(path, entity):
        rb = ch.to_record_batch()
        if TIMELINE in rb.schema.names:
            out.append(rb.column(TIMELINE).cast(pa.int64()).to_numpy())
    return np.concatenate(out) * 1e-9 if out else np.empty(0)


def _tip_xz(plant, log):
    base = plant.model.body("base").id
    pivot = log.poses[:, base, [0, 2]]
    length = plant.config.boom.total_length_m
    ref = tip_arc_to_xz(log.controller["theta_ref"], log.controller["tip_ref"], length_m=length, pivot_xz=pivot)
    est = tip_arc_to_xz(log.column("theta"), log.controller["tip_est"], length_m=length, pivot_xz=pivot)
    return ref, est


@pytest.fixture(scope="module")
def closed_loop_rrd(plant, tmp_path_factory):
    log = _synthetic_log(plant)
    ref, est = _tip_xz(plant, log)
    path = tmp_path_factory.mktemp("rec") / "run.rrd"
    out = write_recording(
        path,
        model=plant.model,
        log=log,
        series={"my_signal": np.linspace(0.0, 1.0, N)},
        recording_name="synthetic closed loop",
        points=_tip_points(ref, est),
        recording_id="test-run",
    )
    assert out == path
    return path, log


def test_entity_tree(plant, closed_loop_rrd):
    path, _ = closed_loop_rrd
    reader = RrdReader(path)
    (entry,) = reader.recordings()
    assert entry.application_id == "flexboom" and entry.recording_id == "test-run"
    schema = reader.store().schema()
    entities = set(schema.entity_paths())
    n_seg = plant.config.segments
    expected_3d = {
        "/world", "/world/floor", "/world/base", "/world/base/column", "/world/base/lug",
        "/world/boom/link", "/world/boom/link/root", "/world/cylinder", "/world/cylinder/barrel",
        "/world/piston", "/world/piston/rod", "/world/tip_load", "/world/tip_load/box",
        "/world/tip/ref", "/world/tip/estimate",
    } | {f"/world/boom/segment_{i}" for i in range(n_seg + 1)} | {
        f"/world/boom/segment_{i}/box" for i in range(n_seg + 1)
    }  # fmt: skip
    assert expected_3d <= entities
    # optional rows (e.g. theta_gov) appear only when the controller records them
    expected_signals = {"/" + SIGNALS.plot_spec(s.name).path for s in SIGNALS
                        if s.view and not s.is_pattern and not s.optional}
    expected_signals |= {"/vpf/b11", "/vpf/t1", "/vpf/actuator", "/other/my_signal"}
    assert expected_signals <= entities
    # Controller names outside the table are not plotted unless asked for.
    assert not any("friction_z" in e for e in entities)

    comps = {(c.entity_path, c.component) for c in schema.component_columns()}
    for entity in ("/world/boom/segment_3", "/world/piston", "/world/tip_load"):
        assert (entity, "Transform3D:translation") in comps
        assert (entity, "Transform3D:quaternion") in comps
    assert ("/world/boom/segment_3/box", "Boxes3D:half_sizes") in comps
    assert ("/world/boom/segment_3/box", "Boxes3D:colors") in comps
    assert ("/world/piston/rod", "Capsules3D:radii") in comps
    assert ("/world/cylinder/barrel", "Capsules3D:lengths") in comps
    assert ("/world/tip/ref", "Points3D:positions") in comps
    assert ("/signals/boom_angle/ref", "Scalars:scalars") in comps
    assert ("/signals/boom_angle/ref", "SeriesLines:names") in comps
    assert [c.name for c in schema.index_columns()] == [TIMELINE]


def test_time_spans_the_run_and_values(plant, closed_loop_rrd):
    path, log = closed_loop_rrd
    t = log.column("t")
    for entity in ("/signals/boom_angle/measured", "/world/boom/segment_3", "/world/tip/estimate", "/hydraulics/p_a"):
        times = _times(path, entity)
        assert len(times) == N, entity
        np.testing.assert_allclose([times.min(), times.max()], [t[0], t[-1]], atol=1e-9)
    # The fixed base has one static pose, not a column.
    assert len(_times(path, "/world/base")) == 0
    assert _column(path, "/world/base", "Transform3D:translation")
    # Units: degrees, kN, bar, mm; errors derived; NaN samples dropped.
    theta = np.concatenate(_column(path, "/signals/boom_angle/measured", "Scalars:scalars"))
    np.testing.assert_allclose(theta, np.degrees(log.column("theta")), rtol=1e-12)
    err = np.concatenate(_column(path, "/signals/boom_angle/error", "Scalars:scalars"))
    np.testing.assert_allclose(err, np.degrees(0.01), rtol=1e-9)
    tip_err = np.concatenate(_column(path, "/signals/tip/error", "Scalars:scalars"))
    np.testing.assert_allclose(tip_err, 15.0, rtol=1e-9)  # tip_ref - tip_est = 0.015 m
    force = np.concatenate(_column(path, "/signals/piston_force/measured", "Scalars:scalars"))
    np.testing.assert_allclose(force, log.column("f") * 1e-3)
    p_a = np.concatenate(_column(path, "/hydraulics/p_a", "Scalars:scalars"))
    np.testing.assert_allclose(p_a, 100.0)
    vpf_times = _times(path, "/vpf/t1")
    assert len(vpf_times) == N - 3 and vpf_times.min() == pytest.approx(3 * DT)
    names = _column(path, "/signals/boom_angle/ref", "SeriesLines:names")
    assert names == [["ref [deg]"]]


def test_geometry_matches_mujoco(plant, closed_loop_rrd):
    """Rerun's composed geom poses (body transform ∘ instance pose) equal MuJoCo's geom_xpos."""
    path, log = closed_loop_rrd
    model = plant.model
    k = 57
    data = mujoco.MjData(model)
    data.qpos[:] = plant.rest_qpos
    th_adr = model.jnt_qposadr[model.joint(BOOM_PIVOT).id]
    x_adr = model.jnt_qposadr[model.joint(PISTON_STROKE).id]
    data.qpos[th_adr] += 0.2 * math.sin(10.0 * k * DT)
    data.qpos[x_adr] = 0.05 + 0.04 * math.sin(10.0 * k * DT)
    mujoco.mj_kinematics(model, data)

    def body_pose(entity):
        trans = _column(path, entity, "Transform3D:translation")
        quat = _column(path, entity, "Transform3D:quaternion")
        idx = k if len(trans) > 1 else 0
        return np.array(trans[idx][0]), np.array(quat[idx][0])  # quat xyzw

    def rotate(q_xyzw, v):
        q = np.array([q_xyzw[3], *q_xyzw[:3]])
        out = np.empty(3)
        mujoco.mju_rotVecQuat(out, np.asarray(v, dtype=float), q)
        return out

    for gname, entity, kind in (
        ("boom_seg_4_geom", "/world/boom/segment_4/box", "box"),
        ("tip_load_geom", "/world/tip_load/box", "box"),
        ("piston_rod", "/world/piston/rod", "capsule"),
        ("cylinder_barrel", "/world/cylinder/barrel", "capsule"),
        ("base_lug", "/world/base/lug", "capsule"),
    ):
        g = model.geom(gname).id
        body = "/" + body_entity_path(model, int(model.geom_bodyid[g]), body_entities=BODY_ENTITIES,
                                      body_patterns=BODY_PATTERNS)
        pos, quat = body_pose(body)
        if kind == "box":
            local = np.array(_column(path, entity, "Boxes3D:centers")[0][0])
            np.testing.assert_allclose(_column(path, entity, "Boxes3D:half_sizes")[0][0], model.geom_size[g], rtol=1e-6)
        else:
            start = np.array(_column(path, entity, "Capsules3D:translations")[0][0])
            gq = np.array(_column(path, entity, "Capsules3D:quaternions")[0][0])
            length = _column(path, entity, "Capsules3D:lengths")[0][0]
            local = start + rotate(gq, [0.0, 0.0, 0.5 * length])  # capsule centre in the body frame
            assert length == pytest.approx(2.0 * model.geom_size[g][1], rel=1e-6)
        world = pos + rotate(quat, local)
        np.testing.assert_allclose(world, data.geom_xpos[g], atol=1e-5, err_msg=gname)
    color = _column(path, "/world/tip_load/box", "Boxes3D:colors")[0][0]
    rgba = np.round(model.geom_rgba[model.geom("tip_load_geom").id] * 255).astype(int)
    assert color == int.from_bytes(bytes(rgba.tolist()), "big")  # Rerun packs RGBA as 0xRRGGBBAA


def test_tip_points(plant, closed_loop_rrd):
    path, log = closed_loop_rrd
    ref, _ = _tip_xz(plant, log)
    pos = np.array([row[0] for row in _column(path, "/world/tip/ref", "Points3D:positions")])
    np.testing.assert_allclose(pos[:, [0, 2]], ref, atol=1e-6)
    assert np.all(pos[:, 1] == 0.0)


def test_tip_arc_to_xz_matches_plant(plant):
    """The arc convention is the loop's (tip_true = L θ + w, w normal to the rigid boom)."""
    model = plant.model
    data = plant.make_data()
    theta = float(data.qpos[model.jnt_qposadr[model.joint(BOOM_PIVOT).id]])
    tip, pivot = data.site("tip").xpos, data.site("pivot").xpos
    dx, dz = tip[0] - pivot[0], tip[2] - pivot[2]
    c, s = math.cos(theta), math.sin(theta)
    w = -s * dx + c * dz
    length = plant.config.boom.total_length_m
    xz = tip_arc_to_xz(np.array([theta]), np.array([length * theta + w]), length_m=length, pivot_xz=pivot[[0, 2]])
    # Exactly the point at L along the rigid boom, offset by w normal to it ...
    expected = pivot[[0, 2]] + length * np.array([c, s]) + w * np.array([-s, c])
    np.testing.assert_allclose(xz[0], expected, atol=1e-12)
    # ... which is the true tip up to the axial shortening the arc drops (mm).
    assert np.linalg.norm(xz[0] - tip[[0, 2]]) < 0.01
    # One pivot per sample broadcasts too.
    pivots = np.tile(pivot[[0, 2]], (2, 1))
    two = tip_arc_to_xz(np.full(2, theta), np.full(2, length * theta + w), length_m=length, pivot_xz=pivots)
    np.testing.assert_allclose(two, np.tile(xz, (2, 1)))


def test_blueprint_is_sent(closed_loop_rrd):
    path, _ = closed_loop_rrd
    reader = RrdReader(path)
    (bp,) = reader.blueprints()
    names = []
    for ch in reader.store(store=bp).stream():
        rb = ch.to_record_batch()
        for col in ("ViewBlueprint:display_name", "ContainerBlueprint:display_name"):
            if col in rb.schema.names:
                names.extend(v[0] for v in rb.column(col).to_pylist())
    for expected in (
        "Boom (x-z plane)", "Fig. 7.1 angle & tip", "Fig. 7.2 piston", "Fig. 7.3 force & valve",
        "Boom angle [deg]", "Tip position [m]", "Piston velocity [m/s]", "Piston position [m]",
        "Piston force [kN]", "Valve voltage [V]", "Pressures [bar]", "VPFs [W]", "Other",
    ):  # fmt: skip
        assert expected in names


def test_open_loop_skips_absent_series(plant, tmp_path):
    log = _synthetic_log(plant, closed_loop=False, with_poses=False)
    path = write_recording(
        tmp_path / "open.rrd", model=plant.model, log=log, recording_name="open loop", blueprint=False
    )
    reader = RrdReader(path)
    assert reader.blueprints() == []
    entities = set(reader.store().schema().entity_paths())
    assert "/signals/boom_angle/measured" in entities and "/signals/valve/voltage" in entities
    signals = [e for e in entities if e.startswith("/signals")]
    assert not any(e.endswith(("/ref", "/required", "/error", "/estimate")) for e in signals)
    assert not any(e.startswith(("/vpf", "/world/tip/")) for e in entities)
    # No poses: the bodies stand still at the rest keyframe (static transforms).
    assert len(_times(path, "/world/boom/segment_3")) == 0
    assert _column(path, "/world/boom/segment_3", "Transform3D:translation")
    # The plotted series with data (the table gives the controller's an all-NaN "not recorded").
    plotted = plot_series(SIGNALS, SIGNALS.series_from_log(log))
    with_data = {name for name, values in plotted.items() if np.isfinite(values).any()}
    assert with_data == {"theta", "tip_true", "x", "xdot", "f", "u", "p_a", "p_b", "p_s"}


def test_series_override_and_removal(plant, tmp_path):
    log = _synthetic_log(plant)
    path = write_recording(
        tmp_path / "o.rrd",
        model=plant.model,
        log=log,
        series={"theta": np.zeros(N), "tip_true": None},
        recording_name="override",
        blueprint=False,
    )
    entities = set(RrdReader(path).store().schema().entity_paths())
    assert "/signals/tip/true" not in entities
    np.testing.assert_allclose(np.concatenate(_column(path, "/signals/boom_angle/measured", "Scalars:scalars")), 0.0)


def test_without_log(plant, tmp_path):
    t = np.arange(11) * 0.01
    path = write_recording(
        tmp_path / "bare.rrd", model=plant.model, t=t, series={"u": np.ones(11)}, recording_name="bare"
    )
    times = _times(path, "/signals/valve/voltage")
    np.testing.assert_allclose([times.min(), times.max()], [0.0, 0.1], atol=1e-9)


def _leftovers(directory):
    return sorted(p.name for p in directory.iterdir())


def test_failing_write_leaves_nothing(plant, tmp_path, monkeypatch):
    log = _synthetic_log(plant)
    target = tmp_path / "fail.rrd"

    def boom(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(recording, "_log_points", boom)  # fails mid-write, after the scene
    ref, est = _tip_xz(plant, log)
    with pytest.raises(RuntimeError, match="disk on fire"):
        write_recording(target, model=plant.model, log=log, recording_name="x", points=_tip_points(ref, est))
    assert _leftovers(tmp_path) == []

    # An existing recording survives a failed rewrite untouched.
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError):
        write_recording(target, model=plant.model, log=log, recording_name="x", points=_tip_points(ref, est))
    assert _leftovers(tmp_path) == ["fail.rrd"] and target.read_bytes() == b"old"


def test_bad_input_is_refused_before_writing(plant, tmp_path):
    log = _synthetic_log(plant)
    strict_before = rr.strict_mode()
    with pytest.raises(ValueError, match="series 'u'"):
        write_recording(tmp_path / "a.rrd", model=plant.model, log=log, series={"u": np.ones(3)}, recording_name="x")
    with pytest.raises(ValueError, match="world/tip/ref"):
        write_recording(tmp_path / "a.rrd", model=plant.model, log=log, points={"world/tip/ref": np.ones((N, 2))},
                        recording_name="x")
    with pytest.raises(ValueError, match="non-decreasing"):
        write_recording(tmp_path / "a.rrd", model=plant.model, t=np.array([0.0, 1.0, 0.5]), recording_name="x")
    with pytest.raises(ValueError, match="t is required"):
        write_recording(tmp_path / "a.rrd", model=plant.model, recording_name="x")
    with pytest.raises(FileNotFoundError):
        write_recording(tmp_path / "missing" / "a.rrd", model=plant.model, log=log, recording_name="x")
    assert _leftovers(tmp_path) == []
    assert rr.strict_mode() == strict_before  # strict mode was local to the write


def test_long_recording_keeps_every_sample(plant, tmp_path):
    """40 s at 500 Hz with every body animated (how long writing takes is reported by
    ``python -m scenarios bench``, row "recording": ~0.15 s for 41 s, not asserted)."""
    n = 20001
    model = plant.model
    t = np.arange(n) * DT
    base = _synthetic_log(plant).poses
    poses = np.repeat(base, n // N + 1, axis=0)[:n]
    rng = np.random.default_rng(0)
    truth = rng.normal(size=(n, len(TRUTH_NAMES)))
    commands = rng.normal(size=(n, 1))
    names = ("theta_ref", "tip_ref", "tip_est", "x_ref", "xdot_ref", "f_ref", *VPFS)
    controller = {name: rng.normal(size=n) for name in names}
    log = SimulationLog(
        t=t, truth=truth, truth_names=TRUTH_NAMES, commands=commands, command_names=("u",), measurements=[],
        controller=controller, poses=poses, control_period_s=DT, timestep_s=5e-4,
    )
    xz = rng.normal(size=(n, 2))
    write_recording(tmp_path / "long.rrd", model=model, log=log, recording_name="long", points=_tip_points(xz, xz))
    times = _times(tmp_path / "long.rrd", "/world/boom/segment_9")
    assert len(times) == n and times.max() == pytest.approx(40.0)
