"""The compiled VDC step: packing a :class:`systems.boom.controllers.vdc.controller.VDCController` into the vectors of :mod:`systems.boom.controllers.vdc.compiled._step`.

:class:`CompiledStep` is what the controller holds when it runs compiled
(``VDCController(..., compiled=True)`` or ``"auto"``): built at ``reset``
from the controller's freshly reset Python objects (so both paths start
from the same state), it owns copies of their constants and states as
float vectors and advances them in one numba call per sample,
:func:`systems.boom.controllers.vdc.compiled._step.vdc_step`.  The Python objects are not advanced
meanwhile (``controller.flex``, ``.actuator``, ``.observer`` keep their
state at reset): the Python step stays the readable reference and the
fallback, used

* where numba is not installed;
* for the adaptive controller (``adapt=True`` or ``adaptation_tracking``:
  its parameters change the model every sample);
* for observers other than :class:`systems.boom.controllers.vdc.observer.BoomObserver` and
  :class:`systems.boom.controllers.vdc.controller.RigidTipObserver`, trajectories other than the
  shipped paths and sine, and a velocity gain ``k_v > 0`` of the link;
* where the Python step's sources (:data:`REFERENCE_SOURCES`) are not the
  ones the kernel was checked against (:data:`REFERENCE_DIGEST`): an edit
  to the Python controller takes effect at once, in Python, instead of
  being silently ignored by a stale kernel.

:func:`unsupported` says which of these applies.

Layout of the controller's own slots (``P[0:13]``, ``S[0:16]``)::

    P: θ_lo, θ_hi (clamp, rad), λ_x, k_ix, ix limit (m/s), h (s), u_max (V),
       tip angle from the observer (0/1), reference generator (0/1),
       requested trajectory (0/1), compute VPFs (0/1), observer kind
       (0 rigid stand-in, 1 BoomObserver), 1/(35 h) (eq. 6.2)
    S: θ derivative filter (7), θ̇ derivative filter (7), ∫(x_d - x) (m s), u of the last sample (V)

then the slices, in this order, whose offsets are the ``off`` vector:
governed (followed) trajectory, requested trajectory, reference generator,
flexible link, closed chain, actuator, observer (parameters); reference
generator, flexible link, actuator, observer (states).
"""

from __future__ import annotations

import functools
import hashlib
import math
from pathlib import Path

import numpy as np

__all__ = ["CompiledStep", "available", "sources_digest", "unsupported"]

_HERE = Path(__file__).resolve().parent
#: The kernel sources :func:`systems.boom.controllers.vdc.compiled._step.vdc_step` compiles in (see its SOURCES_DIGEST).
KERNEL_SOURCES = ("_actuator.py", "_closed_chain.py", "_filters.py", "_flexible_link.py", "_observer.py",
                  "_traj_kernel.py", "actuator.py", "closed_chain.py")


#: The Python step the kernel copies (relative to the repository root): where one of them changes,
#: "auto" runs the Python step until the kernel is checked again (tests/vdc/test_compiled_*.py) and
#: :data:`REFERENCE_DIGEST` is updated (``python -m systems.boom.controllers.vdc.compiled.step --digest``).
REFERENCE_SOURCES = ("systems/boom/controllers/vdc/controller.py", "systems/boom/controllers/vdc/flexible_link.py", "systems/boom/controllers/vdc/actuator.py", "systems/boom/controllers/vdc/closed_chain.py",
                     "systems/boom/controllers/vdc/kinematics.py", "vdc/planar.py", "vdc/filters.py", "systems/boom/controllers/vdc/observer/runtime.py",
                     "vdc/trajectory.py", "systems/boom/controllers/vdc/reference.py")
#: :func:`reference_digest` of the sources the kernel was last checked against.
REFERENCE_DIGEST = "a1328bdb0a3eeb23"


def _digest(paths) -> str:
    h = hashlib.sha256()
    for path in paths:
        h.update(Path(path).read_bytes())
    return h.hexdigest()[:16]


def sources_digest() -> str:
    """sha256 (16 hex digits) of :data:`KERNEL_SOURCES`, in order."""
    return _digest(_HERE / name for name in KERNEL_SOURCES)


@functools.cache
def reference_digest() -> str:
    """sha256 (16 hex digits) of :data:`REFERENCE_SOURCES`, in order (once per process)."""
    root = _HERE.parents[4]  # the repository root
    return _digest(root / name for name in REFERENCE_SOURCES)


@functools.cache
def _kernel():
    """``(vdc_step, scratch)``, or None where numba is not installed."""
    try:
        from systems.boom.controllers.vdc.compiled._step import scratch, vdc_step
    except ImportError:
        return None
    return vdc_step, scratch


def available() -> bool:
    """Whether numba can be imported (the compiled step can run)."""
    return _kernel() is not None


def unsupported(ctrl) -> str | None:
    """Why ``ctrl`` (a :class:`systems.boom.controllers.vdc.controller.VDCController`) cannot run compiled, or None if it can."""
    from systems.boom.controllers.vdc.controller import RigidTipObserver
    from systems.boom.controllers.vdc.observer import BoomObserver

    if ctrl.adaptation is not None:
        return "the adaptive controller runs in Python"
    if type(ctrl.observer) not in (BoomObserver, RigidTipObserver):
        return f"no compiled observer for {type(ctrl.observer).__name__}"
    if ctrl.gains.k_v > 0.0:
        return "the link's velocity gain k_v > 0 has no compiled recursion"
    if not available():
        return "numba is not installed"
    if reference_digest() != REFERENCE_DIGEST:
        return ("the Python controller's sources differ from those the compiled step was checked against "
                "(systems.boom.controllers.vdc.compiled.step.REFERENCE_SOURCES; see REFERENCE_DIGEST)")
    from systems.boom.controllers.vdc.compiled.trajectory import pack_trajectory

    for traj in (ctrl.trajectory, getattr(ctrl.trajectory, "requested", None)):
        if traj is None:
            continue
        try:
            pack_trajectory(traj)
        except NotImplementedError as exc:
            return str(exc)
    return None


class CompiledStep:
    """The packed controller and its kernel; ``step(t_s, meas) -> u`` (V), the record in :attr:`record`.

    Build it with :meth:`from_controller` right after the controller's
    Python ``reset``.
    """

    __slots__ = ("P", "S", "off", "W", "record", "_fn")

    def __init__(self, P: np.ndarray, S: np.ndarray, off: np.ndarray, n_record: int) -> None:
        fn, scratch = _kernel()
        self.P, self.S, self.off = P, S, off
        self.W = scratch()
        self.record = np.zeros(n_record)
        self._fn = fn

    @classmethod
    def from_controller(cls, ctrl) -> "CompiledStep":
        """Pack ``ctrl`` (reset, :func:`unsupported` None) into vectors; raises NotImplementedError otherwise."""
        reason = unsupported(ctrl)
        if reason is not None:
            raise NotImplementedError(reason)
        from systems.boom.controllers.vdc.compiled._filters import deriv_pack
        from systems.boom.controllers.vdc.compiled.actuator import pack_actuator
        from systems.boom.controllers.vdc.compiled.closed_chain import pack_chain
        from systems.boom.controllers.vdc.compiled.flexible_link import pack_flex
        from systems.boom.controllers.vdc.compiled.trajectory import REF_P_SLOTS, REF_S_SLOTS, pack_reference, pack_trajectory
        from systems.boom.controllers.vdc.controller import RECORD_KEYS
        from systems.boom.controllers.vdc.observer import BoomObserver

        g = ctrl.gains
        h = ctrl.sample_time_s
        requested = getattr(ctrl.trajectory, "requested", None)
        has_obs = type(ctrl.observer) is BoomObserver
        c = np.array([ctrl._th_lo, ctrl._th_hi, g.lambda_x, g.k_ix, g.ix_limit_m_s, h, ctrl.actuator.vm.u_max,
                      1.0 if ctrl._tip_from_observer else 0.0, 1.0 if ctrl.reference is not None else 0.0,
                      1.0 if ctrl._requested is not None else 0.0, 1.0 if ctrl.options.compute_vpf else 0.0,
                      1.0 if has_obs else 0.0, ctrl._d_theta._inv])
        cs = np.zeros(16)
        deriv_pack(ctrl._d_theta, cs, 0)
        deriv_pack(ctrl._d_theta_dot, cs, 7)
        cs[14], cs[15] = ctrl._ix, ctrl._u_last
        # the trajectory followed: the reference generator's where there is one (the same object after reset)
        traj = pack_trajectory(ctrl.reference.trajectory if ctrl.reference is not None else ctrl.trajectory)
        if ctrl._requested is not None:  # GovernedTrajectory.requested_position: theta_ref of the record
            if requested is None:
                raise NotImplementedError("a requested_position without a requested trajectory")
            req = pack_trajectory(requested)
        else:
            req = np.zeros(0)
        if ctrl.reference is not None:
            ref_p, ref_s = pack_reference(ctrl.reference)
        else:
            ref_p, ref_s = np.zeros(REF_P_SLOTS), np.zeros(REF_S_SLOTS)
        flex_p, flex_s = pack_flex(ctrl.flex)
        chain_p = pack_chain(ctrl.kin, ctrl.chain)
        act_p, act_s = pack_actuator(ctrl.actuator)
        if has_obs:
            from systems.boom.controllers.vdc.compiled.observer import pack_observer

            obs_p, obs_s = pack_observer(ctrl.observer)
        else:
            obs_p, obs_s = np.zeros(0), np.zeros(0)
        p_parts = (c, traj, req, ref_p, flex_p, chain_p, act_p, obs_p)
        s_parts = (cs, ref_s, flex_s, act_s, obs_s)
        p_off = np.cumsum([len(a) for a in p_parts])  # ends: c, traj, req, ... -> starts of the next
        s_off = np.cumsum([len(a) for a in s_parts])
        # off: starts of traj, req, ref_p, flex_p, chain_p, act_p, obs_p, end of P; of ref_s, flex_s, act_s,
        # obs_s, end of S
        off = np.concatenate([p_off[:8], s_off[:5]]).astype(np.int64)
        P = np.ascontiguousarray(np.concatenate(p_parts), dtype=np.float64)
        S = np.ascontiguousarray(np.concatenate(s_parts), dtype=np.float64)
        return cls(P, S, off, len(RECORD_KEYS))

    def step(self, t_s: float, meas) -> float:
        """One sample (:func:`systems.boom.controllers.vdc.compiled._step.vdc_step`); returns u (V) and fills :attr:`record`."""
        g = meas.gyro_rad_s
        a = meas.accel_m_s2
        a0, a1, a2 = a
        return self._fn(self.P, self.S, self.off, self.W, self.record, t_s, meas.theta_rad, g[0], g[1], g[2],
                        a0[0], a0[1], a1[0], a1[1], a2[0], a2[1], meas.p_a_pa, meas.p_b_pa, meas.p_s_pa)


def main(argv: list[str] | None = None) -> None:
    """``python -m systems.boom.controllers.vdc.compiled.step --digest``: print the digests to put in the code after checking the kernel
    (``SOURCES_DIGEST`` of :mod:`systems.boom.controllers.vdc.compiled._step`, :data:`REFERENCE_DIGEST`)."""
    import argparse

    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("--digest", action="store_true")
    p.parse_args(argv)
    print(f"SOURCES_DIGEST = {sources_digest()!r}  # systems/boom/controllers/vdc/compiled/_step.py")
    print(f"REFERENCE_DIGEST = {reference_digest()!r}  # systems/boom/controllers/vdc/compiled/step.py")


if __name__ == "__main__":
    main()
