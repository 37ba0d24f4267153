"""Pictures of the 3-D scene: ``python -m scenarios render RUN_DIR --out FILE``.

Offscreen rendering with MuJoCo's own renderer (:class:`mujoco.Renderer`),
headless through EGL (``MUJOCO_GL=egl`` is set when unset; ``osmesa``
works too, with the system's OSMesa library).  Nothing here knows a
system: the model, the camera axis and the run's options come from the
run's ``metrics.json`` and the :class:`scenarios.system.System` it names.

Replaying a run
    A run directory stores the run's series (``timeseries.csv``), metrics
    and its Rerun recording, but not the joint positions needed to pose the
    MuJoCo model again.  The run is deterministic, so :func:`replay` builds
    it once more through its scenario's setup from what ``metrics.json``
    records (scenario, controller, seed, the gain set, derivative scheme and
    adaptation where the system takes them, the plant options and the
    scenario options it names), simulates it and logs ``qpos`` per control
    sample.  The replay is checked against every column of the run's own
    ``timeseries.csv`` and refused when they differ (e.g. a run with
    options that ``metrics.json`` does not record).

The camera
    It looks along the system's declared ``camera`` axis (``+y``: a side
    view of the x-z plane, tilted :data:`DEFAULT_TILT_DEG` down; ``-z``: a
    top view of the x-y plane; any of ``±x``, ``±y``, ``±z``) and is framed
    from the model itself: the bounding box of every visible geom (planes
    left out) over the frames drawn, with a margin, below the label strip.
    A model without lights is lit by a brighter headlight and a
    directional light from above (:data:`HEADLIGHT`, :data:`TOP_LIGHT`).

Output
    The output's extension picks the format: ``.png`` is one frame at
    ``--time`` (default: the end of the run); ``.gif`` / ``.mp4`` the
    whole run (or ``--start``..``--end``) at ``--fps`` frames per simulated
    second, played in real time (GIF through Pillow; MP4 through
    ``imageio`` with ``imageio-ffmpeg``; all come with the ``render``
    extra).  ``--magnify K`` multiplies the deflection of the model's
    sprung joints (hinges and slides with a stiffness: the flexible links'
    elastic hinges) from their spring reference by K, so the bending is
    visible; the factor and the time are written on each frame.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

#: The camera axes a system may declare: the direction the camera looks along.
CAMERA_AXES = {"+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0), "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0),
               "+z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0)}
#: A horizontal view looks down by this angle (deg), so that the ground reads as a floor.
DEFAULT_TILT_DEG = 4.0
#: Free share of the picture's half-width and half-height around the framed model.
FRAME_MARGIN = 0.08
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
    """No GL context (no EGL/OSMesa), or a run that cannot be replayed."""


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


# -- the model's own geometry ---------------------------------------------------


def sprung_joints(model) -> np.ndarray:
    """qpos addresses of the joints with a spring (hinges and slides with ``stiffness > 0``).

    In the project's models these are the elastic hinges of the flexible
    links; ``--magnify`` multiplies their deflection from the spring
    reference (``qpos_spring``).
    """
    import mujoco

    kinds = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    adr = [int(model.jnt_qposadr[j]) for j in range(model.njnt)
           if int(model.jnt_type[j]) in kinds and float(model.jnt_stiffness[j]) > 0.0]
    return np.asarray(adr, dtype=int)


def visible_geoms(model) -> np.ndarray:
    """Ids of the geoms the camera frames: drawn by default (groups 0-2, not transparent), no planes."""
    import mujoco

    ids = [g for g in range(model.ngeom)
           if int(model.geom_type[g]) != int(mujoco.mjtGeom.mjGEOM_PLANE)
           and 0 <= int(model.geom_group[g]) <= 2 and float(model.geom_rgba[g, 3]) > 0.0]
    return np.asarray(ids, dtype=int)


_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


def geom_corners(model, data, geoms: np.ndarray) -> np.ndarray:
    """World positions (8 k, 3) of the corners of the bounding boxes of ``geoms`` at ``data``'s pose."""
    if len(geoms) == 0:
        return np.empty((0, 3))
    aabb = np.asarray(model.geom_aabb)[geoms]  # centre (3) and half sizes (3) in the geom's frame
    local = aabb[:, None, :3] + aabb[:, None, 3:] * _CORNERS[None]  # (k, 8, 3)
    xmat = np.asarray(data.geom_xmat)[geoms].reshape(-1, 3, 3)
    world = np.einsum("kij,kcj->kci", xmat, local) + np.asarray(data.geom_xpos)[geoms][:, None, :]
    return world.reshape(-1, 3)


def view_angles(axis: str, tilt_deg: float = DEFAULT_TILT_DEG) -> tuple[float, float]:
    """MuJoCo free-camera (azimuth, elevation) in degrees that look along ``axis``.

    Parameters
    ----------
    axis : str
        One of :data:`CAMERA_AXES`.
    tilt_deg : float
        A horizontal axis is looked along from slightly above, this much down.

    Returns
    -------
    azimuth_deg, elevation_deg : float
        A vertical axis gets azimuth 90° (``-z``: x to the right, y up).
    """
    if axis not in CAMERA_AXES:
        raise ValueError(f"camera axis must be one of {', '.join(CAMERA_AXES)}, got {axis!r}")
    dx, dy, dz = CAMERA_AXES[axis]
    if dz:
        return 90.0, 90.0 * dz
    return math.degrees(math.atan2(dy, dx)), -float(tilt_deg)


def camera_basis(azimuth_deg: float, elevation_deg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(forward, up, right) unit vectors of a MuJoCo free camera at these angles."""
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    forward = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    up = np.array([-math.sin(el) * math.cos(az), -math.sin(el) * math.sin(az), math.cos(el)])
    return forward, up, np.cross(forward, up)


def fit_camera(points: np.ndarray, *, azimuth_deg: float, elevation_deg: float, fovy_deg: float, aspect: float,
               margin: float = FRAME_MARGIN, top_fraction: float = 0.0) -> tuple[np.ndarray, float]:
    """Look-at point and distance that show every one of ``points`` (perspective, MuJoCo's free camera).

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        World points to keep in view (e.g. :func:`geom_corners` over the run).
    azimuth_deg, elevation_deg : float
        The camera's direction (:func:`view_angles`).
    fovy_deg : float
        Vertical field of view (the model's ``visual/global/fovy``).
    aspect : float
        Width / height of the picture.
    margin : float
        Free share of the half-width and half-height on each side.
    top_fraction : float
        Share of the picture's height at the top kept free (the label strip).

    Returns
    -------
    lookat : ndarray, shape (3,)
    distance : float
    """
    forward, up, right = camera_basis(azimuth_deg, elevation_deg)
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) == 0:
        raise ValueError("no finite point to frame")
    c = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    x, y = (pts - c) @ right, (pts - c) @ up
    c = c + right * 0.5 * (x.min() + x.max()) + up * 0.5 * (y.min() + y.max())
    rel = pts - c
    x, y, z = rel @ right, rel @ up, rel @ forward
    ty = math.tan(math.radians(fovy_deg) / 2.0)
    tx = ty * aspect
    half_y = (1.0 - top_fraction) * (1.0 - margin)
    half_x = 1.0 - margin
    size = max(float(np.ptp(pts, axis=0).max()), 1e-3)
    distance = float(max(np.max(np.abs(x) / (tx * half_x) - z), np.max(np.abs(y) / (ty * half_y) - z),
                         np.max(-z) + 0.05 * size))
    # the model's centre drawn at the middle of the picture below the strip (NDC y = -top_fraction)
    lookat = c + up * (top_fraction * distance * ty)
    return lookat, distance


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
            points = np.asarray(model.stat.center) + extent * _CORNERS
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


# -- replaying a run ------------------------------------------------------------


@dataclass(frozen=True)
class Replay:
    """A run simulated again.

    Attributes
    ----------
    model : mujoco.MjModel
    t : ndarray, shape (n,)
        Sample times (s).
    qpos : ndarray, shape (n, nq)
        Joint positions at the samples.
    metrics : dict
        The run's ``metrics.json``.
    camera : str
        The system's camera axis.
    max_error : float or None
        Largest difference from the run's ``timeseries.csv`` over its
        columns (:func:`csv_difference`); None when not checked.
    worst_column : str or None
        The column it was found in.
    """

    model: object
    t: np.ndarray
    qpos: np.ndarray
    metrics: dict
    camera: str = "+y"
    max_error: float | None = None
    worst_column: str | None = None


#: metrics.json keys that record a scenario option under another name.
OPTION_ALIASES = {"sensor_noise_scale": "noise_scale"}


def _settings_from_metrics(system, controller: str, metrics: dict) -> tuple[object, str]:
    """The controller settings ``metrics.json`` describes, and a note when its gain label is not a set's name.

    The gain set is passed by name when it is one the system's ``--gains``
    takes (or a name its ``settings`` accepts, e.g. a gain-set file); a
    label the system records for its one set (a description, not a name)
    gives the system's default.  The derivative scheme and the adaptation
    are passed where the system declares them.
    """
    extra: dict = {}
    if system.derivative_schemes and metrics.get("derivatives") in system.derivative_schemes:
        extra["derivatives"] = metrics["derivatives"]
    if controller in system.adaptive_controllers and metrics.get("adapt") is True:
        extra["adapt"] = True
    gains = metrics.get("gains")
    if system.settings is None or (gains is None and not extra):
        return None, ""
    if gains is None or gains in system.gain_sets:
        return system.settings(controller, gains, **extra), ""
    try:
        return system.settings(controller, gains, **extra), ""
    except (ValueError, TypeError, OSError):
        note = f"gains {gains!r} replayed as the system's default set"
        return system.settings(controller, None, **extra), note


def config_from_metrics(metrics: dict):
    """The :class:`scenarios.runner.RunConfig` that ``metrics.json`` describes (no files written).

    Returns
    -------
    config : RunConfig
    note : str
        Empty, or what the replay had to assume: the options ``metrics.json``
        does not record (replayed at their defaults) and a gain label that
        is not a set's name.
    """
    import dataclasses

    from scenarios.registry import SCENARIOS, system_of
    from scenarios.runner import RunConfig

    name = metrics.get("scenario")
    if name not in SCENARIOS:
        raise RenderError(f"metrics.json names no known scenario ({name!r})")
    system = system_of(name)
    scenario = SCENARIOS[name]
    plant = {f.name: metrics[f.name] for f in dataclasses.fields(system.plant_options) if f.name in metrics}
    assumed = [f.name for f in dataclasses.fields(system.plant_options) if f.name not in metrics]
    options = {}
    for f in dataclasses.fields(scenario.options):
        key = f.name if f.name in metrics else OPTION_ALIASES.get(f.name)
        if key in metrics and metrics[key] is not None:
            options[f.name] = metrics[key]
        else:
            assumed.append(f.name)
    controller = metrics.get("controller")
    if not scenario.closed_loop or controller not in system.controllers:
        controller = None
    try:
        settings, gains_note = (None, "") if controller is None else _settings_from_metrics(system, controller,
                                                                                              metrics)
        config = RunConfig(name, controller=controller, duration_s=float(metrics["duration_s"]),
                           seed=int(metrics.get("seed", 0)), record=False, write=False, plant=plant, options=options,
                           settings=settings)
    except (KeyError, TypeError, ValueError) as exc:
        raise RenderError(f"cannot rebuild the run from metrics.json: {' '.join(str(exc).split())}") from exc
    notes = ([f"options not recorded, replayed at their defaults: {', '.join(assumed)}"] if assumed else [])
    notes += [gains_note] if gains_note else []
    return config, "; ".join(notes)


def replay(run_dir: Path, *, check: bool = True, tolerance: float = 1e-6) -> Replay:
    """Simulate the run of ``run_dir`` again and log ``qpos`` per control sample.

    Parameters
    ----------
    run_dir : Path
        A run directory (``metrics.json``, ``timeseries.csv``).
    check : bool
        Compare the replay with ``timeseries.csv`` (:func:`csv_difference`)
        and raise :class:`RenderError` when it differs by more than
        ``tolerance``.
    tolerance : float
        Largest difference allowed, relative to each column's magnitude
        (at least 1); the CSV prints 12 significant digits.

    Returns
    -------
    Replay
    """
    from scenarios.loop import Simulation
    from scenarios.registry import SCENARIOS

    run_dir = Path(run_dir)
    path = run_dir / "metrics.json"
    try:
        metrics = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise RenderError(f"cannot read {path}: {exc}") from exc
    if not isinstance(metrics, dict):
        raise RenderError(f"{path} is not a JSON object")
    config, note = config_from_metrics(metrics)
    system = config.system
    try:
        setup = SCENARIOS[config.scenario].setup(config)
    except ValueError as exc:
        raise RenderError(f"cannot rebuild the run from metrics.json: {' '.join(str(exc).split())}") from exc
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
    err, worst = None, None
    csv = run_dir / "timeseries.csv"
    if check and csv.exists():
        err, worst = csv_difference(csv, system.signals.series_from_log(log))
        if err > tolerance:
            raise RenderError(f"the replay of {run_dir} differs from its timeseries.csv ({worst!r} by {err:.3g}):"
                              f" the run used options that metrics.json does not record"
                              + (f" ({note})" if note else ""))
    return Replay(setup.plant.model, log.t, qpos, metrics, system.camera, err, worst)


def csv_difference(csv: Path, series: dict) -> tuple[float, str | None]:
    """Largest difference between ``series`` and the columns of ``csv`` they share.

    Each column's largest absolute difference is divided by
    ``max(1, max |column|)``; a sample count that differs, or NaN against a
    number, is ``inf``.

    Returns
    -------
    difference : float
    column : str or None
        Where it is largest.
    """
    table = np.genfromtxt(csv, delimiter=",", names=True, ndmin=1)
    names = table.dtype.names or ()
    worst, where = 0.0, None
    for name in names:
        if name not in series:
            continue
        a, b = np.asarray(table[name], dtype=float), np.asarray(series[name], dtype=float)
        if a.shape != b.shape:
            return math.inf, name
        nan_a, nan_b = np.isnan(a), np.isnan(b)
        if np.any(nan_a != nan_b):
            return math.inf, name
        if np.all(nan_a):
            continue
        scale = max(1.0, float(np.nanmax(np.abs(a))))
        diff = float(np.nanmax(np.abs(a - b))) / scale
        if not diff <= worst:
            worst, where = diff, name
    return worst, where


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
        out.parent.mkdir(parents=True, exist_ok=True)
        if kind == ".png":
            from PIL import Image

            k = int(idx[0])
            Image.fromarray(renderer.render_qpos(rep.qpos[k], time_s=float(rep.t[k]))).save(out)
            return out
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
    try:
        out = render_run(args.run_dir, args.out, time_s=args.time, fps=args.fps, start=args.start, end=args.end,
                         magnify=args.magnify, width=args.width, height=args.height)
    except (ValueError, RenderError, ImportError) as exc:
        parser.error(" ".join(str(exc).split()))
    print(out)
    return 0
