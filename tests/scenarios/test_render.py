"""`python -m scenarios render`: frames of a run's 3-D scene (MuJoCo offscreen, EGL/OSMesa)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from scenarios import render

_OK, _WHY = render.gl_available()
pytestmark = pytest.mark.skipif(not _OK, reason=_WHY or "no GL backend")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    from scenarios.runner import RunConfig, run

    out = tmp_path_factory.mktemp("render") / "m1"
    run(RunConfig("measurement1", duration_s=2.5, seed=2, out_dir=out, record=False))
    return out


def _png(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(float)


def test_png_frames_not_blank_and_the_boom_moves(run_dir, tmp_path):
    from scenarios.cli import main

    assert main(["render", str(run_dir), "--out", str(tmp_path / "a.png"), "--time", "0", "--width", "320",
                 "--height", "200"]) == 0
    assert main(["render", str(run_dir), "--out", str(tmp_path / "b.png"), "--width", "320", "--height", "200"]) == 0
    a, b = _png(tmp_path / "a.png"), _png(tmp_path / "b.png")
    assert a.shape == (200, 320, 3)
    for img in (a, b):
        body = img[40:]  # below the label strip
        assert body.std() > 5.0 and len(np.unique(body.reshape(-1, 3), axis=0)) > 20
    moved = np.abs(a[40:] - b[40:]).max(axis=2) > 30
    assert moved.sum() > 100  # the boom lifted between t = 0 and 2.5 s


def test_magnified_deflection_differs_and_is_stated(run_dir):
    rep = render.replay(run_dir)
    assert rep.max_theta_error_rad is not None and rep.max_theta_error_rad < 1e-6
    assert rep.qpos.shape == (len(rep.t), rep.model.nq)
    plain = render.SceneRenderer(rep.model, height=120, width=200, magnify=1.0, label=False)
    big = render.SceneRenderer(rep.model, height=120, width=200, magnify=5.0, label=False)
    try:
        f1, f5 = plain.render_qpos(rep.qpos[-1]), big.render_qpos(rep.qpos[-1])
    finally:
        plain.close()
        big.close()
    assert (np.abs(f1.astype(float) - f5).max(axis=2) > 30).sum() > 20


def test_gif_of_the_run(run_dir, tmp_path):
    import imageio.v2 as imageio

    out = render.render_run(run_dir, tmp_path / "run.gif", fps=4, width=160, height=100, magnify=3)
    from PIL import Image

    frames = imageio.mimread(out)
    assert len(frames) == 11  # 0 .. 2.5 s at 4 frames per simulated second
    with Image.open(out) as gif:
        gif.seek(1)
        assert gif.info["duration"] == 250  # ms: real time
    first, last = (np.asarray(f)[..., :3].astype(float) for f in (frames[0], frames[-1]))
    assert np.abs(first - last).max() > 30


def test_mp4_of_the_run(run_dir, tmp_path):
    pytest.importorskip("imageio_ffmpeg", reason="imageio-ffmpeg is not installed (the render extra)")
    out = render.render_run(run_dir, tmp_path / "run.mp4", fps=4, start=1.0, end=2.0, width=160, height=96)
    assert out.stat().st_size > 1000


def test_a_run_that_does_not_replay_is_refused(run_dir, tmp_path):
    import shutil

    other = tmp_path / "edited"
    shutil.copytree(run_dir, other)
    metrics = json.loads((other / "metrics.json").read_text())
    metrics["seed"] = 7  # not the seed the CSV was simulated with
    (other / "metrics.json").write_text(json.dumps(metrics))
    with pytest.raises(render.RenderError, match="differs from its timeseries.csv"):
        render.replay(other)


def test_bad_output_suffix_is_a_usage_error(run_dir, tmp_path, capsys):
    from scenarios.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["render", str(run_dir), "--out", str(tmp_path / "x.jpg")])
    assert exc.value.code == 2
    assert ".png, .gif or .mp4" in capsys.readouterr().err
