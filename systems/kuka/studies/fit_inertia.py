"""Fit physically consistent link masses, COMs and inertias to OCL's identified KUKA 361 model.

The identified model (:mod:`systems.kuka.identified`) gives the joint-space
mass matrix and the static torque (gravity + spring) as functions of q; it
does not give link parameters.  This study finds link parameters for the
MuJoCo model (:mod:`systems.kuka.model`, with the fixed kinematics and the
reconstructed end-effector) whose ``mj_fullM`` and ``mj_rne`` reproduce it,
by ``scipy.optimize.least_squares`` over sampled poses.

Parameters per link k: mass m_k, COM c_k (3) and the diagonal second moment
Σ_k = diag(σx, σy, σz) ≥ 0 about the COM, so that the inertia
I = tr(Σ)·1 − Σ is positive definite and satisfies the triangle
inequalities by construction; plus the rotor inertias of motors 1, 2, 4, 5, 6
(motor 3's is identified: ``Y_LS[15]``/1000).  Residuals, each scaled so
that 1 is a 2 % error: the 3×3 block of axes 1-3 and the diagonal of axes
4-6 of M (published: constant, no coupling to 1-3), the static torques of
axes 2 and 3 (scaled by the amplitude of their gravity terms, 346.8 and
29.6 N m; at random wrist angles with the weight :data:`WRIST_GRAVITY_WEIGHT`),
and weak priors (the 300 kg robot less a ≈ 70 kg fixed base; link 1's mass,
which neither M nor G sees; the wrist links' COMs near their axes).  Poses: q1 ∈ ±π, q2 ∈ [−1.2, 1.4],
q3 ∈ [−0.3, 2.6] rad (the working region), wrist at 0 and at random angles.

``python -m systems.kuka.studies.fit_inertia [--write]``: prints the fit and
its residuals; ``--write`` rewrites :mod:`systems.kuka._fitted` (the params
defaults).  Deterministic (seeded poses, fixed start).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import pathlib

import numpy as np

from systems.kuka import identified
from systems.kuka.params import KukaParams, LinkParams

#: Bounds per link: mass (kg), COM (m, per axis: low, high).
MASS_BOUNDS_KG = ((30.0, 150.0), (20.0, 160.0), (8.0, 60.0), (2.0, 15.0), (1.0, 10.0), (0.3, 5.0))
COM_BOUNDS_M = (((-0.3, 0.3), (-0.3, 0.3), (0.2, 1.0)),
                ((-0.25, 0.25), (-0.35, 0.35), (-0.6, 0.48)),
                ((-0.2, 0.2), (-0.25, 0.25), (-0.4, 0.65)),
                ((-0.1, 0.1), (-0.1, 0.1), (-0.3, 0.2)),
                ((-0.1, 0.1), (-0.1, 0.1), (-0.15, 0.15)),
                ((-0.05, 0.05), (-0.05, 0.05), (-0.05, 0.12)))
SIGMA_BOUNDS_KG_M2 = (1e-4, 8.0)
ROTOR_BOUNDS_KG_M2 = (2e-5, 3e-3)
#: Moving mass prior (kg): 300 kg robot (seed 002) less a reconstructed 70 kg fixed base.
MOVING_MASS_KG = 230.0
SEED = 20021
#: Weight of the static-torque residuals at random wrist angles: the published model has no wrist
#: dependence, any physical wrist has some; a small weight keeps the straight-wrist fit exact.
WRIST_GRAVITY_WEIGHT = 0.1


def sample_poses(n: int, rng: np.random.Generator, *, wrist: bool) -> np.ndarray:
    """``n`` poses in the working region (rad); wrist joints random if ``wrist``, else 0."""
    q = np.zeros((n, 6))
    q[:, 0] = rng.uniform(-math.pi, math.pi, n)
    q[:, 1] = rng.uniform(-1.2, 1.4, n)
    q[:, 2] = rng.uniform(-0.3, 2.6, n)
    if wrist:
        q[:, 3] = rng.uniform(-math.pi, math.pi, n)
        q[:, 4] = rng.uniform(-2.0, 2.0, n)
        q[:, 5] = rng.uniform(-math.pi, math.pi, n)
    return q


class Evaluator:
    """The plant model's M(q) and static torque for a parameter vector, by editing the compiled model."""

    def __init__(self, params: KukaParams) -> None:
        import mujoco

        from systems.kuka.model import build_model

        self.mujoco = mujoco
        self.params = params
        self.model = build_model(params)
        self.data = mujoco.MjData(self.model)
        self.bodies = [self.model.body(f"link{k}").id for k in range(1, 7)]
        self.dofs = [int(self.model.joint(f"j{k}").dofadr[0]) for k in range(1, 7)]
        self.j3 = params.drives[2]

    def set(self, x: np.ndarray) -> None:
        m = self.model
        for k, b in enumerate(self.bodies):
            mass, c, s = x[7 * k], x[7 * k + 1:7 * k + 4], x[7 * k + 4:7 * k + 7]
            m.body_mass[b] = mass
            m.body_ipos[b] = c
            m.body_iquat[b] = (1.0, 0.0, 0.0, 0.0)
            m.body_inertia[b] = (s[1] + s[2], s[0] + s[2], s[0] + s[1])
        rotors = rotor_inertias(x, self.j3.rotor_inertia_kg_m2)
        for k, dof in enumerate(self.dofs):
            m.dof_armature[dof] = rotors[k] * self.params.drives[k].gear_ratio ** 2

    def evaluate(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M (6×6), static drive torque (6,), gravity + spring) at ``q``."""
        mj, m, d = self.mujoco, self.model, self.data
        from systems.kuka.params import spring_torque_nm

        d.qpos[:] = q
        d.qvel[:] = 0.0
        mj.mj_forward(m, d)
        M = np.zeros((6, 6))
        mj.mj_fullM(m, d, M)
        tau = d.qfrc_bias.copy()  # gravity only at rest
        tau[self.dofs[1]] -= spring_torque_nm(self.params, float(q[1]))
        return M, tau


def rotor_inertias(x: np.ndarray, j3: float) -> tuple:
    r = x[42:47]
    return (r[0], r[1], j3, r[2], r[3], r[4])


def to_links(x: np.ndarray, params: KukaParams) -> tuple:
    links = []
    for k, link in enumerate(params.links):
        mass, c, s = x[7 * k], x[7 * k + 1:7 * k + 4], x[7 * k + 4:7 * k + 7]
        inertia = (s[1] + s[2], s[0] + s[2], s[0] + s[1], 0.0, 0.0, 0.0)
        links.append(dataclasses.replace(link, mass_kg=float(mass), com_m=tuple(float(v) for v in c),
                                         inertia_kg_m2=tuple(float(v) for v in inertia)))
    return tuple(links)


def start_vector(params: KukaParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x0, lo, hi = [], [], []
    for k, link in enumerate(params.links):
        ixx, iyy, izz = link.inertia_kg_m2[:3]
        half = (iyy + izz - ixx) / 2, (ixx + izz - iyy) / 2, (ixx + iyy - izz) / 2
        x0 += [link.mass_kg, *link.com_m, *(max(h, 2e-4) for h in half)]
        lo += [MASS_BOUNDS_KG[k][0], *(b[0] for b in COM_BOUNDS_M[k]), *(SIGMA_BOUNDS_KG_M2[0],) * 3]
        hi += [MASS_BOUNDS_KG[k][1], *(b[1] for b in COM_BOUNDS_M[k]), *(SIGMA_BOUNDS_KG_M2[1],) * 3]
    for k in (0, 1, 3, 4, 5):
        x0.append(params.drives[k].rotor_inertia_kg_m2)
        lo.append(ROTOR_BOUNDS_KG_M2[0])
        hi.append(ROTOR_BOUNDS_KG_M2[1])
    x0, lo, hi = np.array(x0), np.array(lo), np.array(hi)
    return np.clip(x0, lo + 1e-9, hi - 1e-9), lo, hi


def residuals(x: np.ndarray, ev: Evaluator, poses_arm: np.ndarray, poses_wrist: np.ndarray) -> np.ndarray:
    ev.set(x)
    out = []
    amp = (1.0, identified.Y_LS[11], identified.Y_LS[6] * identified.G1)
    for q in poses_arm:
        M, tau = ev.evaluate(q)
        Mp = identified.mass_matrix(q)
        tp = identified.static_torque(q)
        for i in range(3):
            for j in range(i, 3):
                out.append((M[i, j] - Mp[i, j]) / (0.02 * math.sqrt(Mp[i, i] * Mp[j, j])))
        for i in range(3, 6):
            out.append((M[i, i] - Mp[i, i]) / (0.02 * Mp[i, i]))
        for i in (1, 2):
            out.append((tau[i] - tp[i]) / (0.02 * amp[i]))
    for q in poses_wrist:
        M, tau = ev.evaluate(q)
        Mp = identified.mass_matrix(q)
        tp = identified.static_torque(q)
        for i in range(3, 6):
            out.append(0.5 * (M[i, i] - Mp[i, i]) / (0.02 * Mp[i, i]))
        for i in (1, 2):
            out.append(WRIST_GRAVITY_WEIGHT * (tau[i] - tp[i]) / (0.02 * amp[i]))
    masses = x[0:42:7]
    out.append((masses.sum() - MOVING_MASS_KG) / 10.0)
    out.append((masses[0] - 70.0) / 10.0)  # link 1: seen by neither M nor G (mass budget only)
    for k in (3, 4, 5):  # wrist COMs near the wrist axes (a weak prior: 5 cm is one unit)
        out.extend(x[7 * k + 1:7 * k + 4] / 0.05)
    return np.array(out)


def fit(params: KukaParams | None = None, *, n_arm: int = 40, n_wrist: int = 20, verbose: int = 0):
    """(links, rotor inertias, least-squares result) of the fit (deterministic)."""
    from scipy.optimize import least_squares

    params = KukaParams() if params is None else params
    rng = np.random.default_rng(SEED)
    poses_arm = np.vstack([np.zeros((1, 6)), sample_poses(n_arm, rng, wrist=False)])
    poses_wrist = sample_poses(n_wrist, rng, wrist=True)
    ev = Evaluator(params)
    x0, lo, hi = start_vector(params)
    res = least_squares(residuals, x0, bounds=(lo, hi), args=(ev, poses_arm, poses_wrist), x_scale="jac",
                        max_nfev=1000, verbose=verbose)
    return to_links(res.x, params), rotor_inertias(res.x, params.drives[2].rotor_inertia_kg_m2), res


def _tuple(v) -> str:
    return "(" + ", ".join(f"{float(a):.6g}" for a in v) + ")"


def write_fitted(links, rotors, path: pathlib.Path) -> None:
    lines = ['"""The fitted link inertial parameters and rotor inertias (written by :mod:`systems.kuka.studies.fit_inertia`).',
             "", "Do not edit by hand: ``python -m systems.kuka.studies.fit_inertia --write``",
             "rewrites this file from its least-squares fit to OCL's identified model.", '"""', "",
             "from systems.kuka.params import LinkParams", "", "FITTED_LINKS = ("]
    for link in links:
        lines.append(f"    LinkParams({link.name!r}, {_tuple(link.pos_m)}, {_tuple(link.axis)}, {link.mass_kg:.6g},")
        lines.append(f"               {_tuple(link.com_m)}, {_tuple(link.inertia_kg_m2)}),")
    lines.append(")")
    lines.append(f"FITTED_ROTOR_INERTIA_KG_M2 = {_tuple(rotors)}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="rewrite systems/kuka/_fitted.py")
    args = ap.parse_args(argv)
    links, rotors, res = fit(verbose=1)
    r = res.fun
    print(f"cost {res.cost:.4g}, max |residual| {np.max(np.abs(r)):.3g} (1 = 2 %), status {res.status}")
    for link in links:
        print(f"{link.name}: m {link.mass_kg:.3f} kg, com {_tuple(link.com_m)} m, I {_tuple(link.inertia_kg_m2[:3])}")
    print("rotor inertias", _tuple(rotors), "; moving mass", f"{sum(x.mass_kg for x in links):.1f} kg")
    if args.write:
        write_fitted(links, rotors, pathlib.Path(__file__).resolve().parents[1] / "_fitted.py")
        print("wrote systems/kuka/_fitted.py")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
