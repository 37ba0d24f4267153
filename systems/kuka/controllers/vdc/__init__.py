"""Seed 002's virtual decomposition control of the KUKA 361 on the VDC library.

The arm is a :class:`vdc.graph.Graph` (:mod:`.graph`): six
:class:`~vdc.subsystems.open_chain.RevoluteLink` nodes (seed 002 eq. 15-21), the
cutting point C at the wrist sensor, the end-effector as a
:class:`~vdc.subsystems.rigid_object.RigidObject` (eq. 1-14) and the contact cut to
the plate; frames and exact parameter vectors in :mod:`.kinematics`, gains in
:mod:`.settings`.  The controller is :class:`vdc.assembly.GraphVDC` running
:class:`.wiring.KukaWiring` (the hooks that name the arm's sensors, drives and task,
the two-rate sample, the body laws); :func:`build` is the factory the system's
controller dispatch calls.  No MuJoCo import.

How the paper's equations are read (seed 002 numbers)
-----------------------------------------------------
* **T (Sec. 4).**  The printed T has five rows (one lost); the 6×3 used is
  ``T = [e_1, e_2, e_6]`` (v_x, v_y, ω_z free) with ``Y_f = [e_3, e_4, e_5]``
  (f_z, m_x, m_y constrained), ``Y_f# = Y_fᵀ``, hence Ω = T (eq. 6) and
  ``Tᵀ Y_f = 0`` (Remark 2.1).  These hold in {O} when {O} is aligned with the
  plate; in general the controller evaluates them by
  :func:`vdc.subsystems.contact.plane_contact` for the *believed* (nominal) plate in
  the present {O}, which is the paper's constant pair at the nominal pose.
* **θ (eq. 12).**  Printed with 14 entries (``m r_z`` twice); the 13 used are
  ``[m, m r_x, m r_y, m r_z, m r_x², m r_y², m r_z², m r_x r_y − I_xy,
  m r_x r_z − I_xz, m r_y r_z − I_yz, I_xx, I_yy, I_zz]``
  (:func:`vdc.subsystems.rigid_body.theta_from_inertia`).
* **Signs of φ_f.**  eq. 3 has the environment's force on the object as
  ``−Y_f φ_f``, so φ_f is the object's wrench on the plate in the plate's axes (z
  up): pressing with F gives ``φ_f,z = −F``.  The task's desired
  ``(f_z, m_x, m_y)`` (f_z > 0 presses) maps to ``φ_fd = (−f_z, m_x, m_y)``; the
  recorded ``f_z`` is ``−φ_f,z`` of the sensor's wrench minus the object's model.
* **φ_fr in eq. 9.**  φ_fr = φ_fd, the desired contact wrench, at all times
  (``VDCSettings.contact_feedforward = 1``), and χ_fr (text after Remark 3.2) is driven by
  ``Y_f# ^O F*_r`` with that F*_r, so that χ_fr − A_f η_f = A_f (φ_fd − φ_f) filtered and the
  approach speed is "A_f × 20 N ≈ 10 mm/s".  The text's "(φ_fr = 0 in (9))" for the approach
  is available as ``contact_feedforward = 0`` (χ_fr still driven with φ_fd, or there would be
  no reference at all); it measured more ball lifts (the numbers in :mod:`.settings`).
* **X*_r (eq. 10-11)** is ``T χ*_r``; its rate (for Y_O) and q̈_r (for the links) are
  backward differences over the 100 Hz dynamics period; q̇_r = J⁻¹ ^O X_r.
* **Y_m = T (Sec. 4)** and φ_m = θ_m (three motion-space friction forces, eq. 4-5,
  14); the contacts are frictionless, so θ_m stays near 0 inside ±5 N, ±0.5 N m.
* **Adapted parameters (Remark 4.2: 13·6 + 4·6 = 102)** plus θ_O (13) and θ_m (3):
  118 estimates in :class:`vdc.vector_adaptation.BlockAdapter`.  Bounds ("chosen
  manually"): link and object θ within ``±(30 % |θ| + floor)`` of the plant's
  value (floors 5 % of m for m, 2 % of m (kg m) for m r, 0.01 kg m² for the rest);
  ``I*, k_c, k_v`` within ±50 %; ``d`` within ±(150, 250, 80, 20, 20, 15) N m.

Deviations (each CHOSEN, the reason in :class:`.settings.VDCSettings`)
---------------------------------------------------------------------
* the Coulomb column of eq. 19 uses ``tanh(q̇_r / 0.05 rad/s)`` instead of
  ``sign(q̇)``;
* a critically damped prefilter (τ = 0.3 s) on the motion reference;
* the feedback at 400 Hz is the exact split of the backward pass
  (:func:`vdc.multirate.split_torques`): held feed-forward + fresh
  ``K (V_r − V)`` terms with the held transforms.
"""

from __future__ import annotations

from systems.kuka.controllers.vdc.settings import GAIN_SETS, VDCSettings

__all__ = ["GAIN_SETS", "VDCSettings", "build"]


def build(params, task, settings=None, *, exact_model: bool = True, adapt: bool = True):
    """The VDC controller (``scenarios.protocols.Controller``: a :class:`vdc.assembly.GraphVDC`) for ``params``
    and ``task``.

    Parameters
    ----------
    params : systems.kuka.params.KukaParams
    task : systems.kuka.task.KukaTask
    settings : VDCSettings, optional
        Default ``GAIN_SETS["fig3"]``.
    exact_model : bool, keyword-only
        Priors equal to the plant's parameters (True) or perturbed (False; :class:`.wiring.KukaWiring`).
    adapt : bool, keyword-only
        Parameter adaptation on (True) or the estimates held at their priors.
    """
    from systems.kuka.controllers.vdc.wiring import build_graph_vdc
    from systems.kuka.params import spring_torque_nm

    if settings is None:
        settings = GAIN_SETS["fig3"]
    if not isinstance(settings, VDCSettings):
        raise ValueError(f"settings must be a VDCSettings, got {type(settings).__name__}")
    return build_graph_vdc(params, task, settings, exact_model=exact_model, adapt=adapt,
                           spring_torque=lambda q2: spring_torque_nm(params, q2))
