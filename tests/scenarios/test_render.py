"""`python -m scenarios render`: frames of a run's 3-D scene (MuJoCo offscreen, EGL/OSMesa), on every system.

Each registered system (``scenarios.registry.SYSTEMS``, so a new one is
covered without an edit here) gets a short run of its first scenario; its
PNG must show the model: a frame that is neither black nor uniform, the
model's geoms (MuJoCo's segmentation) on enough pixels, spanning most of
the picture and clear of its border and the label strip.
"""

from __future__ import annotations

import json
import math
import pathlib
import re
import shutil

import numpy as np
import pytest

from scenarios import render
from scenarios.registry import SYSTEMS
from short_runs import short_run

_OK, _WHY = render.gl_available()
needs_gl = pytest.mark.skipif(not _OK, reason=_WHY or "no GL backend")

WIDTH, HEIGHT = 320, 200




@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """System name → its short run's directory (made on first use)."""
    root = tmp_path_factory.mktemp("render")
    made: dict[str, pathlib.Path] = {}

    def get(name: str) -> pathlib.Path:
        if name not in made:
            scenario = SYSTEMS[name].scenarios[0].name
            made[name] = short_run(scenario, root / name, seed=2)
        return made[name]

    return get


@pytest.fixture(scope="module")
def replays(runs):
    """System name → the :class:`scenarios.replay.Replay` of its run (made once)."""
    made: dict[str, render.Replay] = {}

    def get(name: str) -> render.Replay:
        if name not in made:
            made[name] = render.replay(runs(name))
        return made[name]

    return get


def _png(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(float)


@needs_gl
@pytest.mark.parametrize("system", list(SYSTEMS))
def test_png_shows_the_whole_model_lit_and_framed(system, runs, replays, tmp_path):
    from scenarios.cli import main

    out = tmp_path / "end.png"
    assert main(["render", str(runs(system)), "--out", str(out), "--width", str(WIDTH), "--height",
                 str(HEIGHT)]) == 0
    img = _png(out)
    assert img.shape == (HEIGHT, WIDTH, 3)
    strip = render._strip_height(HEIGHT)
    body = img[strip:]
    # neither black nor uniform
    assert body.mean() > 40.0 and body.std() > 5.0
    assert len(np.unique(body.reshape(-1, 3), axis=0)) > 20
    # the replay matched the run's CSV in every column
    rep = replays(system)
    assert rep.max_error is not None and rep.max_error < 1e-6
    assert rep.qpos.shape == (len(rep.t), rep.model.nq)
    # the same camera as the command's (framed over the run), and where the model's geoms are drawn
    renderer = render.SceneRenderer(rep.model, height=HEIGHT, width=WIDTH, camera=rep.camera)
    try:
        renderer.frame(rep.qpos)
        again = renderer.render_qpos(rep.qpos[-1], time_s=float(rep.t[-1])).astype(float)
        mask = renderer.model_mask(rep.qpos[-1])
    finally:
        renderer.close()
    assert np.abs(again - img).mean() < 1.0  # the PNG is this frame
    rows, cols = np.nonzero(mask)
    assert mask.sum() >= 150 and mask.mean() > 0.002, f"{system}: only {mask.sum()} model pixels"
    # in view: clear of the label strip and of every border
    assert rows.min() >= strip and rows.max() <= HEIGHT - 2, (system, rows.min(), rows.max())
    assert cols.min() >= 1 and cols.max() <= WIDTH - 2, (system, cols.min(), cols.max())
    # framed: the model spans most of the picture one way or the other
    span = max((rows.max() - rows.min() + 1) / (HEIGHT - strip), (cols.max() - cols.min() + 1) / WIDTH)
    assert span > 0.6, f"{system}: the model spans {span:.0%} of the picture"
    # and it stands out from what is around it
    model_colour, rest_colour = np.median(img[mask], axis=0), np.median(img[strip:][~mask[strip:]], axis=0)
    assert np.abs(model_colour - rest_colour).max() > 20.0


@needs_gl
@pytest.mark.parametrize("system", list(SYSTEMS))
def test_magnify_scales_the_sprung_joints_or_is_refused(system, runs, replays, tmp_path):
    rep = replays(system)
    sprung = render.sprung_joints(rep.model)
    if not len(sprung):
        with pytest.raises(ValueError, match="sprung"):
            render.render_run(runs(system), tmp_path / "m.png", magnify=3.0, width=64, height=48)
        return
    bent = rep.qpos[-1].copy()
    bent[sprung] = rep.model.qpos_spring[sprung] + 0.02  # a visible bend, whatever the run's deflection
    frames = []
    for k in (1.0, 5.0):
        r = render.SceneRenderer(rep.model, height=120, width=200, magnify=k, camera=rep.camera, label=False)
        try:
            r.frame(rep.qpos)
            frames.append(r.render_qpos(bent).astype(float))
        finally:
            r.close()
    assert (np.abs(frames[0] - frames[1]).max(axis=2) > 30).sum() > 20


@needs_gl
@pytest.mark.parametrize("system", list(SYSTEMS))
def test_gif_of_the_run(system, runs, tmp_path):
    import imageio.v2 as imageio
    from PIL import Image

    out = render.render_run(runs(system), tmp_path / "run.gif", fps=10, width=160, height=100)
    frames = imageio.mimread(out)
    rep_t = np.genfromtxt(runs(system) / "timeseries.csv", delimiter=",", names=True)["t"]
    assert len(frames) == len(np.arange(rep_t[0], rep_t[-1] + 1e-9, 0.1))  # 10 frames per simulated second
    with Image.open(out) as gif:
        gif.seek(1)
        assert gif.info["duration"] == 100  # ms: real time
    first = np.asarray(frames[0])[..., :3].astype(float)
    assert first[20:].std() > 5.0


@needs_gl
def test_mp4_of_the_run(runs, tmp_path):
    pytest.importorskip("imageio_ffmpeg", reason="imageio-ffmpeg is not installed (the render extra)")
    out = render.render_run(runs(next(iter(SYSTEMS))), tmp_path / "run.mp4", fps=20, width=160, height=96)
    assert out.stat().st_size > 1000


@needs_gl
@pytest.mark.parametrize("system", list(SYSTEMS))
def test_a_run_that_does_not_replay_is_refused(system, runs, tmp_path):
    other = tmp_path / "edited"
    shutil.copytree(runs(system), other)
    metrics = json.loads((other / "metrics.json").read_text())
    metrics["seed"] = 7  # not the seed the CSV was simulated with
    (other / "metrics.json").write_text(json.dumps(metrics))
    with pytest.raises(render.ReplayError, match="differs from its timeseries.csv"):
        render.replay(other)


def test_bad_output_suffix_is_a_usage_error(tmp_path, capsys):
    from scenarios.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["render", str(tmp_path), "--out", str(tmp_path / "x.jpg")])
    assert exc.value.code == 2
    assert ".png, .gif or .mp4" in capsys.readouterr().err


@pytest.mark.parametrize("axis", list(render.CAMERA_AXES))
def test_the_camera_looks_along_its_axis(axis):
    forward, up, right = render.camera_basis(*render.view_angles(axis, tilt_deg=0.0))
    assert np.allclose(forward, render.CAMERA_AXES[axis], atol=1e-12)
    assert np.isclose(np.dot(forward, up), 0.0) and np.isclose(np.linalg.norm(right), 1.0)
    tilted = render.camera_basis(*render.view_angles(axis, tilt_deg=10.0))[0]
    if axis[1] != "z":  # a horizontal view looks slightly down
        assert math.isclose(math.degrees(math.asin(-tilted[2])), 10.0)


def test_every_system_declares_a_camera_axis_the_renderer_takes():
    for system in SYSTEMS.values():
        render.view_angles(system.camera)


def test_fit_camera_keeps_every_point_in_view():
    rng = np.random.default_rng(1)
    points = rng.normal(size=(200, 3)) * (3.0, 0.2, 1.0) + (5.0, 0.0, 2.0)
    az, el = render.view_angles("+y")
    lookat, distance = render.fit_camera(points, azimuth_deg=az, elevation_deg=el, fovy_deg=45.0, aspect=1.6,
                                         margin=0.1, top_fraction=0.1)
    forward, up, right = render.camera_basis(az, el)
    eye = lookat - distance * forward
    depth = (points - eye) @ forward
    ty = math.tan(math.radians(22.5))
    x, y = (points - eye) @ right / (depth * ty * 1.6), (points - eye) @ up / (depth * ty)
    assert np.all(depth > 0) and np.all(np.abs(x) <= 0.92) and np.all((y >= -0.93) & (y <= 0.8))  # below the strip
    assert max(np.abs(x).max(), y.max() - y.min()) > 0.8  # and it is tight


@pytest.mark.parametrize("module", ["render", "framing", "replay"])
def test_the_module_names_no_system(module):
    """The word list of tests/layout/test_layering.py, on these generic modules' code (docstrings aside)."""
    path = pathlib.Path(render.__file__).with_name(f"{module}.py")
    text = re.sub(r'"""[\s\S]*?"""', "", path.read_text(encoding="utf-8"))
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines()).lower()
    for word in ("boom", "piston", "valve", "hydraulic", "cart", "arm", "theta", "tip_", "vdc", "crane", "jib"):
        assert not re.search(rf"(?<![a-z]){word}", code), f"scenarios/{module}.py names {word!r}"
    assert len(path.read_text(encoding="utf-8").splitlines()) <= 500  # the layering test's module length
