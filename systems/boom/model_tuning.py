"""Tune the boom hinges so the segmented MuJoCo beam matches the FE beam.

The procedure is generic and lives in :mod:`mjcf.flexible_link` (five steps:
FE targets, physical mass, Chebyshev stiffness profile, modal-armature
stability, Rayleigh damping; described in docs/components.md
(mjcf/flexible_link.py, "Tuning procedure")).  This module
applies it with the boom's names and plane (:mod:`systems.boom.model_link`) and keeps the
public names the rest of the project uses.
"""

from __future__ import annotations

import fem
from systems.boom.model_link import BOOM_NAMES
from mjcf.flexible_link import (
    DEFAULT_FE_ELEMENTS,
    DEFAULT_STABILITY_NUMBER,
    XZ_PLANE,
    BoxTubeSection,
    ChainLinearization,
    FETargets,
    HingeTuning,
    SegmentLayout,
    chain_modes,
    fe_targets,
    linearize_link_chain,
    tune_link_hinges,
)
from systems.boom.params import BeamSection
from fem.constants import GRAVITY_M_S2

__all__ = [
    "DEFAULT_FE_ELEMENTS",
    "DEFAULT_STABILITY_NUMBER",
    "ChainLinearization",
    "FETargets",
    "HingeTuning",
    "chain_modes",
    "fe_targets",
    "linearize_chain",
    "tune_hinges",
]


def linearize_chain(
    beam: fem.BeamFE, section: BeamSection, layout: SegmentLayout, *, gravity_m_s2: float = GRAVITY_M_S2
) -> ChainLinearization:
    """Joint-space inertia, gravity and tip Jacobian of the clamped boom chain."""
    return linearize_link_chain(
        beam,
        BoxTubeSection.from_beam_section(section),
        layout,
        names=BOOM_NAMES,
        plane=XZ_PLANE,
        gravity_m_s2=gravity_m_s2,
    )


def tune_hinges(
    beam: fem.BeamFE,
    section: BeamSection,
    *,
    segments: int,
    timestep_s: float = 0.001,
    n_modes: int = 3,
    fe_elements: int = DEFAULT_FE_ELEMENTS,
    damping_ratios: tuple[float, float] = (0.01, 0.01),
    stability_number: float = DEFAULT_STABILITY_NUMBER,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> HingeTuning:
    """Tune N boom hinges to the FE beam (:func:`mjcf.flexible_link.tune_link_hinges`).

    Parameters
    ----------
    beam : fem.BeamFE
        The flexible span (length, EI, ρ, tip mass and tip inertia are used).
    section : params.BeamSection
        Cross-section (segment geometry and torsional inertia).
    segments, timestep_s, n_modes, fe_elements, damping_ratios, stability_number, gravity_m_s2
        As :func:`mjcf.flexible_link.tune_link_hinges`.
    """
    return tune_link_hinges(
        beam,
        BoxTubeSection.from_beam_section(section),
        segments=segments,
        names=BOOM_NAMES,
        plane=XZ_PLANE,
        timestep_s=timestep_s,
        n_modes=n_modes,
        fe_elements=fe_elements,
        damping_ratios=damping_ratios,
        stability_number=stability_number,
        gravity_m_s2=gravity_m_s2,
    )
