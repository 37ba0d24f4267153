"""The boom plant's sub-steps as one numba kernel (imported by :meth:`systems.boom.plant.BoomPlant.advance`).

Importing this module imports numba and makes MuJoCo's step functions
visible to it (:mod:`scenarios.mjc`); it raises ImportError where either
is missing, and the plant then steps from Python.

Two digests keep the kernel honest (``python -m systems.boom._substeps``
prints both):

* :data:`SOURCES_DIGEST`, of the kernel sources compiled into
  :func:`boom_substeps` from other files (numba's cache checks only this
  file): a test requires it current, so a change there changes this file
  and numba recompiles;
* :data:`REFERENCE_DIGEST`, of the Python step the kernel copies
  (:meth:`BoomPlant.step`, :meth:`BoomPlant.truth`, the actuator's step):
  where those sources differ, :func:`reference_current` is False and the
  plant steps from Python until the equality test
  (``tests/scenarios/test_compiled_substeps.py``) has been rerun and the
  digest updated.
"""

from __future__ import annotations

import functools
import hashlib
import math
from pathlib import Path

import numba

from hydraulics._kernel import hydraulic_step
from scenarios.mjc import load

_ROOT = Path(__file__).resolve().parent.parent.parent
#: Compiled into boom_substeps from other files (see the module docstring).
KERNEL_SOURCES = ("hydraulics/_kernel.py", "hydraulics/chamber.py", "scenarios/mjc.py")
SOURCES_DIGEST = "f0b8983811805609"
#: The Python step the kernel copies.
REFERENCE_SOURCES = ("systems/boom/plant.py", "hydraulics/actuator.py")
REFERENCE_DIGEST = "c0a0d2c0bafebac3"


def _digest(names) -> str:
    h = hashlib.sha256()
    for name in names:
        h.update((_ROOT / name).read_bytes())
    return h.hexdigest()[:16]


@functools.cache
def reference_current() -> bool:
    """Whether the Python step's sources are those the kernel was checked against (once per process)."""
    return _digest(REFERENCE_SOURCES) == REFERENCE_DIGEST


_FNS = load()
if _FNS is None:
    raise ImportError("the MuJoCo library could not be found for the compiled sub-steps")
mj_step1, mj_step2 = _FNS
_INF = math.inf

#: Layout of the hydraulic state vector ``hs``: the seven states of
#: :data:`hydraulics.actuator.STATE_FIELDS`, f_c, f_p, f_f, the six volume
#: counters, the effective supply pressure, the last sub-step count.
HS_SLOTS = 18


#: Indices of the truth kernel's integer inputs ``ia``: qpos/qvel addresses of θ, x; qvel of ẋ, θ̇; the sites tip,
#: pivot, rod eye, boom-rod pin; the tip body; the end-stop sensor's address.
(I_THETA, I_X, I_XDOT, I_THETA_DOT, I_TIP, I_PIVOT, I_EYE, I_PIN, I_TIP_BODY, I_STOP) = range(10)


@numba.njit(cache=True)
def boom_truth(hs, qpos, qvel, site_xpos, xmat, sensordata, ia, boom_length, tip_mass, out):
    """:meth:`systems.boom.plant.BoomPlant.truth` line by line, into ``out`` (its 18 values), with the
    actuator's quantities from the hydraulic state ``hs``."""
    theta = qpos[ia[I_THETA]]
    tip = ia[I_TIP]
    pivot = ia[I_PIVOT]
    dx = site_xpos[tip, 0] - site_xpos[pivot, 0]
    dz = site_xpos[tip, 2] - site_xpos[pivot, 2]
    c = math.cos(theta)
    s = math.sin(theta)
    w = -s * dx + c * dz
    body = ia[I_TIP_BODY]
    slope = math.atan2(xmat[body, 6], xmat[body, 0]) - theta
    eye = ia[I_EYE]
    pin = ia[I_PIN]
    gx = site_xpos[eye, 0] - site_xpos[pin, 0]
    gy = site_xpos[eye, 1] - site_xpos[pin, 1]
    gz = site_xpos[eye, 2] - site_xpos[pin, 2]
    gap = math.sqrt(gx * gx + gy * gy + gz * gz)
    out[0] = theta
    out[1] = boom_length * theta + w
    out[2] = site_xpos[tip, 0]
    out[3] = site_xpos[tip, 2]
    out[4] = qpos[ia[I_X]]
    out[5] = qvel[ia[I_XDOT]]
    out[6] = hs[8]
    out[7] = hs[0]
    out[8] = hs[1]
    out[9] = hs[16]
    out[10] = qvel[ia[I_THETA_DOT]]
    out[11] = w
    out[12] = slope
    out[13] = hs[7]
    out[14] = hs[9]
    out[15] = sensordata[ia[I_STOP]]
    out[16] = gap
    out[17] = tip_mass


@numba.njit(cache=True)
def boom_substeps(model, data, n, u, prm, table, hs, qpos, qvel, ctrl, x_adr, v_adr, act, dt, site_xpos, xmat,
                  sensordata, ia, boom_length, tip_mass, truth):
    """``n`` times: the hydraulic step (:func:`hydraulics._kernel.hydraulic_step`, as
    :meth:`hydraulics.HydraulicActuator.step` calls it), its force into ``ctrl[act]``, ``mj_step2``,
    ``mj_step1`` (:meth:`systems.boom.plant.BoomPlant.step`, line by line).

    Returns the number of sub-steps done: fewer than ``n`` where the next
    one needs the Python step (a non-finite input, which raises there, or a
    step in which the pump flow limit can bind).  ``hs`` (layout
    :data:`HS_SLOTS`) is read and advanced in place.  After all ``n``,
    ``truth`` receives :func:`boom_truth` of the new state.
    """
    for i in range(n):
        x = qpos[x_adr]
        xdot = qvel[v_adr]
        if not (0.0 < dt < _INF and -_INF < x < _INF and -_INF < xdot < _INF and u == u):
            return i
        r = hydraulic_step(prm, table, hs[0], hs[1], hs[2], hs[3], hs[4], hs[5], hs[6], u, x, xdot, dt)
        if r[17] < 0:
            return i
        hs[0] = r[0]
        hs[1] = r[1]
        hs[2] = r[2]
        hs[3] = r[3]
        hs[4] = r[4]
        hs[5] = r[5]
        hs[6] = r[6]
        hs[7] = r[7]
        hs[8] = r[8]
        hs[9] = r[9]
        hs[10] += r[10]
        hs[11] += r[11]
        hs[12] += r[12]
        hs[13] += r[13]
        hs[14] += r[14]
        hs[15] += r[15]
        hs[16] = r[16]
        hs[17] = r[17]
        ctrl[act] = r[7]
        mj_step2(model, data)
        mj_step1(model, data)
    boom_truth(hs, qpos, qvel, site_xpos, xmat, sensordata, ia, boom_length, tip_mass, truth)
    return n


if __name__ == "__main__":
    print(f"SOURCES_DIGEST = {_digest(KERNEL_SOURCES)!r}")
    print(f"REFERENCE_DIGEST = {_digest(REFERENCE_SOURCES)!r}")
