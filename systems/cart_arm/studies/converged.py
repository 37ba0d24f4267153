"""The converged reference of the cart arm(s) and the segmented plant's discretisation error.

``python -m systems.cart_arm.studies.converged [--segments N ...] [--json]``

The reference is an Euler-Bernoulli finite-element model of the *whole*
machine linearised at rest (cart, hub, arm 1[, free elbow, forearm on the
wire]), independent of the MuJoCo chain and of its hinge tuning: Hermite
elements on each arm (:func:`fem.elements.element_mass_matrix`,
:func:`fem.elements.element_stiffness_matrix`, consistent mass), written in
the arms' *absolute* transverse displacement ``u``:

* arm 1: ``u1(x) = y + θ1 x + w1(x)`` with ``w1(0) = w1'(0) = 0`` (clamped
  in the hub; the cart moves along the arm's normal at θ1 = 0);
* forearm: ``u2(s) = u1(L) + φ2 s + w2(s)``, ``w2(0) = w2'(0) = 0``, where
  ``φ2 = θ1 + w1'(L) + θ2`` is the forearm's absolute root angle, the
  coordinate the wire drives (seed 004's forearm motor on the cart; the
  elbow hinge itself is free, :mod:`systems.cart_arm.model`).

Kinetic energy ½∫ρu̇², strain energy ½∫EI w''² (the Hermite stiffness
annihilates the rigid part of u), the cart's mass with the motors' reflected
inertias I_m N_g² (1/r² on the cart) and their back-EMF and gear drag
(K_t K_b/R_a + C_v) N_g² (eq. 7/9) on y, θ1 and φ2, and the arms' structural
Rayleigh damping α∫ρẇ² + βEI∫ẇ''² on the deflections relative to each
arm's root.  The MuJoCo model's nominal 1 g hub and elbow bodies are
included.  The rigid-FE chain of :mod:`mjcf.flexible_link` converges to this
as its segments grow; :func:`convergence` measures by how much it is off at
N segments.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg

from fem.elements import element_mass_matrix, element_stiffness_matrix
from systems.cart_arm.params import CartArmParams, DCMotorParams

#: FE elements per arm of the reference (the listed modes change by < 1e-5 relative from 40 to 80).
REFERENCE_ELEMENTS = 60

#: The MuJoCo model's nominal hub and elbow body masses (kg), :func:`systems.cart_arm.model.build_spec`.
_NOMINAL_BODY_KG = 1e-3


def _beam_blocks(arm, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x nodes, M, K) of a free beam in nodal (u_i, u'_i), i = 0..n (consistent Hermite)."""
    h = arm.length_m / n
    me = element_mass_matrix(arm.mass_per_length_kg_m, h, 0.0)[1:, 1:]
    ke = element_stiffness_matrix(arm.bending_stiffness_n_m2, h)[1:, 1:]
    size = 2 * (n + 1)
    m = np.zeros((size, size))
    k = np.zeros((size, size))
    for e in range(n):
        s = slice(2 * e, 2 * e + 4)
        m[s, s] += me
        k[s, s] += ke
    return h * np.arange(n + 1), m, k


def _motor_damping(motor: DCMotorParams, transmission: float) -> float:
    """(K_t K_b/R_a + C_v) N_g² n² (eq. 7/9) in the driven coordinate's units."""
    c = motor.torque_constant_n_m_a * motor.back_emf_v_s_rad / motor.resistance_ohm + motor.viscous_drag_n_m_s_rad
    return c * (motor.gear_ratio * transmission) ** 2


@dataclass(frozen=True)
class ReferenceModel:
    """M q̈ + C q̇ + K q = 0 of the FE reference, coordinates (y, θ1, w1 nodes[, φ2, w2 nodes])."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray

    def eigenvalues(self) -> np.ndarray:
        """Continuous eigenvalues λ (1/s), by the generalised first-order problem."""
        n = self.mass.shape[0]
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-self.stiffness, -self.damping]])
        b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), self.mass]])
        return scipy.linalg.eigvals(a, b)


def reference_model(params: CartArmParams, *, elements: int = REFERENCE_ELEMENTS) -> ReferenceModel:
    """The FE reference of ``params`` (one arm or articulated) at rest, motors at 0 V."""
    if not (isinstance(elements, int) and elements >= 2):
        raise ValueError(f"elements must be an integer >= 2, got {elements!r}")
    arms = (params.arm, params.forearm) if params.articulated else (params.arm,)
    nw = 2 * elements  # clamped deflection DOFs per arm (nodes 1..n)
    # Coordinates z: y, θ1, w1 (nw), [φ2, w2 (nw)].
    nz = 2 + nw + ((1 + nw) if params.articulated else 0)
    m = np.zeros((nz, nz))
    k = np.zeros((nz, nz))
    c = np.zeros((nz, nz))
    alpha, beta = params.arm.rayleigh
    root = np.zeros(nz)  # the nodal u of the previous arm's tip (deflection row), for the forearm's root
    for a, arm in enumerate(arms):
        x, mb, kb = _beam_blocks(arm, elements)
        base = 2 if a == 0 else 3 + nw
        rigid_angle = 1 if a == 0 else 2 + nw
        # T maps z to the free beam's nodal (u_i, u'_i); W to its clamped deflection (w_i, w'_i).
        t = np.zeros((2 * (elements + 1), nz))
        wmap = np.zeros((2 * (elements + 1), nz))
        if a == 0:
            origin = np.zeros(nz)
            origin[0] = 1.0
        else:
            origin = root
        for i in range(elements + 1):
            t[2 * i] = origin
            t[2 * i, rigid_angle] += x[i]
            t[2 * i + 1, rigid_angle] = 1.0
            if i > 0:
                t[2 * i, base + 2 * (i - 1)] += 1.0
                t[2 * i + 1, base + 2 * (i - 1) + 1] += 1.0
                wmap[2 * i, base + 2 * (i - 1)] = 1.0
                wmap[2 * i + 1, base + 2 * (i - 1) + 1] = 1.0
        m += t.T @ mb @ t
        k += wmap.T @ kb @ wmap
        c += wmap.T @ (alpha * mb + beta * kb) @ wmap
        root = t[2 * elements].copy()
        if a == 0:
            tip1 = root.copy()
    cart, hub = 0, 1
    cm, am, fm = params.cart_motor, params.arm_motor, params.forearm_motor
    r = params.pulley_radius_m
    m[cart, cart] += params.total_cart_mass_kg + _NOMINAL_BODY_KG + cm.rotor_inertia_kg_m2 * cm.gear_ratio**2 / r**2
    m[hub, hub] += am.rotor_inertia_kg_m2 * am.gear_ratio**2
    c[cart, cart] += _motor_damping(cm, 1.0 / r)
    c[hub, hub] += _motor_damping(am, 1.0)
    if params.articulated:
        phi2 = 2 + nw
        elbow_mass = params.elbow_mass_kg + _NOMINAL_BODY_KG
        m += elbow_mass * np.outer(tip1, tip1)
        nwire = params.elbow_ratio
        m[phi2, phi2] += nwire**2 * fm.rotor_inertia_kg_m2 * fm.gear_ratio**2
        c[phi2, phi2] += _motor_damping(fm, nwire)
    return ReferenceModel(mass=0.5 * (m + m.T), damping=0.5 * (c + c.T), stiffness=0.5 * (k + k.T))


def reference_eigenvalues(params: CartArmParams, *, elements: int = REFERENCE_ELEMENTS) -> np.ndarray:
    """Continuous eigenvalues (1/s) of :func:`reference_model`."""
    return reference_model(params, elements=elements).eigenvalues()


def _listed(lam: np.ndarray, articulated: bool):
    from systems.cart_arm.studies.fit import TABLE1, TABLE2, match

    return match(lam, TABLE2 if articulated else TABLE1)


@dataclass(frozen=True)
class Convergence:
    """The segmented plant against the FE reference, the listed (Table 1/2) eigenvalues.

    Attributes
    ----------
    segments : int
    articulated : bool
    real_error : ndarray
        Relative error of the real poles (-), table order.
    frequency_error : ndarray
        Relative error of the flexible frequencies (-).
    damping_error : ndarray
        Damping ratio difference, plant − reference (-, absolute).
    reference_frequencies_rad_s, reference_damping_ratios : ndarray
    """

    segments: int
    articulated: bool
    real_error: np.ndarray
    frequency_error: np.ndarray
    damping_error: np.ndarray
    reference_frequencies_rad_s: np.ndarray
    reference_damping_ratios: np.ndarray

    @property
    def worst(self) -> float:
        """Largest |relative error| of the real poles and frequencies (-)."""
        return float(np.max(np.abs(np.concatenate([self.real_error, self.frequency_error]))))


def convergence(segments: int, *, articulated: bool, params: CartArmParams | None = None) -> Convergence:
    """The plant's exact linearisation at ``segments`` (:func:`systems.cart_arm.studies.fit.linear_pieces`)
    against :func:`reference_eigenvalues`, both at ``params`` (default: the shipped values)."""
    from systems.cart_arm.studies.fit import FitParameters, linear_pieces

    base = CartArmParams() if params is None else params
    p = replace(base, articulated=articulated)
    plant = _listed(linear_pieces(articulated, segments=segments, base=p).eigenvalues(FitParameters.from_params(p)),
                    articulated)
    ref = _listed(reference_eigenvalues(p), articulated)
    return Convergence(
        segments=int(segments),
        articulated=articulated,
        real_error=plant.real / ref.real - 1.0,
        frequency_error=plant.frequencies_rad_s / ref.frequencies_rad_s - 1.0,
        damping_error=plant.damping_ratios - ref.damping_ratios,
        reference_frequencies_rad_s=ref.frequencies_rad_s,
        reference_damping_ratios=ref.damping_ratios,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.cart_arm.studies.converged",
                                     description=__doc__.split("\n")[0])
    parser.add_argument("--segments", type=int, nargs="+", default=[10, 12, 14, 16, 20, 30])
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    args = parser.parse_args(argv)
    rows = []
    for articulated in (False, True):
        for n in args.segments:
            c = convergence(n, articulated=articulated)
            rows.append({"system": "articulated" if articulated else "one arm", "segments": n,
                         "real_error_pct": [float(100 * v) for v in c.real_error],
                         "frequency_error_pct": [float(100 * v) for v in c.frequency_error],
                         "damping_error_pts": [float(100 * v) for v in c.damping_error],
                         "reference_frequencies_rad_s": [float(v) for v in c.reference_frequencies_rad_s],
                         "reference_damping_pct": [float(100 * v) for v in c.reference_damping_ratios],
                         "worst_pct": 100 * c.worst})
    if args.json:
        json.dump(rows, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    for r in rows:
        print(f"{r['system']:12s} N={r['segments']:3d}  worst {r['worst_pct']:5.2f} %  real "
              + " ".join(f"{v:+.2f}" for v in r["real_error_pct"]) + "  freq "
              + " ".join(f"{v:+.2f}" for v in r["frequency_error_pct"]) + " %  ζ "
              + " ".join(f"{v:+.3f}" for v in r["damping_error_pts"]) + " pts")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
