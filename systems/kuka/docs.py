"""The blocks of docs/kuka.md (seed 002), generated from the code (``python -m scenarios.docs``).

``kuka:links``: the fitted link parameters and drives (from :class:`systems.kuka.params.KukaParams`);
``kuka:dynamics``: the plant's M(q) and static torque against the published identified model over
sampled poses (the same measure as ``tests/systems/kuka/test_kuka_dynamics.py``).  Both take about a
second; the closed-loop results are the run's ``metrics.json`` (session C's tests).
"""

from __future__ import annotations

import numpy as np


def links_table() -> str:
    """The six links (mass, COM, principal inertia) and the six drives (gear, K_t, rotor, armature, friction)."""
    from systems.kuka.params import KukaParams

    p = KukaParams()
    lines = ["| link | mass (kg) | COM in link frame (m) | Ixx, Iyy, Izz about COM (kg m²) |", "|---|---|---|---|"]
    for link in p.links:
        com = ", ".join(f"{v:+.3f}" for v in link.com_m)
        inertia = ", ".join(f"{v:.3g}" for v in link.inertia_kg_m2[:3])
        lines.append(f"| {link.name} | {link.mass_kg:.2f} | ({com}) | {inertia} |")
    ee = p.end_effector
    lines.append(f"| end_effector | {ee.mass_kg:.2f} | ({', '.join(f'{v:+.3f}' for v in ee.com_m)}) | "
                 f"{', '.join(f'{v:.3g}' for v in ee.inertia_kg_m2[:3])} |")
    lines.append(f"\nMoving mass {p.total_arm_mass_kg:.1f} kg (links 1-6).\n")
    lines.append("| axis | gear N | K_t (N m/A) | rotor (kg m²) | armature J N² (kg m²) | Coulomb (N m) | "
                 "viscous (N m s/rad) | offset d (N m) | N K_t i_max (N m) |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for k, d in enumerate(p.drives, start=1):
        lines.append(f"| {k} | {d.gear_ratio:g} | {d.torque_constant_nm_a:g} | {d.rotor_inertia_kg_m2:.3g} | "
                     f"{d.armature_kg_m2:.3g} | {d.coulomb_nm:g} | {d.viscous_nm_s_rad:g} | {d.offset_nm:+g} | "
                     f"{d.torque_per_amp_nm_a * d.current_limit_a:.1f} |")
    return "\n".join(lines)


def dynamics_errors(wrist: bool, n: int = 200, seed: int = 7) -> tuple[np.ndarray, np.ndarray]:
    """(max |M − M_pub| / sqrt(M_ii M_jj) (6×6), max |τ_static − τ_pub| (6,) N m) over ``n`` sampled poses."""
    import mujoco

    from systems.kuka import identified
    from systems.kuka.params import spring_torque_nm
    from systems.kuka.plant import KukaPlant
    from systems.kuka.studies.fit_inertia import sample_poses

    plant = KukaPlant(friction=False)
    m_err, t_err = np.zeros((6, 6)), np.zeros(6)
    M = np.zeros((6, 6))
    for q in sample_poses(n, np.random.default_rng(seed), wrist=wrist):
        plant.set_state(np.concatenate((q, np.zeros(6))))
        mujoco.mj_fullM(plant.model, plant.data, M)
        tau = plant.data.qfrc_bias.copy()
        tau[1] -= spring_torque_nm(plant.params, float(q[1]))
        Mp = identified.mass_matrix(q)
        m_err = np.maximum(m_err, np.abs(M - Mp) / np.sqrt(np.outer(np.diag(Mp), np.diag(Mp))))
        t_err = np.maximum(t_err, np.abs(tau - identified.static_torque(q)))
    return m_err, t_err


def dynamics_table() -> str:
    """The reconstruction against the identified model: wrist straight and turned (200 poses each, seed 7)."""
    from systems.kuka import identified

    rows = ["| poses | max M error, axes 1-3 block | M_44, M_55, M_66 | coupling 1-3 ↔ 4-6 (published 0) | "
            "static torque axis 2 (of 346.8 N m) | axis 3 (of 29.6 N m) |", "|---|---|---|---|---|---|"]
    for wrist, label in ((False, "wrist straight (q4-6 = 0)"), (True, "wrist turned (random q4-6)")):
        m, t = dynamics_errors(wrist)
        diag = ", ".join(f"{100 * v:.2f} %" for v in np.diag(m)[3:])
        rows.append(f"| {label} | {100 * m[:3, :3].max():.2f} % | {diag} | {100 * m[:3, 3:].max():.2f} % | "
                    f"{t[1]:.2f} N m ({100 * t[1] / identified.Y_LS[11]:.2f} %) | "
                    f"{t[2]:.2f} N m ({100 * t[2] / (identified.Y_LS[6] * identified.G1):.1f} %) |")
    return "\n".join(rows)
