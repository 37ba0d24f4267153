"""The boom plant's sub-steps as one numba kernel (imported by :meth:`systems.boom.plant.BoomPlant.advance`).

:func:`boom_substeps` runs ``n`` physics steps of :meth:`BoomPlant.step
<systems.boom.plant.BoomPlant.step>` in one call: the hydraulic step
(:func:`hydraulics.actuator.actuator_update`, the very function the
actuator's own step runs, on the actuator's state vector), its force into
``ctrl``, then MuJoCo's ``mj_step2`` and ``mj_step1`` through the C library
(:mod:`scenarios.mjc`); after the last one the ground truth
(:func:`systems.boom.plant.boom_truth`, the function
:meth:`BoomPlant.truth <systems.boom.plant.BoomPlant.truth>` runs).  There is
no copy of the physics here, only the loop, so an edit to any of those
sources changes both paths at once; the kernel's on-disk cache is stamped
with the contents of every source compiled in
(:func:`hydraulics.compiled.jit`, plus :mod:`scenarios.mjc`), so an edit
recompiles it.

Importing this module imports numba and makes MuJoCo's step functions
visible to it; it raises ImportError where either is missing (or numba is
disabled), and the plant then steps from Python.
"""

from __future__ import annotations

import math

import scenarios.mjc
from hydraulics.actuator import actuator_update
from hydraulics.compiled import available, jit
from scenarios.mjc import load
from systems.boom.plant import boom_truth

if not available():
    raise ImportError("numba is not installed (or NUMBA_DISABLE_JIT is set)")
_FNS = load()
if _FNS is None:
    raise ImportError("the MuJoCo library could not be found for the compiled sub-steps")
mj_step1, mj_step2 = _FNS
_INF = math.inf


def _boom_substeps(model, data, n, u, prm, fv, table, hs, qpos, qvel, ctrl, x_adr, v_adr, act, dt, site_xpos, xmat,
                   sensordata, ia, boom_length, tip_mass, truth):
    """``n`` times :meth:`systems.boom.plant.BoomPlant.step`, then :func:`~systems.boom.plant.boom_truth`.

    Returns the number of sub-steps done: fewer than ``n`` where the next
    one needs the Python step (a non-finite input, which raises there).
    ``hs`` (the actuator's state vector, :data:`hydraulics.actuator.HS_FIELDS`)
    is advanced in place; ``truth`` is written only after all ``n``.
    """
    for i in range(n):
        x = qpos[x_adr]
        xdot = qvel[v_adr]
        if not (0.0 < dt < _INF and -_INF < x < _INF and -_INF < xdot < _INF and u == u):
            return i
        ctrl[act] = actuator_update(prm, fv, table, hs, u, x, xdot, dt)
        mj_step2(model, data)
        mj_step1(model, data)
    boom_truth(hs, qpos, qvel, site_xpos, xmat, sensordata, ia, boom_length, tip_mass, truth)
    return n


boom_substeps = jit(_boom_substeps, (scenarios.mjc.__file__,))
