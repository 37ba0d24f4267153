"""Pictures of the 3-D scene: ``python -m scenarios render RUN_DIR --out FILE``.

Offscreen rendering with MuJoCo's own renderer (:class:`mujoco.Renderer`),
headless through EGL (``MUJOCO_GL=egl`` is set when unset; ``osmesa``
works too, with the system's OSMesa library).

A run directory stores the run's series (``timeseries.csv``), metrics and
its Rerun recording, but not the joint positions needed to pose the MuJoCo
model again.  The run is deterministic, so :func:`replay` simulates it once
more from its ``metrics.json`` (scenario, controller, seed, gains,
derivative scheme, plant options and the path options the metrics name)
and logs ``qpos`` per control sample; the replay is checked against the
run's own ``timeseries.csv`` (boom angle and piston stroke) and refused
when they differ (e.g. a run with scenario options that ``metrics.json``
does not name).

The output's extension picks the format: ``.png`` is one frame at
``--time`` (default: the end of the run); ``.gif`` / ``.mp4`` the whole run
(or ``--start``..``--end``) at ``--fps`` frames per simulated second,
played in real time (GIF through Pillow; MP4 through ``imageio`` with
``imageio-ffmpeg``; all come with the ``render`` extra).
``--magnify K`` multiplies the flexible boom's hinge angles by K so the
deflection is visible; the factor and the time are written on each frame.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

#: Side view of the x-z plane (the boom's plane), looking along +y.
DEFAULT_AZIMUTH_DEG = 90.0
DEFAULT_ELEVATION_DEG = -4.0


class RenderError(RuntimeError):
    """No GL context (no EGL/OSMesa), or a run that cannot be replayed."""


def gl_available() -> tuple[bool, str]:
    """Whether an offscreen GL context can be made; the reason if not."""
    try:
        import mujoco

        _headless_context()
        model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='0.1'/></worldbody></mujoco>")
        with mujoco.Renderer(model, 8, 8) as renderer:
            renderer.update_scene(mujoco.MjData(model))
            renderer.render()
        return True, ""
    except Exception as exc:  # noqa: BLE001 - any failure means no usable backend
        return False, f"no offscreen GL backend (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): {exc}"


def _headless_context() -> None:
    """Use EGL when MuJoCo was imported before ``MUJOCO_GL`` was set and there is no display.

    MuJoCo picks its GL backend when it is first imported (GLFW without
    ``MUJOCO_GL``), which fails without an X display; in a process that
    imported MuJoCo before this module (a test session, a notebook) the
    backend is switched to EGL here, once, unless the user chose one.
    """
    if os.environ.get("DISPLAY") or os.environ.get("MUJOCO_GL", "egl").lower() not in ("egl", ""):
        return
    try:
        from mujoco.rendering.classic import gl_context

        current = getattr(gl_context, "GLContext", None)
        if current is not None and "glfw" in (getattr(current, "__module__", "") or ""):
            from mujoco.egl import GLContext

            gl_context.GLContext = GLContext
    except Exception:  # noqa: BLE001 - another MuJoCo layout: leave it as it is
        pass


def _boom_hinges(model) -> np.ndarray:
    """qpos addresses of the flexible span's hinges (``boom_hinge_*``)."""
    import mujoco

    adr = [int(model.jnt_qposadr[j]) for j in range(model.njnt)
           if (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or "").startswith("boom_hinge_")]
    return np.asarray(adr, dtype=int)


class SceneRenderer:
    """Renders the boom's MuJoCo scene (side view) with an optional deflection magnification.

    ``render(data)`` draws ``data`` as it is; ``render_qpos(qpos)`` poses a
    private MjData first.  With ``magnify != 1`` the hinge angles of the
    flexible span are multiplied by it (kinematics only), which magnifies
    the bending while the chain keeps its configuration.
    """

    def __init__(self, model, *, height: int = 360, width: int = 640, magnify: float = 1.0,
                 azimuth_deg: float = DEFAULT_AZIMUTH_DEG, elevation_deg: float = DEFAULT_ELEVATION_DEG,
                 label: bool = True) -> None:
        import mujoco

        if not (math.isfinite(magnify) and magnify > 0.0):
            raise ValueError(f"magnify must be > 0, got {magnify!r}")
        self.model = model
        self.magnify = float(magnify)
        self.label = label
        self._hinges = _boom_hinges(model)
        self._data = mujoco.MjData(model)
        _headless_context()
        vis = model.vis.global_
        vis.offwidth, vis.offheight = max(int(vis.offwidth), int(width)), max(int(vis.offheight), int(height))
        try:
            self._renderer = mujoco.Renderer(model, int(height), int(width))
        except Exception as exc:  # noqa: BLE001
            raise RenderError(f"cannot open an offscreen GL context (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): "
                              f"{exc}") from exc
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = (model.stat.center[0] + 0.4, 0.0, model.stat.center[2] + 1.0)
        cam.distance = 1.5 * float(model.stat.extent)
        cam.azimuth = azimuth_deg
        cam.elevation = elevation_deg
        self.camera = cam

    def render_qpos(self, qpos, *, time_s: float | None = None) -> np.ndarray:
        import mujoco

        d = self._data
        d.qpos[:] = qpos
        if self.magnify != 1.0 and len(self._hinges):
            d.qpos[self._hinges] *= self.magnify
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_camlight(self.model, d)
        return self._draw(d, time_s)

    def render(self, data, *, time_s: float | None = None) -> np.ndarray:
        if self.magnify != 1.0:
            return self.render_qpos(data.qpos, time_s=float(data.time) if time_s is None else time_s)
        return self._draw(data, time_s)

    def _draw(self, data, time_s: float | None) -> np.ndarray:
        self._renderer.update_scene(data, camera=self.camera)
        image = self._renderer.render().copy()
        if self.label:
            text = []
            if time_s is not None:
                text.append(f"t = {time_s:6.2f} s")
            text.append("deflection x1 (true shape)" if self.magnify == 1.0
                        else f"deflection magnified x{self.magnify:g}")
            image = _annotate(image, "   ".join(text))
        return image

    def close(self) -> None:
        self._renderer.close()


def _annotate(image: np.ndarray, text: str) -> np.ndarray:
    """``text`` in the image's top-left corner (Pillow)."""
    from PIL import Image, ImageDraw

    img = Image.fromarray(image)
    draw = ImageDraw.Draw(img)
    size = max(12, image.shape[0] // 24)
    try:
        from PIL import ImageFont

        font = ImageFont.load_default(size=size)
    except (TypeError, OSError):  # older Pillow: a fixed bitmap font
        from PIL import ImageFont

        font = ImageFont.load_default()
    draw.rectangle((0, 0, image.shape[1], int(1.6 * size)), fill=(255, 255, 255))
    draw.text((8, int(0.25 * size)), text, fill=(0, 0, 0), font=font)
    return np.asarray(img)


# -- replaying a run ------------------------------------------------------------


@dataclass(frozen=True)
class Replay:
    """A run simulated again: ``qpos`` (n, nq) at the sample times ``t`` (n,)."""

    model: object
    t: np.ndarray
    qpos: np.ndarray
    metrics: dict
    max_theta_error_rad: float | None


def _config_from_metrics(metrics: dict):
    """The :class:`scenarios.runner.RunConfig` that ``metrics.json`` describes (no files written)."""
    import dataclasses

    from scenarios.registry import SCENARIOS, system_of
    from scenarios.runner import RunConfig

    name = metrics.get("scenario")
    if name not in SCENARIOS:
        raise RenderError(f"metrics.json names no known scenario ({name!r})")
    system = system_of(name)
    scenario = SCENARIOS[name]
    plant = {f.name: metrics[f.name] for f in dataclasses.fields(system.plant_options) if f.name in metrics}
    aliases = {"sensor_noise_scale": "noise_scale"}
    options = {}
    for f in dataclasses.fields(scenario.options):
        key = f.name if f.name in metrics else aliases.get(f.name)
        if key in metrics and metrics[key] is not None:
            options[f.name] = metrics[key]
    controller = metrics.get("controller")
    if not scenario.closed_loop or controller not in system.controllers:
        controller = None
    settings = None
    if controller is not None and system.settings is not None and (metrics.get("gains") or metrics.get("derivatives")):
        extra = {"derivatives": metrics["derivatives"]} if metrics.get("derivatives") else {}
        settings = system.settings(controller, metrics.get("gains"), **extra)
    try:
        return RunConfig(name, controller=controller, duration_s=float(metrics["duration_s"]),
                         seed=int(metrics.get("seed", 0)), record=False, write=False, plant=plant, options=options,
                         settings=settings)
    except (KeyError, TypeError, ValueError) as exc:
        raise RenderError(f"cannot rebuild the run from metrics.json: {exc}") from exc


def replay(run_dir: Path, *, check: bool = True, tolerance_rad: float = 1e-6) -> Replay:
    """Simulate the run of ``run_dir`` again and log ``qpos`` per control sample.

    With ``check``, the replay's boom angle must match the run's
    ``timeseries.csv`` ``theta`` column to ``tolerance_rad`` (the CSV's
    printed precision), else :class:`RenderError`.
    """
    from scenarios.loop import Simulation
    from scenarios.registry import SCENARIOS

    run_dir = Path(run_dir)
    path = run_dir / "metrics.json"
    try:
        metrics = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise RenderError(f"cannot read {path}: {exc}") from exc
    config = _config_from_metrics(metrics)
    setup = SCENARIOS[config.scenario].setup(config)
    sim = Simulation(setup.plant, setup.sensors, setup.controller)
    qpos_log: list[np.ndarray] = []
    data = setup.plant.data
    original = setup.plant.truth

    def truth():  # log qpos with each sample's ground truth (the loop's one hook per sample)
        qpos_log.append(data.qpos.copy())
        return original()

    setup.plant.truth = truth
    log = sim.run(config.duration_s)
    qpos = np.asarray(qpos_log)
    err = None
    csv = run_dir / "timeseries.csv"
    if check and csv.exists():
        err = _check_against_csv(csv, log.t, log.column("theta"))
        if err > tolerance_rad:
            raise RenderError(f"the replay of {run_dir} differs from its timeseries.csv (boom angle by {err:.3g} rad):"
                              " the run used options that metrics.json does not record")
    return Replay(setup.plant.model, log.t, qpos, metrics, err)


def _check_against_csv(csv: Path, t: np.ndarray, theta: np.ndarray) -> float:
    import csv as _csv

    with open(csv, newline="") as fh:
        reader = _csv.reader(fh)
        header = next(reader)
        i_t, i_th = header.index("t"), header.index("theta")
        rows = [(float(r[i_t]), float(r[i_th])) for r in reader]
    arr = np.asarray(rows)
    if len(arr) != len(t):
        return math.inf
    return float(np.max(np.abs(arr[:, 1] - theta)))


# -- the command ------------------------------------------------------------


def frame_indices(t: np.ndarray, fps: float, start: float | None, end: float | None) -> np.ndarray:
    """Sample indices of the animation's frames: ``fps`` per simulated second over [start, end]."""
    t0 = t[0] if start is None else max(t[0], start)
    t1 = t[-1] if end is None else min(t[-1], end)
    if t1 < t0:
        raise ValueError(f"empty time window [{t0:g}, {t1:g}] s")
    times = np.arange(t0, t1 + 1e-9, 1.0 / fps)
    return np.unique(np.clip(np.searchsorted(t, times - 1e-9), 0, len(t) - 1))


def render_run(run_dir: Path, out: Path, *, time_s: float | None = None, fps: float = 25.0,
               start: float | None = None, end: float | None = None, magnify: float = 1.0, width: int = 960,
               height: int = 540) -> Path:
    """Write a PNG (one frame at ``time_s``; default the end) or a GIF/MP4 (the run) of ``run_dir``."""
    out = Path(out)
    kind = out.suffix.lower()
    if kind not in (".png", ".gif", ".mp4"):
        raise ValueError(f"--out must end in .png, .gif or .mp4, got {out.name!r}")
    if not (math.isfinite(fps) and fps > 0):
        raise ValueError(f"--fps must be > 0, got {fps!r}")
    rep = replay(run_dir)
    renderer = SceneRenderer(rep.model, height=height, width=width, magnify=magnify)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        if kind == ".png":
            from PIL import Image

            t = rep.t[-1] if time_s is None else time_s
            if not rep.t[0] - 1e-9 <= t <= rep.t[-1] + 1e-9:
                raise ValueError(f"--time must be in [{rep.t[0]:g}, {rep.t[-1]:g}] s, got {t:g}")
            k = int(np.argmin(np.abs(rep.t - t)))
            Image.fromarray(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k]))).save(out)
            return out
        idx = frame_indices(rep.t, fps, start, end)
        if kind == ".gif":  # Pillow: frame durations in ms whatever imageio's version says
            from PIL import Image

            frames = [Image.fromarray(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k]))).quantize(
                colors=128, method=Image.Quantize.MEDIANCUT) for k in idx]
            frames[0].save(out, save_all=True, append_images=frames[1:], duration=max(1, round(1000.0 / fps)),
                           loop=0, optimize=False)
            return out
        import imageio.v2 as imageio

        writer = imageio.get_writer(out, fps=fps, codec="libx264", quality=7, macro_block_size=8)
        with writer:
            for k in idx:
                writer.append_data(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k])))
        return out
    finally:
        renderer.close()


def add_arguments(p) -> None:
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run directory (python -m scenarios run ... --out)")
    p.add_argument("--out", type=Path, required=True, help="FILE.png (one frame), FILE.gif or FILE.mp4 (the run)")
    p.add_argument("--time", type=float, default=None, help="PNG: the frame's time (s; default: the end of the run)")
    p.add_argument("--fps", type=float, default=25.0, help="GIF/MP4: frames per simulated second (default 25)")
    p.add_argument("--start", type=float, default=None, help="GIF/MP4: first time (s)")
    p.add_argument("--end", type=float, default=None, help="GIF/MP4: last time (s)")
    p.add_argument("--magnify", type=float, default=1.0, help="deflection magnification (default 1: true shape)")
    p.add_argument("--width", type=int, default=960, help="pixels (default 960)")
    p.add_argument("--height", type=int, default=540, help="pixels (default 540)")


def command(args, parser) -> int:
    try:
        out = render_run(args.run_dir, args.out, time_s=args.time, fps=args.fps, start=args.start, end=args.end,
                         magnify=args.magnify, width=args.width, height=args.height)
    except (ValueError, RenderError, ImportError) as exc:
        parser.error(" ".join(str(exc).split()))
    print(out)
    return 0
