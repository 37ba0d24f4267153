"""FEM vs MuJoCo on the textbook case: a horizontal clamped-free uniform beam.

``python -m scenarios boom-modes [--length M] [--tip-mass KG] [--segments N]
[--elements E] [--timestep S] [--retune] [--json]``, also
``python -m systems.boom.studies.modes [same] [--convergence] [--markdown]``.

The beam has the project's section and material, a point tip mass at the free
end (no tip rotary inertia) and is clamped at one end.  The FE side is
:mod:`fem` (Hermite elements); the MuJoCo side is the segmented chain of
:mod:`systems.boom.model_link` with hinges tuned by :mod:`systems.boom.model_tuning`.

What is compared, and how honest each number is:

* **Frequencies** (no gravity, about the straight beam).  The hinges are
  *tuned* so that the chain's linear modes 1-3 equal the FE's; reading the
  tuned matrices back (:func:`mjcf.analysis.linear_modes`) reproduces the
  targets by construction.  This command measures MuJoCo instead:
  ``cont.`` is the continuous-time linearisation of MuJoCo's dynamics
  (``mjd_inverseFD``), ``step`` the discrete map one ``mj_step`` applies
  (``mjd_transitionFD``, λ = ln(μ)/Δt: the integrator's frequency and damping
  shift included — this is what a simulation runs), ``free`` a simulated
  small free response of each mode shape (Prony fit), a check on ``step``.
  ``step − cont.`` is the integrator's shift; it shrinks like Δt (why, with
  ``implicitfast``: docs/boom.md (studies/modes.py, "The integrator's shift")).
* **Static tip deflection** under gravity (beam weight + tip load):
  MuJoCo's nonlinear equilibrium (finite rotations) against the linear FE
  and against a nonlinear reference, the inextensible elastica of the same
  cantilever solved by shooting (:func:`elastica_cantilever`).
* **Validity range**: length and tip mass must be finite (length > 0, mass
  >= 0); the linear static deflection |δ|/L above
  :data:`LINEAR_RANGE_WARN` warns (the linear FE and the tuning's linear
  targets then differ visibly from the elastica), above
  :data:`LINEAR_RANGE_MAX` the case is refused.  A refused input is a
  one-line error and exit code 2.
* **Time step**: ``--timestep`` changes only the integration step; the model
  (modal armature, hinge stiffness and damping) stays the one tuned for the
  plant's 0.5 ms.  ``--retune`` re-derives the armature for the new step
  (the behaviour of ``PlantConfig(tuning_timestep_s=None)``).

:func:`modes_markdown` and :func:`convergence_markdown` return the docs'
tables (the latter also runs the open-loop scenarios at Δt = 0.5, 0.25,
0.125 ms).
"""

from __future__ import annotations

import argparse
import copy
import functools
import json
import math
import sys
from dataclasses import dataclass, replace

import mujoco
import numpy as np
import scipy.integrate
import scipy.optimize

import fem
from mjcf.analysis import (
    continuous_linearization,
    free_response_eigenvalue,
    solve_static_hinges,
    step_modes,
    transition_matrix,
)
from systems.boom.model_link import cantilever_spec, hinge_joint_name
from systems.boom.model import DEFAULT_SEGMENTS, DEFAULT_TIMESTEP_S, MAX_SEGMENTS, MIN_SEGMENTS
from systems.boom.model_tuning import DEFAULT_FE_ELEMENTS, HingeTuning, tune_hinges
from systems.boom.params import BoomParams, ClosedChainGeometry
from fem.constants import GRAVITY_M_S2
from systems.boom.params.constants import SAMPLE_TIME_S

N_REPORTED_MODES = 5

#: |linear static tip deflection| / length above which the case is warned about:
#: the elastica then differs from the linear FE by about 1 % (-0.21 % at the
#: thesis beam's 4.6 %).
LINEAR_RANGE_WARN = 0.10
#: ... and above which it is refused (elastica vs linear about -9 %).
LINEAR_RANGE_MAX = 0.30
#: Allowed physics steps of the textbook case (s).
MIN_TIMESTEP_S = 1e-5
MAX_TIMESTEP_S = SAMPLE_TIME_S
#: Tuning residual above which the result is flagged (the profile hit its bounds).
TUNING_RESIDUAL_WARN = 1e-6
#: The steps of the convergence tables (s).
CONVERGENCE_TIMESTEPS_S = (0.0005, 0.00025, 0.000125)


class ModelRangeError(ValueError):
    """An input outside the model's range (the CLI's one-line refusal, exit code 2)."""


@dataclass(frozen=True)
class TextbookCase:
    """Inputs of the comparison (SI).

    ``timestep_s`` is the physics step.  The model (modal armature, hinge
    tuning) is derived for :attr:`tuning_timestep_s`: the plant's 0.5 ms, or
    ``timestep_s`` itself when ``retune`` is set.
    """

    length_m: float
    tip_mass_kg: float
    segments: int = DEFAULT_SEGMENTS
    elements: int = DEFAULT_FE_ELEMENTS
    timestep_s: float = DEFAULT_TIMESTEP_S
    retune: bool = False

    def __post_init__(self) -> None:
        if not (isinstance(self.length_m, (int, float)) and math.isfinite(self.length_m) and self.length_m > 0.0):
            raise ModelRangeError(f"length must be a finite length > 0 m, got {self.length_m!r}")
        if not (isinstance(self.tip_mass_kg, (int, float)) and math.isfinite(self.tip_mass_kg)
                and self.tip_mass_kg >= 0.0):
            raise ModelRangeError(f"tip mass must be a finite mass >= 0 kg, got {self.tip_mass_kg!r}")
        if not (isinstance(self.segments, (int, np.integer)) and MIN_SEGMENTS <= self.segments <= MAX_SEGMENTS):
            raise ModelRangeError(
                f"segments must be an integer in [{MIN_SEGMENTS}, {MAX_SEGMENTS}], got {self.segments!r}")
        if not (isinstance(self.elements, (int, np.integer)) and 1 <= self.elements <= 400):
            raise ModelRangeError(f"elements must be an integer in [1, 400], got {self.elements!r}")
        if not (isinstance(self.timestep_s, (int, float)) and math.isfinite(self.timestep_s)
                and MIN_TIMESTEP_S <= self.timestep_s <= MAX_TIMESTEP_S):
            raise ModelRangeError(
                f"timestep must be in [{MIN_TIMESTEP_S:g}, {MAX_TIMESTEP_S:g}] s, got {self.timestep_s!r}")
        if not self.retune and self.timestep_s > DEFAULT_TIMESTEP_S * (1.0 + 1e-12):
            raise ModelRangeError(
                f"timestep {self.timestep_s:g} s is longer than the {DEFAULT_TIMESTEP_S:g} s the model is tuned "
                f"for (allowed: [{MIN_TIMESTEP_S:g}, {DEFAULT_TIMESTEP_S:g}] s); retune for it (--retune) to go up "
                f"to {MAX_TIMESTEP_S:g} s")

    @property
    def tuning_timestep_s(self) -> float:
        """The step the modal armature is derived for (s)."""
        return float(self.timestep_s) if self.retune else DEFAULT_TIMESTEP_S

    @classmethod
    def default(cls, **overrides) -> "TextbookCase":
        """The thesis beam: the default flexible span and the 60 kg load."""
        boom, geometry = BoomParams(), ClosedChainGeometry()
        values = dict(length_m=boom.flexible_length_m(geometry), tip_mass_kg=boom.tip.mass_kg)
        values.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**values)

    def beam(self) -> fem.BeamFE:
        boom = BoomParams()
        return fem.BeamFE(
            length_m=self.length_m,
            bending_stiffness_n_m2=boom.bending_stiffness_n_m2,
            mass_per_length_kg_m=boom.mass_per_length_kg_m,
            tip_mass_kg=self.tip_mass_kg,
        )

    def loads(self, gravity_m_s2: float = GRAVITY_M_S2) -> tuple[float, float]:
        """(distributed weight ρ g (N/m), tip weight m g (N))."""
        beam = self.beam()
        return beam.mass_per_length_kg_m * gravity_m_s2, beam.tip_mass_kg * gravity_m_s2

    def linear_tip_deflection_m(self, gravity_m_s2: float = GRAVITY_M_S2) -> float:
        """Closed-form linear tip deflection P L³/3EI + q L⁴/8EI (m, positive down)."""
        q, p = self.loads(gravity_m_s2)
        ei, length = self.beam().bending_stiffness_n_m2, self.length_m
        return p * length**3 / (3.0 * ei) + q * length**4 / (8.0 * ei)


def check_range(case: TextbookCase) -> list[str]:
    """Warnings for ``case``; raises :class:`ModelRangeError` outside the model's range."""
    ratio = case.linear_tip_deflection_m() / case.length_m
    detail = (f"length {case.length_m:g} m, tip mass {case.tip_mass_kg:g} kg: linear static tip deflection "
              f"{case.linear_tip_deflection_m():.4g} m is {100 * ratio:.3g} % of the length")
    if ratio > LINEAR_RANGE_MAX:
        raise ModelRangeError(f"{detail}; the model's range is |deflection|/length <= {100 * LINEAR_RANGE_MAX:g} % "
                              "(small-rotation beam, linear tuning targets)")
    if ratio > LINEAR_RANGE_WARN:
        return [f"{detail} (> {100 * LINEAR_RANGE_WARN:g} %): outside the linear range, the linear FE and the "
                "tuning's linear targets differ from the elastica by more than 1 %"]
    return []


# --------------------------------------------------------------------------
# The nonlinear static reference


@dataclass(frozen=True)
class Elastica:
    """Large-deflection equilibrium of the inextensible cantilever (elastica).

    Attributes
    ----------
    tip_deflection_m : float
        Transverse tip displacement z(L) (m), negative along the load.
    tip_x_m : float
        Axial tip position x(L) (m), < L (the tip moves in).
    tip_slope_rad : float
        θ(L) (rad).
    root_curvature_1_m : float
        θ'(0) = M(0)/EI (1/m).
    """

    tip_deflection_m: float
    tip_x_m: float
    tip_slope_rad: float
    root_curvature_1_m: float


def elastica_cantilever(
    length_m: float,
    bending_stiffness_n_m2: float,
    distributed_load_n_m: float,
    tip_load_n: float,
    *,
    rtol: float = 1e-12,
) -> Elastica:
    """Solve the elastica of a horizontal clamped-free beam under its weight and a tip load.

    Arc length s from the clamp, θ(s) the slope.  The section at s carries
    the weight beyond it, V(s) = q (L - s) + P, vertically, so
    EI θ'' = V(s) cos θ with θ(0) = 0 (clamp) and θ'(L) = 0 (free end); x' =
    cos θ, z' = sin θ.  Shooting on the root curvature κ0 = θ'(0) (between
    the linear value -(qL²/2 + PL)/EI and 0) with ``solve_ivp`` (DOP853)
    and ``brentq``.  Loads act along -z (positive values bend the beam down).
    """
    length, ei = float(length_m), float(bending_stiffness_n_m2)
    q, p = float(distributed_load_n_m), float(tip_load_n)
    if not (length > 0.0 and ei > 0.0 and q >= 0.0 and p >= 0.0):
        raise ValueError("elastica needs length, EI > 0 and loads >= 0")
    kappa_lin = -(0.5 * q * length**2 + p * length) / ei
    if kappa_lin == 0.0:
        return Elastica(0.0, length, 0.0, 0.0)

    def rhs(s, y):
        theta, kappa = y[0], y[1]
        c = math.cos(theta)
        return [kappa, (q * (length - s) + p) * c / ei, c, math.sin(theta)]

    def shoot(kappa0: float) -> np.ndarray:
        sol = scipy.integrate.solve_ivp(rhs, (0.0, length), [0.0, kappa0, 0.0, 0.0], method="DOP853",
                                        rtol=rtol, atol=rtol * 1e-3 * max(1.0, abs(kappa_lin) * length))
        return sol.y[:, -1]

    try:
        kappa0 = scipy.optimize.brentq(lambda k: shoot(k)[1], kappa_lin, 0.0, xtol=1e-15 * abs(kappa_lin),
                                       rtol=1e-15, maxiter=200)
    except ValueError as exc:
        raise ValueError(f"elastica: no equilibrium found between the linear root curvature and 0 ({exc})") from None
    theta, _, x, z = shoot(kappa0)
    return Elastica(float(z), float(x), float(theta), float(kappa0))


def case_elastica(case: TextbookCase, gravity_m_s2: float = GRAVITY_M_S2) -> Elastica:
    q, p = case.loads(gravity_m_s2)
    return elastica_cantilever(case.length_m, case.beam().bending_stiffness_n_m2, q, p)


# --------------------------------------------------------------------------
# The MuJoCo cantilever and its measured modes


def build_cantilever(case: TextbookCase) -> tuple[mujoco.MjModel, HingeTuning]:
    """Tuned MuJoCo cantilever for ``case``: tuned for ``case.tuning_timestep_s``, stepping at ``case.timestep_s``."""
    beam = case.beam()
    section = BoomParams().section
    try:
        tuning = tune_hinges(beam, section, segments=case.segments, timestep_s=case.tuning_timestep_s,
                             fe_elements=case.elements)
    except ValueError as exc:
        hint = "" if case.retune else f" (the model is tuned for {DEFAULT_TIMESTEP_S:g} s: --timestep S --retune)"
        raise ModelRangeError(f"length {case.length_m:g} m, tip mass {case.tip_mass_kg:g} kg: {exc}{hint}") from None
    spec = cantilever_spec(
        layout=tuning.layout,
        section=section,
        mass_per_length_kg_m=beam.mass_per_length_kg_m,
        tip_mass_kg=beam.tip_mass_kg,
        tip_inertia_kg_m2=0.0,
        hinges=tuning.hinges,
        timestep_s=case.timestep_s,
    )
    return spec.compile(), tuning


@dataclass(frozen=True)
class MeasuredModes:
    """MuJoCo's modes of a cantilever model, measured three ways (no gravity, straight pose).

    Frequencies are undamped natural frequencies |λ|/2π (Hz), ζ = -Re λ/|λ|.
    """

    continuous_hz: np.ndarray
    continuous_zeta: np.ndarray
    step_hz: np.ndarray
    step_zeta: np.ndarray
    free_hz: np.ndarray
    free_zeta: np.ndarray
    undamped_step_hz: np.ndarray
    undamped_continuous_hz: np.ndarray
    stability_number: float
    max_multiplier: float


def measure_modes(model: mujoco.MjModel, n_modes: int, *, free_response: bool = True) -> MeasuredModes:
    """Continuous linearisation, one-step transition and free response of ``model`` (a copy is changed)."""
    model = _copy_model(model)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    lin = continuous_linearization(model, data)
    cont = lin.modes()
    step = step_modes(model, data)
    n = min(n_modes, len(cont.eigenvalues), len(step.eigenvalues))
    dt = float(model.opt.timestep)
    free = np.full(n, np.nan, dtype=complex)
    if free_response:
        omega, shapes = lin.undamped_shapes()
        for j in range(n):
            free[j] = free_response_eigenvalue(model, mujoco.MjData(model), shapes[:, j], float(omega[j]))
    mu = np.linalg.eigvals(transition_matrix(model, data))
    # The same with MuJoCo's dampers off: the explicit springs' shift alone.
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
    und_cont = continuous_linearization(model, data).modes()
    und_step = step_modes(model, data)
    model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
    return MeasuredModes(
        continuous_hz=cont.frequencies_hz[:n],
        continuous_zeta=cont.damping_ratios[:n],
        step_hz=step.frequencies_hz[:n],
        step_zeta=step.damping_ratios[:n],
        free_hz=np.abs(free) / (2.0 * np.pi),
        free_zeta=-free.real / np.abs(free),
        undamped_step_hz=und_step.frequencies_hz[:n],
        undamped_continuous_hz=und_cont.frequencies_hz[:n],
        stability_number=float(np.max(cont.omega_rad_s) * dt),
        max_multiplier=float(np.max(np.abs(mu))),
    )


def _copy_model(model: mujoco.MjModel) -> mujoco.MjModel:
    return copy.copy(model)


def compare(case: TextbookCase) -> dict:
    """The ``boom-modes`` result (JSON-ready; module docstring).

    Raises :class:`ModelRangeError` (a ``ValueError``) for a case outside the
    model's range.
    """
    warnings = check_range(case)
    beam = case.beam()
    fe_model = fem.assemble(beam, case.elements)
    n_modes = min(N_REPORTED_MODES, 2 * case.elements)
    fe_modes = fem.modal_analysis(fe_model, n_modes=n_modes)
    fe_static = fem.static_deflection(fe_model, 0.0)
    elastica = case_elastica(case)

    model, tuning = build_cantilever(case)
    residual = float(max(np.max(np.abs(tuning.frequency_errors)), abs(tuning.static_error)))
    if residual > TUNING_RESIDUAL_WARN:
        warnings.append(f"the hinge tuning matches the FE targets only to {residual:.2e} (relative): "
                        "its stiffness profile hit a bound")
    m = min(n_modes, case.segments)
    measured = measure_modes(model, m)
    if measured.max_multiplier > 1.0 + 1e-9:
        warnings.append(f"the step map is unstable (max |mu| = {measured.max_multiplier:.6f})")

    data = mujoco.MjData(model)
    names = [hinge_joint_name(i) for i in range(1, case.segments + 1)]
    try:
        solve_static_hinges(model, data, names)
    except RuntimeError as exc:
        raise ModelRangeError(f"length {case.length_m:g} m, tip mass {case.tip_mass_kg:g} kg: {exc}") from None
    mujoco.mj_forward(model, data)
    mj_static = float(data.site("tip").xpos[2])

    alpha, beta = tuning.targets.rayleigh
    fe_f = np.asarray(fe_modes.frequencies_hz[:n_modes])
    fe_zeta = fem.modal_damping_ratios(2.0 * np.pi * fe_f, alpha, beta)
    lin_static = float(fe_static.tip_deflection_m)
    return {
        "case": {
            "length_m": case.length_m,
            "tip_mass_kg": case.tip_mass_kg,
            "segments": case.segments,
            "elements": case.elements,
            "timestep_s": case.timestep_s,
            "tuning_timestep_s": case.tuning_timestep_s,
            "integrator": "implicitfast",
            "bending_stiffness_n_m2": beam.bending_stiffness_n_m2,
            "mass_per_length_kg_m": beam.mass_per_length_kg_m,
        },
        "fem": {
            "frequencies_hz": fe_f.tolist(),
            "damping_ratios": np.asarray(fe_zeta).tolist(),
            "static_tip_deflection_m": lin_static,
        },
        "elastica": {
            "static_tip_deflection_m": elastica.tip_deflection_m,
            "tip_slope_rad": elastica.tip_slope_rad,
        },
        "mujoco": {
            "frequencies_hz": measured.step_hz.tolist(),
            "damping_ratios": measured.step_zeta.tolist(),
            "continuous_frequencies_hz": measured.continuous_hz.tolist(),
            "continuous_damping_ratios": measured.continuous_zeta.tolist(),
            "free_response_frequencies_hz": measured.free_hz.tolist(),
            "free_response_damping_ratios": measured.free_zeta.tolist(),
            "static_tip_deflection_m": mj_static,
            "matched_modes": int(len(tuning.targets.frequencies_hz)),
            "slowed_modes": int(tuning.slowed_modes),
            "stability_number": measured.stability_number,
            "tuning_residual": residual,
        },
        "errors": {
            "frequency_rel": (measured.step_hz / fe_f[:m] - 1.0).tolist(),
            "continuous_frequency_rel": (measured.continuous_hz / fe_f[:m] - 1.0).tolist(),
            "integrator_frequency_shift": (measured.step_hz / measured.continuous_hz - 1.0).tolist(),
            "integrator_frequency_shift_undamped": (measured.undamped_step_hz / measured.undamped_continuous_hz
                                                    - 1.0).tolist(),
            "integrator_damping_shift": (measured.step_zeta / measured.continuous_zeta - 1.0).tolist(),
            "free_response_vs_step": (measured.free_hz / measured.step_hz - 1.0).tolist(),
            "static_tip_deflection_rel": mj_static / lin_static - 1.0,
            "static_tip_deflection_rel_elastica": mj_static / elastica.tip_deflection_m - 1.0,
            "elastica_vs_linear_rel": elastica.tip_deflection_m / lin_static - 1.0,
        },
        "range": {
            "linear_deflection_ratio": case.linear_tip_deflection_m() / case.length_m,
            "warn_above": LINEAR_RANGE_WARN,
            "refuse_above": LINEAR_RANGE_MAX,
        },
        "warnings": warnings,
    }


# --------------------------------------------------------------------------
# Tables


def _e(value: float) -> str:
    return f"{value:+.1e}" if math.isfinite(value) else "-"


def format_table(result: dict) -> str:
    """Readable table of :func:`compare`'s result."""
    c = result["case"]
    fe, mj, err = result["fem"], result["mujoco"], result["errors"]
    lines = [
        f"Clamped-free beam: L = {c['length_m']:.4f} m, tip mass = {c['tip_mass_kg']:.2f} kg, "
        f"EI = {c['bending_stiffness_n_m2']:.4g} N m², ρ = {c['mass_per_length_kg_m']:.4f} kg/m",
        f"MuJoCo: {c['segments']} hinges, step dt = {c['timestep_s'] * 1e3:g} ms ({c['integrator']}), model tuned "
        f"for dt = {c['tuning_timestep_s'] * 1e3:g} ms; FEM: {c['elements']} Hermite elements",
        "Modes without gravity about the straight beam. cont.: MuJoCo's continuous-time linearisation "
        "(mjd_inverseFD);",
        "step: one mj_step (mjd_transitionFD, λ = ln μ / dt); free: simulated free response of each mode (Prony).",
        "",
        f"{'':>4} {'frequency (Hz)':^47}  {'relative error':^40}  {'damping ratio':^15}",
        f"{'mode':>4} {'FEM':>11} {'cont.':>11} {'step':>11} {'free':>11}  "
        f"{'cont-FEM':>9} {'step-cont':>9} {'(undamp.)':>9} {'step-FEM':>9}  {'FE':>7} {'step':>7}",
    ]
    m = len(mj["frequencies_hz"])
    for i, f in enumerate(fe["frequencies_hz"]):
        if i < m:
            lines.append(
                f"{i + 1:>4} {f:>#11.6g} {mj['continuous_frequencies_hz'][i]:>#11.6g} "
                f"{mj['frequencies_hz'][i]:>#11.6g} {mj['free_response_frequencies_hz'][i]:>#11.6g}  "
                f"{_e(err['continuous_frequency_rel'][i]):>9} {_e(err['integrator_frequency_shift'][i]):>9} "
                f"{_e(err['integrator_frequency_shift_undamped'][i]):>9} {_e(err['frequency_rel'][i]):>9}  "
                f"{fe['damping_ratios'][i]:>7.4f} {mj['damping_ratios'][i]:>7.4f}"
            )
        else:
            lines.append(f"{i + 1:>4} {f:>#11.6g} {'-':>11} {'-':>11} {'-':>11}")
    lines += [
        "",
        "static tip deflection under gravity (beam weight + tip load):",
        f"  linear FE          {1e3 * fe['static_tip_deflection_m']:>11.4f} mm",
        f"  elastica           {1e3 * result['elastica']['static_tip_deflection_m']:>11.4f} mm "
        f"(nonlinear reference; vs linear FE {100 * err['elastica_vs_linear_rel']:+.3f} %)",
        f"  MuJoCo equilibrium {1e3 * mj['static_tip_deflection_m']:>11.4f} mm "
        f"(vs elastica {_e(err['static_tip_deflection_rel_elastica'])}, "
        f"vs linear FE {100 * err['static_tip_deflection_rel']:+.3f} %)",
        f"  |δ|/L = {100 * result['range']['linear_deflection_ratio']:.2f} % (linear range: warns above "
        f"{100 * result['range']['warn_above']:g} %, refused above {100 * result['range']['refuse_above']:g} %)",
        "",
        f"Modes 1-{mj['matched_modes']} and the linear static deflection are the tuning targets (cont-FEM ≈ 0 by "
        "construction).",
        "step-cont is the integrator's shift at this dt; (undamp.) the same with MuJoCo's dampers off (the explicit",
        f"springs alone). {mj['slowed_modes']} high modes slowed by modal armature; "
        f"max ω·dt = {mj['stability_number']:.3f}.",
    ]
    return "\n".join(lines)


def modes_markdown(case: TextbookCase | None = None) -> str:
    """The boom-modes table of docs/boom.md (Markdown) for ``case`` (default: the thesis beam)."""
    case = TextbookCase.default() if case is None else case
    r = compare(case)
    fe, mj, err = r["fem"], r["mujoco"], r["errors"]
    n = case.segments
    lines = [
        "| mode | FEM (Hz) | MuJoCo cont. (Hz) | MuJoCo step (Hz) | free response (Hz) | cont. − FEM | "
        "step − cont. (integrator) | same, dampers off | step − FEM | ζ FE | ζ step |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for i in range(len(mj["frequencies_hz"])):
        note = "" if i < mj["matched_modes"] else " (not a target)"
        lines.append(
            f"| {i + 1} | {fe['frequencies_hz'][i]:#.6g} | {mj['continuous_frequencies_hz'][i]:#.6g} | "
            f"{mj['frequencies_hz'][i]:#.6g} | {mj['free_response_frequencies_hz'][i]:#.6g} | "
            f"{_e(err['continuous_frequency_rel'][i])}{note} | {_e(err['integrator_frequency_shift'][i])} | "
            f"{_e(err['integrator_frequency_shift_undamped'][i])} | {_e(err['frequency_rel'][i])} | "
            f"{fe['damping_ratios'][i]:.4f} | {mj['damping_ratios'][i]:.4f} |"
        )
    lines += [
        "",
        "| static tip deflection | mm | MuJoCo equilibrium vs it |",
        "|---|---|---|",
        f"| linear FE | {1e3 * fe['static_tip_deflection_m']:.3f} | "
        f"{100 * err['static_tip_deflection_rel']:+.3f} % (nonlinear vs linear) |",
        f"| elastica (nonlinear, shooting) | {1e3 * r['elastica']['static_tip_deflection_m']:.3f} | "
        f"{_e(err['static_tip_deflection_rel_elastica'])} |",
        f"| MuJoCo N = {n} static equilibrium | {1e3 * mj['static_tip_deflection_m']:.3f} | |",
    ]
    return "\n".join(lines)


# --------------------------------------------------------------------------
# Time-step convergence


def integrator_shift(case: TextbookCase, timesteps_s=CONVERGENCE_TIMESTEPS_S) -> dict:
    """Step-vs-continuous frequency and damping shift per mode for each Δt (model held fixed).

    Returns ``{"timesteps_s", "frequency_shift", "damping_shift",
    "frequency_shift_undamped"}``, arrays (n_dt, n_modes); the last with
    MuJoCo's dampers disabled (``mjDSBL_DAMPER``), i.e. the explicit springs'
    symplectic-Euler shift alone.
    """
    freq, damp, und = [], [], []
    for dt in timesteps_s:
        model, _ = build_cantilever(replace(case, timestep_s=dt))
        m = measure_modes(model, min(N_REPORTED_MODES, case.segments), free_response=False)
        freq.append(m.step_hz / m.continuous_hz - 1.0)
        damp.append(m.step_zeta / m.continuous_zeta - 1.0)
        und.append(m.undamped_step_hz / m.undamped_continuous_hz - 1.0)
    return {"timesteps_s": tuple(timesteps_s), "frequency_shift": np.array(freq), "damping_shift": np.array(damp),
            "frequency_shift_undamped": np.array(und)}


def observed_order(errors: np.ndarray, ratio: float = 2.0) -> np.ndarray:
    """log(e_k / e_{k+1}) / log(ratio) between successive halvings, per column."""
    e = np.abs(np.asarray(errors, dtype=float))
    return np.log(e[:-1] / e[1:]) / math.log(ratio)


#: Open-loop scenario metrics in the convergence table: (scenario, metric, label, scale, unit).
CONVERGENCE_METRICS = (
    ("valve-step", "extend_speed_m_s", "extend speed", 1e3, "mm/s"),
    ("valve-step", "retract_speed_m_s", "retract speed", 1e3, "mm/s"),
    ("valve-step", "hold_drift_m_s", "hold drift", 1e3, "mm/s"),
    ("valve-step", "peak_p_a_bar", "peak p_A", 1.0, "bar"),
    ("valve-step", "peak_p_b_bar", "peak p_B", 1.0, "bar"),
    ("valve-step", "x_max_m", "max stroke", 1e3, "mm"),
    ("free-vibration", "mode1_frequency_hz", "mode-1 frequency", 1.0, "Hz"),
    ("free-vibration", "mode1_damping_ratio", "mode-1 damping ratio", 1.0, "-"),
    ("free-vibration", "initial_tip_offset_mm", "initial tip offset", 1.0, "mm"),
    ("free-vibration", "piston_drift_mm", "piston drift", 1.0, "mm"),
)
#: Trajectory differences against the finest step: (scenario, series, label, scale, unit).
CONVERGENCE_SERIES = (
    ("valve-step", "x", "x(t)", 1e6, "µm"),
    ("valve-step", "p_a", "p_A(t)", 1e-5, "bar"),
    ("free-vibration", "tip_z_world", "tip z(t)", 1e6, "µm"),
)


@functools.lru_cache(maxsize=4)
def scenario_convergence(timesteps_s: tuple[float, ...] = CONVERGENCE_TIMESTEPS_S) -> dict:
    """Run ``valve-step`` and ``free-vibration`` (default options, fixed model) at each Δt.

    Returns ``{scenario: [(metrics, series), ...]}`` in the order of ``timesteps_s``.
    """
    from scenarios.runner import RunConfig, run

    out: dict = {}
    for scenario in sorted({s for s, *_ in CONVERGENCE_METRICS}):
        runs = []
        for dt in timesteps_s:
            r = run(RunConfig(scenario, write=False, record=False, plant={"timestep_s": dt}))
            runs.append((r.metrics, {k: np.asarray(v) for k, v in r.series.items()}))
        out[scenario] = runs
    return out


def convergence_markdown(case: TextbookCase | None = None,
                         timesteps_s: tuple[float, ...] = CONVERGENCE_TIMESTEPS_S) -> str:
    """The time-step convergence tables of docs/boom.md (Markdown).

    1. The cantilever (``case``, default the thesis beam): the integrator's
       frequency shift (step vs continuous) and damping-ratio shift per mode
       at each Δt, with the observed order, and the undamped shift alone.
    2. The open-loop scenarios (``valve-step``, ``free-vibration``; the
       model tuned for 0.5 ms held fixed, only the step changed): their
       metrics at each Δt, and RMS trajectory differences against the finest
       step with the order they imply (e(h) - e(h/4) over e(h/2) - e(h/4)
       = 2^p + 1).
    """
    case = TextbookCase.default() if case is None else case
    heads = " | ".join(f"Δt = {1e3 * dt:g} ms" for dt in timesteps_s)
    sep = "|---" * (len(timesteps_s) + 3) + "|"
    shifts = integrator_shift(case, timesteps_s)
    lines = [f"Cantilever (L = {case.length_m:.4g} m, {case.tip_mass_kg:g} kg, N = {case.segments}; model tuned "
             "for 0.5 ms): integrator shift, MuJoCo step vs its continuous-time linearisation",
             "", f"| mode | quantity | {heads} | observed order |", sep]
    for j in range(shifts["frequency_shift"].shape[1]):
        for label, table in (("frequency", shifts["frequency_shift"]), ("damping ratio", shifts["damping_shift"]),
                             ("frequency, dampers off", shifts["frequency_shift_undamped"])):
            col = table[:, j]
            order = observed_order(col)
            lines.append(f"| {j + 1} | {label} | " + " | ".join(_e(v) for v in col) + " | "
                         + ", ".join(f"{p:.2f}" for p in order) + " |")
    runs = scenario_convergence(tuple(timesteps_s))
    lines += ["", "Open-loop scenarios (model tuned for 0.5 ms held fixed, `--plant timestep_s=…`):", "",
              f"| scenario | metric | {heads} | Δt = {1e3 * timesteps_s[0]:g} vs {1e3 * timesteps_s[-1]:g} ms |",
              sep]
    for scenario, key, label, scale, unit in CONVERGENCE_METRICS:
        values = [float(metrics[key]) for metrics, _ in runs[scenario]]
        rel = values[0] / values[-1] - 1.0 if values[-1] != 0.0 else float("nan")
        lines.append(f"| `{scenario}` | {label} ({unit}) | " + " | ".join(f"{scale * v:.6g}" for v in values)
                     + f" | {_e(rel)} |")
    lines += ["", f"| scenario | RMS difference to Δt = {1e3 * timesteps_s[-1]:g} ms | "
              + " | ".join(f"Δt = {1e3 * dt:g} ms" for dt in timesteps_s[:-1]) + " | observed order |",
              "|---" * (len(timesteps_s) + 2) + "|"]
    for scenario, key, label, scale, unit in CONVERGENCE_SERIES:
        ref = runs[scenario][-1][1][key]
        diffs = [float(np.sqrt(np.mean((series[key] - ref) ** 2))) for _, series in runs[scenario][:-1]]
        order = ""
        if len(diffs) == 2 and diffs[1] > 0.0 and diffs[0] / diffs[1] > 1.0:
            order = f"{math.log2(diffs[0] / diffs[1] - 1.0):.2f}" if diffs[0] / diffs[1] > 2.0 else "< 0"
        lines.append(f"| `{scenario}` | {label} ({unit}) | " + " | ".join(f"{scale * d:.4g}" for d in diffs)
                     + f" | {order} |")
    return "\n".join(lines)


# --------------------------------------------------------------------------
# Command line


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``boom-modes`` options (ranges are checked by :class:`TextbookCase`, one line each)."""
    parser.add_argument("--length", type=_number, default=None, help="flexible length (m); default: the boom's span")
    parser.add_argument("--tip-mass", type=_number, default=None, help="point tip mass (kg); default 60")
    parser.add_argument("--segments", type=_integer, default=None,
                        help=f"MuJoCo hinges N in [{MIN_SEGMENTS}, {MAX_SEGMENTS}]")
    parser.add_argument("--elements", type=_integer, default=None, help="FE elements in [1, 400]")
    parser.add_argument("--timestep", type=_number, default=None,
                        help=f"physics step (s), default {DEFAULT_TIMESTEP_S:g}; changes only the integration step "
                             f"(the model stays tuned for {DEFAULT_TIMESTEP_S:g} s, so at most that)")
    parser.add_argument("--retune", action="store_true",
                        help="re-derive the modal armature for --timestep (up to 0.002 s)")
    parser.add_argument("--json", action="store_true", help="print JSON")


def case_from_args(args: argparse.Namespace) -> TextbookCase:
    """The case of parsed ``args`` (``--timestep`` / ``--retune`` optional: a parser without them works too)."""
    return TextbookCase.default(length_m=args.length, tip_mass_kg=args.tip_mass, segments=args.segments,
                                elements=args.elements, timestep_s=getattr(args, "timestep", None),
                                retune=bool(getattr(args, "retune", False)))


def command(args: argparse.Namespace) -> int:
    """Run ``boom-modes`` for parsed ``args``: 0, or 2 with a one-line error for a refused input."""
    try:
        case = case_from_args(args)
        if getattr(args, "convergence", False):
            print(convergence_markdown(case))
            return 0
        if getattr(args, "markdown", False):
            print(modes_markdown(case))
            return 0
        result = compare(case)
    except (ValueError, RuntimeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for w in result["warnings"]:
        print(f"warning: {w}", file=sys.stderr)
    print(json.dumps(result, indent=2) if args.json else format_table(result))
    return 0


class _OneLineParser(argparse.ArgumentParser):
    """Argument errors as one line on stderr, exit code 2."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def main(argv: list[str] | None = None) -> int:
    parser = _OneLineParser(prog="python -m systems.boom.studies.modes", description=__doc__.split("\n")[0])
    add_arguments(parser)
    parser.add_argument("--markdown", action="store_true", help="the Markdown tables of docs/boom.md")
    parser.add_argument("--convergence", action="store_true",
                        help="time-step convergence tables (runs valve-step and free-vibration at 3 steps)")
    return command(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
