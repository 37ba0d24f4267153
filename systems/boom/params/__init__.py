"""Physical parameters of the test bench, one frozen dataclass per concept.

Every default is the value of Mäkinen (2016), "Modeling and control of a
single-link flexible hydraulic robot" (the thesis), with its table or equation
noted, or a documented reconstruction where the thesis figure that held the
number is missing.  This package is plain Python: the plant (``mjcf``), the
hydraulics, the FE reference and the controller all read their defaults from
here, so a number lives in exactly one place.
"""

from systems.boom.params.beam import BeamSection, BoomParams, Material, TipLoad
from systems.boom.params.geometry import ClosedChainGeometry
from vdc.rigid import RigidBodyParams
from systems.boom.params.rigid import ClosedChainBodies

__all__ = [
    "BeamSection",
    "BoomParams",
    "ClosedChainBodies",
    "ClosedChainGeometry",
    "Material",
    "RigidBodyParams",
    "TipLoad",
]
