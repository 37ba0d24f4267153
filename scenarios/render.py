"""Pictures of the 3-D scene: ``python -m scenarios render RUN_DIR --out FILE``.

Offscreen rendering with MuJoCo's own renderer (:class:`mujoco.Renderer`),
headless through EGL (``MUJOCO_GL=egl`` is set when unset; ``osmesa``
works too, with the system's OSMesa library).  Nothing here knows a
system: the model, the camera axis and the run's options come from the
run's ``metrics.json`` and the :class:`scenarios.system.System` it names.

The run
    :func:`scenarios.replay.replay` simulates the run again from its
    ``metrics.json`` and logs ``qpos`` per control sample, checked against
    every column of its ``timeseries.csv``.

The camera
    It looks along the system's declared ``camera`` axis (``+y``: a side
    view of the x-z plane, tilted :data:`DEFAULT_TILT_DEG` down; ``-z``: a
    top view of the x-y plane; any of ``±x``, ``±y``, ``±z``) and is framed
    from the model itself (:mod:`scenarios.framing`): the bounding box of
    every visible geom (planes left out) over the frames drawn, with a margin, below the label strip.
    A model without lights is lit by a brighter headlight and a directional light from above
    (:data:`HEADLIGHT`, :data:`TOP_LIGHT`); a backdrop stands for the sky (:data:`BACKDROP_RGBA`).

Output
    The output's extension picks the format: ``.png`` is one frame at
    ``--time`` (default: the end of the run); ``.gif`` / ``.mp4`` the whole run (or ``--start``..``--end``)
    at ``--fps`` frames per simulated second, played in real time (GIF through Pillow; MP4 through
    ``imageio`` with ``imageio-ffmpeg``; all come with the ``render`` extra).  ``--magnify K`` multiplies
    the deflection of the model's sprung joints (hinges and slides with a stiffness: the flexible links'
    elastic hinges) from their spring reference by K, so the bending is
    visible; the factor and the time are written on each frame.  The file is written beside its target
    and renamed into place (:func:`scenarios.output.file_beside`); an option of the other kind is refused.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import numpy as np

from scenarios.framing import (  # noqa: F401  (CAMERA_AXES, fit_camera, ...: importable from here too)
    BOX_CORNERS,
    CAMERA_AXES,
    DEFAULT_TILT_DEG,
    camera_basis,
    fit_camera,
    geom_corners,
    sprung_joints,
    view_angles,
    visible_geoms,
)
from scenarios.replay import Replay, ReplayError, csv_difference, replay  # noqa: F401

os.environ.setdefault("MUJOCO_GL", "egl")

#: Headlight (ambient, diffuse, specular) of a model that declares no light.
HEADLIGHT = (0.3, 0.5, 0.1)
#: Directional light from above (diffuse, specular) added to the scene of a model that declares no light.
TOP_LIGHT = (0.3, 0.1)
#: Colour (RGBA) of the backdrop drawn behind the framed model (None: MuJoCo's black).
BACKDROP_RGBA = (0.78, 0.82, 0.88, 1.0)
#: Its emission (added to the lights, so that it reads as a light sky).
BACKDROP_EMISSION = 0.25
#: Most poses the camera's bounding box is taken over (evenly spread over the frames drawn).
FRAME_SAMPLES = 256


class RenderError(RuntimeError):
    """No GL context (no EGL/OSMesa)."""


def gl_available() -> tuple[bool, str]:
    """Whether an offscreen GL context can be made.

    Returns
    -------
    ok : bool
    reason : str
        Why not (empty when ``ok``).
    """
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


# -- drawing ----------------------------------------------------------------------


class SceneRenderer:
    """Renders a MuJoCo model's scene offscreen, framed from the model, with optional magnified bending.

    Parameters
    ----------
    model : mujoco.MjModel
        Its ``vis`` settings are adjusted in place: the offscreen buffer to
        the picture's size, the far clipping plane to the framed distance
        and, for a model that declares no light, the headlight
        (:data:`HEADLIGHT`).
    height, width : int
        Pixels.
    magnify : float
        Factor on the deflection of the sprung joints (:func:`sprung_joints`);
        1 draws the true shape.
    camera : str
        The axis the camera looks along (:data:`CAMERA_AXES`; a system's
        ``camera``).
    label : bool
        Write the time and the magnification in a strip at the top.
    tilt_deg : float
        Downward tilt of a horizontal view (:func:`view_angles`).

    Notes
    -----
    The camera is framed by :meth:`frame` (over a set of poses), else on the
    first frame drawn.  ``render(data)`` draws ``data`` as it is;
    ``render_qpos(qpos)`` poses a private ``MjData`` first (kinematics only).
    """

    def __init__(self, model, *, height: int = 360, width: int = 640, magnify: float = 1.0, camera: str = "+y",
                 label: bool = True, tilt_deg: float = DEFAULT_TILT_DEG) -> None:
        import mujoco

        if not (math.isfinite(magnify) and magnify > 0.0):
            raise ValueError(f"magnify must be > 0, got {magnify!r}")
        self.model = model
        self.magnify = float(magnify)
        self.label = label
        self.height, self.width = int(height), int(width)
        self.azimuth_deg, self.elevation_deg = view_angles(camera, tilt_deg)
        self.axis = camera
        self.sprung = sprung_joints(model)
        self._geoms = visible_geoms(model)
        self._data = mujoco.MjData(model)
        self._lit = int(model.nlight) == 0
        if self._lit:
            hl = model.vis.headlight
            hl.active = 1
            hl.ambient[:], hl.diffuse[:], hl.specular[:] = ((v,) * 3 for v in HEADLIGHT)
        _headless_context()
        vis = model.vis.global_
        vis.offwidth, vis.offheight = max(int(vis.offwidth), self.width), max(int(vis.offheight), self.height)
        try:
            self._renderer = mujoco.Renderer(model, self.height, self.width)
        except Exception as exc:  # noqa: BLE001
            raise RenderError(f"cannot open an offscreen GL context (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): "
                              f"{exc}") from exc
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.azimuth, cam.elevation = self.azimuth_deg, self.elevation_deg
        cam.lookat[:] = model.stat.center
        cam.distance = 1.5 * float(model.stat.extent)
        self.camera = cam
        self.framed = False
        self._backdrop = None

    # -- posing and framing

    def pose(self, qpos):
        """The private ``MjData`` at ``qpos`` (sprung joints magnified), kinematics computed."""
        import mujoco

        d = self._data
        d.qpos[:] = qpos
        if self.magnify != 1.0 and len(self.sprung):
            ref = self.model.qpos_spring[self.sprung]
            d.qpos[self.sprung] = ref + self.magnify * (d.qpos[self.sprung] - ref)
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_camlight(self.model, d)
        return d

    def label_fraction(self) -> float:
        """Share of the picture's height the label strip covers (0 without a label)."""
        return _strip_height(self.height) / self.height if self.label else 0.0

    def frame(self, qposes) -> None:
        """Frame the camera on the model's bounding box over the poses ``qposes`` (n, nq).

        At most :data:`FRAME_SAMPLES` of them are used (evenly spread, the
        first and the last included).
        """
        qposes = np.atleast_2d(np.asarray(qposes, dtype=float))
        pick = np.unique(np.linspace(0, len(qposes) - 1, min(len(qposes), FRAME_SAMPLES)).round().astype(int))
        points = [geom_corners(self.model, self.pose(qposes[k]), self._geoms) for k in pick]
        self._frame_points(np.concatenate(points))

    def _frame_points(self, points: np.ndarray) -> None:
        model = self.model
        if len(points) == 0 or not np.all(np.isfinite(points)):
            extent = float(model.stat.extent)
            points = np.asarray(model.stat.center) + extent * BOX_CORNERS
        lookat, distance = fit_camera(points, azimuth_deg=self.azimuth_deg, elevation_deg=self.elevation_deg,
                                      fovy_deg=float(model.vis.global_.fovy), aspect=self.width / self.height,
                                      top_fraction=self.label_fraction())
        self.camera.lookat[:] = lookat
        self.camera.distance = distance
        forward, up, right = camera_basis(self.azimuth_deg, self.elevation_deg)
        depth = max(float(np.max((points - lookat) @ forward)), 0.0)
        size = max(float(np.ptp(points, axis=0).max()), 1e-3)
        # the backdrop: a flat box facing the camera behind everything framed, filling the view
        behind = depth + 0.5 * size
        half_h = 1.5 * (distance + behind) * math.tan(math.radians(float(model.vis.global_.fovy)) / 2.0)
        self._backdrop = (lookat + forward * (behind + 0.01 * size),
                          np.column_stack([right, up, -forward]),  # right-handed: right x up = -forward
                          np.array([half_h * self.width / self.height, half_h, 0.005 * size]))
        # nothing framed may fall behind the far clipping plane (zfar is in units of the model's extent)
        extent = max(float(model.stat.extent), 1e-6)
        model.vis.map.zfar = max(float(model.vis.map.zfar), 2.0 * (distance + behind + 0.02 * size) / extent)
        self.framed = True

    # -- drawing

    def render_qpos(self, qpos, *, time_s: float | None = None) -> np.ndarray:
        """RGB picture (height, width, 3) of the model at ``qpos``."""
        d = self.pose(qpos)
        if not self.framed:
            self._frame_points(geom_corners(self.model, d, self._geoms))
        return self._draw(d, time_s)

    def render(self, data, *, time_s: float | None = None) -> np.ndarray:
        """RGB picture of ``data`` as it is (posed again only to magnify)."""
        if self.magnify != 1.0 or not self.framed:
            return self.render_qpos(data.qpos, time_s=float(data.time) if time_s is None else time_s)
        return self._draw(data, time_s)

    def model_mask(self, qpos) -> np.ndarray:
        """Boolean (height, width): the pixels that show a framed geom of the model at ``qpos``.

        From MuJoCo's segmentation rendering (no label strip): what the
        camera frames is in view where this is true.
        """
        import mujoco

        d = self.pose(qpos)
        if not self.framed:
            self._frame_points(geom_corners(self.model, d, self._geoms))
        self._update(d)
        self._renderer.enable_segmentation_rendering()
        try:
            seg = self._renderer.render()
        finally:
            self._renderer.disable_segmentation_rendering()
        is_geom = seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
        return is_geom & np.isin(seg[..., 0], self._geoms)

    def _update(self, data) -> None:
        self._renderer.update_scene(data, camera=self.camera)
        if self._lit:
            _add_top_light(self._renderer.scene, self.model)
        if self._backdrop is not None and BACKDROP_RGBA is not None:
            _add_box(self._renderer.scene, *self._backdrop, BACKDROP_RGBA)

    def _draw(self, data, time_s: float | None) -> np.ndarray:
        self._update(data)
        image = self._renderer.render().copy()
        if self.label:
            text = []
            if time_s is not None:
                text.append(f"t = {time_s:6.2f} s")
            if len(self.sprung):
                text.append("deflection x1 (true shape)" if self.magnify == 1.0
                            else f"deflection magnified x{self.magnify:g}")
            if text:
                image = _annotate(image, "   ".join(text))
        return image

    def close(self) -> None:
        """Free the GL context."""
        self._renderer.close()


def _add_top_light(scene, model) -> None:
    """A directional light straight down into ``scene`` (after ``update_scene``), if there is room."""
    import mujoco

    if scene.nlight >= len(scene.lights):
        return
    light = scene.lights[scene.nlight]
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.headlight = 0
    light.castshadow = 0
    light.pos[:] = np.asarray(model.stat.center) + (0.0, 0.0, 2.0 * float(model.stat.extent))
    direction = np.array([0.0, 0.3, -1.0])
    light.dir[:] = direction / np.linalg.norm(direction)
    light.ambient[:] = 0.0
    light.diffuse[:] = TOP_LIGHT[0]
    light.specular[:] = TOP_LIGHT[1]
    light.attenuation[:] = (1.0, 0.0, 0.0)
    light.intensity = 1.0
    scene.nlight += 1


def _add_box(scene, pos: np.ndarray, mat: np.ndarray, half_sizes: np.ndarray, rgba) -> None:
    """A box into ``scene`` (after ``update_scene``), partly lit by its own emission, if there is room."""
    import mujoco

    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(geom, int(mujoco.mjtGeom.mjGEOM_BOX), np.asarray(half_sizes, dtype=float),
                        np.asarray(pos, dtype=float), np.asarray(mat, dtype=float).reshape(9),
                        np.asarray(rgba, dtype=np.float32))
    geom.segid = scene.ngeom  # as update_scene numbers its own (segmentation rendering reads it)
    geom.objtype = int(mujoco.mjtObj.mjOBJ_UNKNOWN)
    geom.objid = -1
    geom.emission = BACKDROP_EMISSION
    geom.specular = 0.0
    geom.reflectance = 0.0
    scene.ngeom += 1


def _strip_height(height: int) -> int:
    """Pixels of the label strip of a picture ``height`` pixels high."""
    return int(1.6 * max(12, height // 24))


def _annotate(image: np.ndarray, text: str) -> np.ndarray:
    """``text`` in a white strip at the image's top (Pillow)."""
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
    draw.rectangle((0, 0, image.shape[1], _strip_height(image.shape[0])), fill=(255, 255, 255))
    draw.text((8, int(0.25 * size)), text, fill=(0, 0, 0), font=font)
    return np.asarray(img)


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
    """Write a picture or an animation of the run in ``run_dir``.

    Parameters
    ----------
    run_dir : Path
        The run directory (:func:`replay`).
    out : Path
        ``.png``: one frame at ``time_s`` (default: the end); ``.gif`` or
        ``.mp4``: the frames over [``start``, ``end``] at ``fps`` per
        simulated second.
    magnify : float
        Factor on the sprung joints' deflection (1: the true shape);
        refused (``ValueError``) for a model without sprung joints.
    width, height : int
        Pixels.

    Returns
    -------
    Path
        ``out``.

    Notes
    -----
    The camera is framed over the whole run for a PNG (so that PNGs at
    different times share it) and over the frames drawn for an animation.
    """
    out = Path(out)
    kind = out.suffix.lower()
    if kind not in (".png", ".gif", ".mp4"):
        raise ValueError(f"--out must end in .png, .gif or .mp4, got {out.name!r}")
    if not (math.isfinite(fps) and fps > 0):
        raise ValueError(f"--fps must be > 0, got {fps!r}")
    if not (width >= 16 and height >= 16):
        raise ValueError(f"--width and --height must be at least 16 pixels, got {width} x {height}")
    from scenarios.output import check_output_file, file_beside

    if os.path.lexists(out.parent):
        check_output_file(out, "picture")  # a link, a device: refused before the replay
    rep = replay(run_dir)
    if kind == ".png":
        t = rep.t[-1] if time_s is None else time_s
        if not rep.t[0] - 1e-9 <= t <= rep.t[-1] + 1e-9:
            raise ValueError(f"--time must be in [{rep.t[0]:g}, {rep.t[-1]:g}] s, got {t:g}")
        idx = np.array([int(np.argmin(np.abs(rep.t - t)))])
        framed = rep.qpos
    else:
        idx = frame_indices(rep.t, fps, start, end)
        framed = rep.qpos[idx]
    renderer = SceneRenderer(rep.model, height=height, width=width, magnify=magnify, camera=rep.camera)
    try:
        if magnify != 1.0 and not len(renderer.sprung):
            raise ValueError(f"--magnify applies to a model with sprung (flexible) joints; "
                             f"{rep.metrics.get('scenario')}'s model has none")
        renderer.frame(framed)
        with file_beside(out, "picture", parents=True) as tmp:  # beside, renamed into place when complete
            _write_frames(tmp, kind, renderer, rep, idx, fps)
        return out
    finally:
        renderer.close()


def _write_frames(path: Path, kind: str, renderer, rep, idx: np.ndarray, fps: float) -> None:
    """The picture (``.png``, frame ``idx[0]``) or the animation (frames ``idx``) into ``path``."""
    from PIL import Image

    if kind == ".png":
        k = int(idx[0])
        Image.fromarray(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k]))).save(path, format="PNG")
        return
    if kind == ".gif":  # Pillow: frame durations in ms whatever imageio's version says
        frames = [Image.fromarray(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k]))).quantize(
            colors=128, method=Image.Quantize.MEDIANCUT) for k in idx]
        frames[0].save(path, format="GIF", save_all=True, append_images=frames[1:],
                       duration=max(1, round(1000.0 / fps)), loop=0, optimize=False)
        return
    import imageio.v2 as imageio

    writer = imageio.get_writer(path, format="FFMPEG", fps=fps, codec="libx264", quality=7, macro_block_size=8)
    with writer:
        for k in idx:
            writer.append_data(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k])))


def add_arguments(p) -> None:
    """The ``render`` subcommand's arguments."""
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run directory (python -m scenarios run ... --out)")
    p.add_argument("--out", type=Path, required=True, help="FILE.png (one frame), FILE.gif or FILE.mp4 (the run)")
    p.add_argument("--time", type=float, default=None, help="PNG: the frame's time (s; default: the end of the run)")
    p.add_argument("--fps", type=float, default=25.0, help="GIF/MP4: frames per simulated second (default 25)")
    p.add_argument("--start", type=float, default=None, help="GIF/MP4: first time (s)")
    p.add_argument("--end", type=float, default=None, help="GIF/MP4: last time (s)")
    p.add_argument("--magnify", type=float, default=1.0,
                   help="factor on the flexible (sprung) joints' deflection (default 1: true shape)")
    p.add_argument("--width", type=int, default=960, help="pixels (default 960)")
    p.add_argument("--height", type=int, default=540, help="pixels (default 540)")


def command(args, parser) -> int:
    """Run ``python -m scenarios render``; a bad argument or an unreplayable run is a usage error (exit 2)."""
    from scenarios.output import OutputError, os_error_text

    png = Path(args.out).suffix.lower() == ".png"  # an option that does not apply is refused, not ignored
    given = ([f for f, v in (("--fps", args.fps != 25.0 or None), ("--start", args.start), ("--end", args.end))
              if v is not None] if png else ["--time"] * (args.time is not None))
    if given:
        parser.error(f"{', '.join(given)}: only for {'a .gif or .mp4' if png else 'a .png'}, not {args.out.name!r}")
    try:
        out = render_run(args.run_dir, args.out, time_s=args.time, fps=args.fps, start=args.start, end=args.end,
                         magnify=args.magnify, width=args.width, height=args.height)
    except (OutputError, OSError) as exc:
        why = os_error_text(exc, args.out) if isinstance(exc, OSError) else str(exc)
        print(f"python -m scenarios render: error: {' '.join(why.split())}", file=sys.stderr)
        return 3
    except (ValueError, OverflowError, RenderError, ReplayError, ImportError) as exc:
        parser.error(" ".join(str(exc).split()))
    print(out)
    return 0
