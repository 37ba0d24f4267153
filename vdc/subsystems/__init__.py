"""VDC subsystem types: the nodes of a :class:`vdc.graph.Graph`.

Each module is one subsystem type with its frames, its velocity transforms
(the same code for measured and required velocities), its force resultant
or load distribution, and its part of the virtual power bookkeeping:

* :mod:`vdc.subsystems.rigid_object` — a rigid body between its base cut and its tip cuts (planar or spatial).
* :mod:`vdc.subsystems.triangle` — a closed chain: an actuated prismatic open chain and an unactuated
  revolute one about a joint, the internal force from the zero-torque constraints (seed 001 eq. 45-70,
  98-112).
* :mod:`vdc.subsystems.closed_chain` — the four-link closed chain of thesis Sec. 5.3-5.5 (a link on a pivot,
  driven by a cylinder; zero-mass objects, load distribution eq. 5.66-5.74, internal force eq. 5.75-5.80),
  per-sample functions and a graph node.
* :mod:`vdc.subsystems.flexible_link` — a flexible link as a graph node (thesis Sec. 5.2, 5.5), and
  :mod:`vdc.subsystems.beam_recursion`, its backward spatial recursion (eq. 5.13-5.21).
* :mod:`vdc.subsystems.cylinder` — a hydraulic cylinder's law with its parameter adaptation (seed 001
  eq. 113-126), an actuator at a closed chain's prismatic joint; :mod:`vdc.subsystems.valve_cylinder` —
  thesis Sec. 5.6's law of a valve-controlled cylinder (friction compensation, valve inverse, one
  compiled sample).
* :mod:`vdc.subsystems.rigid_body` — the spatial rigid body's dynamics: the 13-parameter regressor
  (seed 002 eq. 12), the required net force (seed 001 eq. 7), its planar reduction, the net force and
  virtual power flows at its cutting points.
* :mod:`vdc.subsystems.open_chain` — base-fixed open chain of rigid links with revolute electric joints
  (seed 002 eq. 15-21): forward pass of (required) velocities, backward pass of (required) forces, the
  joint law.
* :mod:`vdc.subsystems.contact` — object with a unilateral constraint: ``T``, ``Y_f``, ``Y_f#``, ``Ω``
  (seed 002 eq. 2-7) and the hybrid required velocity with filtered contact forces (seed 002 eq. 24-27;
  seed 001 eq. 33-40); :mod:`vdc.subsystems.hybrid_object` — those pieces as one per-sample state
  (η, χ_fr, the previous χ*_r) in the order the equations need.

The modules are imported on demand (this package imports none of them); every function works on
floats and numpy arrays (no dicts, no state), so that a per-sample pass can be compiled from the same
source.  Nothing here names a system; no MuJoCo import.
"""
