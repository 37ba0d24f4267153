"""Framing a camera from a MuJoCo model's own geometry (:mod:`scenarios.render`).

The camera looks along an axis a system declares (``System.camera``:
``+y`` a side view of the x-z plane, ``-z`` a top view of the x-y plane;
any of :data:`CAMERA_AXES`) and is placed so that the bounding boxes of the
model's visible geoms (:func:`visible_geoms`, planes left out) fit the
picture with a margin (:func:`fit_camera`, MuJoCo's perspective free
camera).  Nothing here knows a system.
"""

from __future__ import annotations

import math

import numpy as np

#: The camera axes a system may declare: the direction the camera looks along.
CAMERA_AXES = {"+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0), "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0),
               "+z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0)}
#: A horizontal view looks down by this angle (deg), so that the ground reads as a floor.
DEFAULT_TILT_DEG = 4.0
#: Free share of the picture's half-width and half-height around the framed model.
FRAME_MARGIN = 0.08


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


BOX_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


def geom_corners(model, data, geoms: np.ndarray) -> np.ndarray:
    """World positions (8 k, 3) of the corners of the bounding boxes of ``geoms`` at ``data``'s pose."""
    if len(geoms) == 0:
        return np.empty((0, 3))
    aabb = np.asarray(model.geom_aabb)[geoms]  # centre (3) and half sizes (3) in the geom's frame
    local = aabb[:, None, :3] + aabb[:, None, 3:] * BOX_CORNERS[None]  # (k, 8, 3)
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
