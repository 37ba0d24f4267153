"""VDC subsystem types: the nodes of a :class:`vdc.graph.Graph`.

Each module is one subsystem type with its frames, its velocity transforms
(the same code for measured and required velocities), its force resultant
or load distribution, and its part of the virtual power bookkeeping:

* :mod:`vdc.subsystems.rigid_object` — a rigid body between its base cut and its tip cuts (planar or spatial).
* :mod:`vdc.subsystems.triangle` — a closed chain: an actuated prismatic open chain and an unactuated
  revolute one about a joint, the internal force from the zero-torque constraints (seed 001 eq. 45-70,
  98-112).

Nothing here names a system; no MuJoCo import.
"""
