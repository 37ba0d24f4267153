"""The boom's VDC as a graph description run by :mod:`vdc.kernel` (thesis Fig. 5.2-5.3, Sec. 5.1-5.6).

The graph (:data:`systems.boom.controllers.vdc.decomposition.GRAPH`): the ground → the closed chain (cut
{Bcc}) → the flexible link (cut {Tcc}) → the environment (the tip); the cylinder is the chain's actuator.
Each step is a per-sample function of :mod:`systems.boom.controllers.vdc.step`; :func:`vdc.kernel.build`
writes the sample from them (``boom_kernel.py``), run as Python or compiled by numba
(:class:`systems.boom.controllers.vdc.controller.VDCController`).
"""

from __future__ import annotations

from systems.boom.controllers.vdc import step as s
from systems.boom.controllers.vdc.decomposition import GRAPH
from vdc.kernel import KernelWiring

__all__ = ["WIRING"]

WIRING = KernelWiring(
    name="boom",
    graph=GRAPH,
    n_inputs=14,  # t (s), θ (rad), p_a, p_b, p_s (Pa), three gyros (rad/s), three accelerometers (m/s², 2 axes)
    measure=s.boom_measure,
    require=s.boom_require,
    contact_r=s.boom_contact,
    contact_a=s.boom_contact,
    required={"link": s.link_required, "chain": s.chain_required_step},
    actual={"link": s.link_actual, "chain": s.chain_actual_step},
    actuate=s.boom_actuate,
    adapt=s.boom_adapt,
    vpf_on=s.boom_vpf_on,
    vpf=s.boom_vpf,
    no_vpf=s.boom_no_vpf,
    record=s.boom_record,
)
