"""Gain sets, signal-conditioning and model options of the controllers.

Everything that is *tuned* (as opposed to *modelled*) lives here, in frozen
dataclasses selectable by name:

* :class:`VDCGains` — the control gains of Table 6.4 (thesis Sec. 6.3) plus
  the flexible-link discretisation (N = 5 sections, k_v = 0, ΔT = 2 ms).
  ``"thesis"`` is Table 6.4 verbatim; ``"tuned"`` is the closed-loop set
  for the project's plant (:data:`TUNED_GAINS`, chosen by ``python -m
  vdc.tune_vdc``), meant to run with the ``"regularised"`` conditioning.
* :class:`SignalConditioning` — the filters of Appendix A, Table 2, each one
  switchable, and how the flexible link's derivatives are formed.
  ``"thesis"`` is Table 2 with the printed backward differences;
  ``"regularised"`` keeps Table 2's GMA filters, forms the flexible
  link's rates and accelerations with less noise gain and low-passes the
  link's root forces f_B, m_B at 6 Hz (see :class:`SignalConditioning`).
* :class:`VDCOptions` — the switchable model features that go beyond the
  printed equations (tip-load feed-forward, beam gravity, friction
  compensation, ...), each documented where it is used.

GMA phase lag.  Eq. 6.3 with α = 0.04 at h = 2 ms is a first-order lag with
time constant ``-h/ln(1-α)`` ≈ 49 ms (corner 3.3 Hz); at the 1.2 Hz first
bending mode it already costs ~20° of phase.  The thesis applies it to the
pressures, the piston forces and the piston velocities (Table 2).  That is
kept as the default.  Each filter can be switched off, but note that the
GMA on ẋ is what keeps the K_x loop stable: with Table 6.4's K_x the
static velocity-loop gain ``K_x x_a / A_a`` is ~2, and the eq. 6.2 estimate
of θ̇ behind ẋ is 2.5 samples late, so without the low-pass the loop
oscillates at high frequency (observed on the project's plant).

Units: SI throughout (N, m, s, rad, Pa, V); the unit of each gain is given
on its field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from systems.boom.params.constants import SAMPLE_TIME_S

__all__ = [
    "CONDITIONING_SETS",
    "GAIN_SETS",
    "OPTION_SETS",
    "SignalConditioning",
    "VDCGains",
    "VDCOptions",
    "get_conditioning",
    "get_gains",
    "get_options",
]

_Diag3 = tuple[float, float, float]


def _check_nonneg(obj: object, *names: str) -> None:
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0.0:
            raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")


def _check_diag(obj: object, *names: str) -> None:
    for name in names:
        v = getattr(obj, name)
        if len(v) != 3 or not all(isinstance(e, (int, float)) and math.isfinite(e) and e >= 0.0 for e in v):
            raise ValueError(f"{name} must be three finite numbers >= 0 (diag of K_A), got {v!r}")


@dataclass(frozen=True)
class VDCGains:
    """Control gains of the VDC (thesis Table 6.4) and the link discretisation.

    Closed chain / actuator (Sec. 5.5-5.6)
    --------------------------------------
    k_fp : float
        K_Fp of eq. 5.149 (m² s⁻¹ N⁻¹): force-error gain, 5e-8.
    k_x : float
        K_x of eq. 5.149 (m): piston-velocity-error gain, 0.025.
    lambda_x : float
        λ_x of eq. 5.150 (1/s): position gain of the required piston
        velocity, 6.
    k_b1, k_b11, k_b21, k_b22 : (float, float, float)
        Diagonals ``(k_x, k_y, k_z)`` of the planar K_A of eq. 5.104-5.107
        (N s/m, N s/m, N m s/rad), all 0 in Table 6.4.

    Flexible link (Sec. 5.2)
    ------------------------
    k_fv, k_fi : float
        k_fv (N s/m) and k_fI (N/m) of eq. 5.25: 19.3 and 0.6.
    k_mv, k_mi : float
        k_mv (N m s/rad) and k_mI (N m/rad) of eq. 5.26: 5 and 5.
    k_fb : float
        k_fB of eq. 5.27 (N s/m): 204.
    k_mb : float
        k_mB of eq. 5.28 (N m s/rad): 2022.
    lambda_f, lambda_m : float
        λ_f, λ_m of eq. 5.23-5.24 (1/s): 180 and 180.
    k_v : float
        k_v of eq. 5.8 (N s/m²): 0 ("ẏ(x, t) for x in (0, l) is not
        available", Sec. 5.2.4).
    n_sections : int
        N of Sec. 5.2.3: 5 (Sec. 6.3).
    sample_time_s : float
        The sample time the set was tuned for (ΔT of eq. 5.13), 2 ms
        (Sec. 6.3).  The controller's own ``sample_time_s`` is what it uses;
        it warns when the two differ.

    Beyond the thesis (off in Table 6.4's set)
    ------------------------------------------
    k_ix : float
        Integral gain of the piston-position error in the required velocity
        (1/s²): ``ẋ_r = ẋ_d + λ_x (x_d - x) + k_ix ∫(x_d - x) dt`` (5.150
        extended).  Removes the steady angle error the eq. 5.150 loop leaves
        against friction, the valve's leakage and the tip loop's bias.
    ix_limit_m_s : float
        Anti-windup: the integral term is clamped to ± this velocity (m/s);
        it also stops integrating while the valve is saturated in the
        direction that would grow it.
    tip_reference : {"static", "modal"}
        The flexible link's tip target: ``"static"`` is the thesis' rigid line
        plus the static sag (Sec. 5.2.4); ``"modal"`` adds the first mode's
        response to the joint command (:mod:`systems.boom.controllers.vdc.reference`).
    tip_reference_zeta : float
        ζ of that reference model (-).
    path_feedforward : bool
        Lead the joint on the path by the first-mode inversion so that the
        tip follows the path (:mod:`systems.boom.controllers.vdc.reference`; needs ``"modal"``).
    """

    k_fp: float = 5e-8
    k_x: float = 0.025
    lambda_x: float = 6.0
    k_b1: _Diag3 = (0.0, 0.0, 0.0)
    k_b11: _Diag3 = (0.0, 0.0, 0.0)
    k_b21: _Diag3 = (0.0, 0.0, 0.0)
    k_b22: _Diag3 = (0.0, 0.0, 0.0)
    k_fv: float = 19.3
    k_mv: float = 5.0
    k_fi: float = 0.6
    k_mi: float = 5.0
    k_fb: float = 204.0
    k_mb: float = 2022.0
    lambda_f: float = 180.0
    lambda_m: float = 180.0
    k_v: float = 0.0
    n_sections: int = 5
    sample_time_s: float = SAMPLE_TIME_S
    k_ix: float = 0.0
    ix_limit_m_s: float = 0.005
    tip_reference: str = "static"
    tip_reference_zeta: float = 0.3
    path_feedforward: bool = False

    def __post_init__(self) -> None:
        _check_nonneg(self, "k_fp", "k_x", "lambda_x", "k_fv", "k_mv", "k_fi", "k_mi",
                      "k_fb", "k_mb", "lambda_f", "lambda_m", "k_v", "k_ix", "ix_limit_m_s",
                      "tip_reference_zeta")
        if self.tip_reference not in ("static", "modal"):
            raise ValueError(f"tip_reference must be 'static' or 'modal', got {self.tip_reference!r}")
        if not isinstance(self.path_feedforward, bool):
            raise ValueError(f"path_feedforward must be a bool, got {self.path_feedforward!r}")
        if self.path_feedforward and self.tip_reference != "modal":
            raise ValueError("path_feedforward needs tip_reference='modal' (the lead bends the beam the "
                             "modal tip target expects)")
        _check_diag(self, "k_b1", "k_b11", "k_b21", "k_b22")
        if isinstance(self.n_sections, bool) or not isinstance(self.n_sections, int) or self.n_sections < 1:
            raise ValueError(f"n_sections must be an integer >= 1, got {self.n_sections!r}")
        if not (math.isfinite(self.sample_time_s) and self.sample_time_s > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {self.sample_time_s!r}")

    def with_(self, **changes: object) -> "VDCGains":
        """A copy with some fields replaced (``dataclasses.replace``)."""
        return replace(self, **changes)


@dataclass(frozen=True)
class SignalConditioning:
    """Filters of Appendix A, Table 2 (each switchable).

    Attributes
    ----------
    gma_alpha : float
        α_gma of eq. 6.3 (0.04, Sec. 6.2).
    gma_p_s, gma_p_a, gma_p_b : bool
        GMA on the supply / chamber-A / chamber-B transducer pressures.  The
        filtered pressures feed the valve inverse (eq. 5.148).
    gma_f_p : bool
        GMA on the measured piston force f_p = A_a p_a - A_b p_b (eq. 5.140),
        which is formed from the *raw* transducer pressures (Table 2 lists
        p_a, p_b and f_p separately; forming f_p from already filtered
        pressures and filtering again would double the lag).
    gma_f_pr : bool
        GMA on the required piston force f_pr (eq. 5.151).  ḟ_pr is the eq. 6.2
        derivative of the (possibly filtered) f_pr.
    gma_xdot_r : bool
        GMA on the required piston velocity ẋ_r (eq. 5.150) used by the
        actuator's K_x term.  The closed chain's required velocities use the
        unfiltered ẋ_r so that their analytic time derivative is consistent.
    gma_xdot : bool
        GMA on the piston velocity ẋ = (∂x/∂q) θ̇ (eq. 5.37) used by the
        actuator (K_x term, Y_c θ_c, friction state).
    tip_rates : {"derivative", "observer"}
        ẏ(l, t) and ẏ'(l, t): the eq. 6.2 derivative estimator of the tip arc
        ``Lθ + ŷ_t`` and tip angle ``θ + φ̂_t`` (Table 2, the thesis), or
        ``Lθ̇ + dŷ_t/dt``, ``θ̇ + dφ̂_t/dt`` from the observer's rates.
    desired_tip_rates : {"derivative", "analytic"}
        ẏ_d(l, t) and ẏ'_d(l, t): eq. 6.2 on the desired tip arc / angle
        (Table 2), or the exact chain rule of the trajectory.
    tip_accel : {"backward", "derivative", "analytic"}
        ÿ_r(l), ÿ'_r(l) (the required tip accelerations of step 1, eq. 5.15,
        and of the tip-load feed-forward): the backward difference of
        ẏ_r(l), ẏ'_r(l) (eq. 5.13, the thesis), the eq. 6.2 estimator of them,
        or the time derivative of eq. 5.23-5.24 taken analytically,
        ``ÿ_d(l) + λ_f (ẏ_d(l) - ẏ(l))`` (as the closed chain does for ẍ_r).
    section_rates : {"backward", "derivative"}
        ẏ_r, ÿ_r at the interior sections (step 3, eq. 5.20-5.21) and
        ẏ'_r(0): backward differences (the thesis) or the eq. 6.2 estimator.
    tip_angle_source : {"encoder", "observer"}
        The θ (and, with ``tip_rates="observer"``, θ̇) in the tip arc
        ``y(l) = Lθ + ŷ_t`` and tip angle ``y'(l) = θ + φ̂_t``: the quantised
        encoder (the thesis) or the observer's filtered θ̂, θ̂̇ when its
        estimate carries them (``theta_rad``, ``theta_rate_rad_s`` of
        :class:`systems.boom.controllers.vdc.observer.ObserverEstimate`; otherwise the encoder).  The
        root (``ẏ(0) = l0 θ̇``) and the closed chain always use the encoder.
    root_filter_hz, root_filter_zeta : float
        Corner (Hz; 0 = off, Table 2) and damping ratio of a 2nd-order
        low-pass (:class:`systems.boom.controllers.vdc.flexible_link.SecondOrderLowPass`) on the root
        forces f_B, m_B of eq. 5.27-5.28 before they are carried to the
        closed chain (5.29-5.31).  Not in the thesis (its Table 2 filters
        the actuator signals only).  Why it is needed: the link's
        contribution to the cylinder force contains the *time derivative*
        of the required tip force (``ẏ'_r(0)`` of the recursion holds
        ``(l²/2EI)(1 - 1/N) ḟ_Tr``, and ``f_Tr ∋ m_tip λ_f (ẏ_d(l) - ẏ(l))``),
        i.e. the observed tip *acceleration* times ``k_mB λ_f m_tip``.  That
        term is what damps the first bending mode (see :data:`TUNED_GAINS`),
        but its gain grows with ω²: at the plant's second mode (17.7 Hz,
        1 % damping) it is (17.7/1.1)² ≈ 260× larger than at the first, and
        without a low-pass the loop goes unstable at 16-17 Hz (measured:
        Table 6.4 with ``"regularised"`` and no filter saturates the valve
        38 % of measurement 1).  A Butterworth low-pass at 6 Hz costs 15° of
        phase at 1.1 Hz and divides the 17.7 Hz gain by ~9 (on top of the
        GMA of f_pr).  At 4.5 Hz the first-mode damping is too late
        (measurement 2 chatters); above 6 Hz the second mode leaks: the
        > 8 Hz content of u doubles at 10 Hz, and at 12 Hz the 72 kg variant
        of measurement 1 and measurement 2 are unstable (``vdc.tune_vdc``).

    Noise.  The backward recursion solves the beam equation from the tip to
    the root, which is ill-posed (components of frequency ω grow like
    ``exp(l (ρω²/EI)^¼)``), and eq. 5.20-5.21 difference positions that
    contain ``Δx³ f_Tr/EI`` twice in time.  With the thesis settings a white
    1 N noise on f_Tr gives ~90 N rms on f_Br (N = 5, 2 ms), and the encoder
    quantisation (0.009°, eq. 6.1) alone, through λ_f = 180 s⁻¹ and the
    backward difference of ẏ_r(l), gives f_B, m_B of 10⁴-10⁵ N (N m) rms.
    ``"regularised"`` (eq. 6.2 in step 3, analytic tip accelerations,
    observer θ̂ and rates for the tip) removes most of that; see
    :mod:`systems.boom.controllers.vdc.flexible_link`.
    """

    gma_alpha: float = 0.04
    gma_p_s: bool = True
    gma_p_a: bool = True
    gma_p_b: bool = True
    gma_f_p: bool = True
    gma_f_pr: bool = True
    gma_xdot_r: bool = True
    gma_xdot: bool = True
    tip_rates: str = "derivative"
    desired_tip_rates: str = "derivative"
    tip_accel: str = "backward"
    section_rates: str = "backward"
    tip_angle_source: str = "encoder"
    root_filter_hz: float = 0.0
    root_filter_zeta: float = 1.0 / math.sqrt(2.0)

    def __post_init__(self) -> None:
        if not 0.0 < self.gma_alpha <= 1.0:
            raise ValueError(f"gma_alpha must be in (0, 1], got {self.gma_alpha!r}")
        for f in fields(self):
            if f.name.startswith("gma_") and f.name != "gma_alpha":
                if not isinstance(getattr(self, f.name), bool):
                    raise ValueError(f"{f.name} must be a bool, got {getattr(self, f.name)!r}")
        if self.tip_rates not in ("derivative", "observer"):
            raise ValueError(f"tip_rates must be 'derivative' or 'observer', got {self.tip_rates!r}")
        if self.desired_tip_rates not in ("derivative", "analytic"):
            raise ValueError(
                f"desired_tip_rates must be 'derivative' or 'analytic', got {self.desired_tip_rates!r}"
            )
        if self.tip_accel not in ("backward", "derivative", "analytic"):
            raise ValueError(
                f"tip_accel must be 'backward', 'derivative' or 'analytic', got {self.tip_accel!r}"
            )
        if self.tip_angle_source not in ("encoder", "observer"):
            raise ValueError(
                f"tip_angle_source must be 'encoder' or 'observer', got {self.tip_angle_source!r}"
            )
        if self.section_rates not in ("backward", "derivative"):
            raise ValueError(f"section_rates must be 'backward' or 'derivative', got {self.section_rates!r}")
        for name in ("root_filter_hz", "root_filter_zeta"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{name} must be a finite number, got {v!r}")
        if not 0.0 <= self.root_filter_hz < 250.0:
            raise ValueError(f"root_filter_hz must be in [0, 250) Hz (0 = off), got {self.root_filter_hz!r}")
        if not self.root_filter_zeta > 0.0:
            raise ValueError(f"root_filter_zeta must be > 0, got {self.root_filter_zeta!r}")


@dataclass(frozen=True)
class VDCOptions:
    """Switchable model features (defaults: on; see the controller docstring).

    Attributes
    ----------
    tip_load_feedforward : bool
        Add the known tip-load force/moment to f_Tr, m_Tr ("f_T measurable"
        design, eq. 5.162-5.163): ``m_tip (ÿ_r(l) + g cos y'(l))`` and
        ``I_t ÿ'_r(l)``.  Sec. 5.2: "the load mass ... is incorporated into
        f_T and m_T".
    beam_gravity : bool
        Add the beam's own transverse weight ``ρ g cos θ`` to eq. 5.8 /
        5.15 (the printed 5.3 has no gravity, the 22 kg beam then lacks
        ~15 % of the static root moment).
    friction_compensation : bool
        f_f = Y_f θ_f in f_pr (eq. 5.151); off: f_pr = f_cr.
    compute_vpf : bool
        Build the "actual" force vectors and every virtual power flow each
        step (for the record only; they do not change u).
    static_axial_gravity : bool
        Include the P-δ softening by the axial weight ``g sin θ`` in the
        static deflection of the desired tip (:class:`systems.boom.controllers.vdc.flexible_link.StaticDeflectionTable`),
        consistent with the tip observer's model; off, the desired tip lacks
        3.7-5.2 mm of sag and the tip objective pulls the boom ~0.05° low.
    static_table_step_deg : float
        Angle step of the static-deflection table (deg).
    fe_elements : int
        Hermite elements of the controller's FE model for the static table.
    """

    tip_load_feedforward: bool = True
    beam_gravity: bool = True
    friction_compensation: bool = True
    compute_vpf: bool = True
    static_axial_gravity: bool = True
    static_table_step_deg: float = 0.5
    fe_elements: int = 20

    def __post_init__(self) -> None:
        for name in ("tip_load_feedforward", "beam_gravity", "friction_compensation",
                     "compute_vpf", "static_axial_gravity"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be a bool, got {getattr(self, name)!r}")
        if not (math.isfinite(self.static_table_step_deg) and 0.0 < self.static_table_step_deg <= 10.0):
            raise ValueError(f"static_table_step_deg must be in (0, 10], got {self.static_table_step_deg!r}")
        if isinstance(self.fe_elements, bool) or not isinstance(self.fe_elements, int) or self.fe_elements < 1:
            raise ValueError(f"fe_elements must be an integer >= 1, got {self.fe_elements!r}")


THESIS_GAINS = VDCGains()

#: Closed-loop set for the project's plant (``python -m vdc.tune_vdc``), to be
#: used with the ``"regularised"`` conditioning (root-force low-pass at 6 Hz).
#: Changes against Table 6.4 (all other values are Table 6.4's):
#:
#: * ``k_mb`` 2022 → 3500 N m s/rad.  The first bending mode (1.1 Hz) is damped
#:   through 5.28: the recursion's required root slope ``y'_r(0)`` contains
#:   the bending ``(l²/2EI)(1 - 1/N) f_Tr`` that the required tip force
#:   needs, and with the tip-load term ``f_Tr ∋ m_tip λ_f (ẏ_d(l) - ẏ(l))``
#:   its rate ``ẏ'_r(0)`` holds ``-κ λ_f ÿ(l)``, κ = 0.8 l² m_tip/(2EI) ≈
#:   5e-3 s²/m.  For the first mode ``-ÿ(l) ≈ ω₁² y_t``, so
#:   ``k_mB (ẏ'_r(0) - θ̇)`` is a moment ``k_mB κ λ_f ω₁² y_t`` that turns the
#:   boom *towards* its deflected tip; through the actuator's velocity loop
#:   (``f_p ≈ f_pr + (K_x/K_Fp)(ẋ_r - ẋ)``, i.e. a rotational damper
#:   C = (K_x/K_Fp)(∂x/∂q)² ≈ 1.1e5 N m s/rad) it becomes a root rate
#:   ``θ̇ ≈ (k_mB κ λ_f ω₁²/C) y_t``, and a tip mass on a root moving as
#:   ``θ̇ = K y_t`` has damping ratio ``ζ = L K/(2 ω₁)``.  Table 6.4's
#:   product k_mB λ_f = 3.6e5 gives ζ ≈ 0.3 by this estimate; measurement 2
#:   (a 1 Hz sine next to the mode) needs k_mB λ_f ≳ 4.5e5 to stay free of
#:   a 17 Hz chatter, and above ~1.5e6 the noise reaching the valve grows;
#:   3500 × 180 = 6.3e5 (ζ ≈ 0.4) sits in between (margins: tune_vdc).
#: * ``lambda_m`` 180 → 20 1/s.  The tip-*slope* objective 5.24 acts the other
#:   way: ``k_mB λ_m (y'_d(l) - y'(l))`` contains ``-k_mB λ_m φ_t`` with
#:   ``φ_t ≈ 1.5 y_t/l`` for the first mode, a moment turning the boom *away*
#:   from its deflected tip (anti-damping, -1.4e5 N m per m of tip
#:   deflection with Table 6.4, more than the damping term).  λ_m = 20 keeps
#:   the slope objective (λ_m > 0) with a tenth of that.
#: * ``lambda_x`` 6 → 9 1/s (5.150).  The boom-angle loop; the tip loop's
#:   strong tip-velocity term slows the boom on the path, a higher λ_x
#:   recovers the tracking (RMS 0.091° → 0.075° on measurement 1); 18
#:   passes the same checks (0.051°) but is kept in reserve.
#:
#: Kept: K_Fp, K_x (K_x × 2 destabilises the second mode through the GMA-lagged
#: velocity loop on its own), k_fv, k_mv, k_fI, k_mI (the tip PI has little
#: effect with the tip-load feed-forward), k_fB (its lever arm l0 is short),
#: K_A = 0, N = 5, k_v = 0.
TUNED_GAINS = VDCGains(lambda_x=9.0, k_mb=3500.0, lambda_m=20.0, k_fp=1e-8, k_ix=20.0, tip_reference="modal",
                       tip_reference_zeta=0.02, path_feedforward=True)

GAIN_SETS: dict[str, VDCGains] = {"thesis": THESIS_GAINS, "tuned": TUNED_GAINS}
CONDITIONING_SETS: dict[str, SignalConditioning] = {
    "thesis": SignalConditioning(),
    "regularised": SignalConditioning(tip_rates="observer", desired_tip_rates="analytic",
                                      tip_accel="analytic", section_rates="derivative",
                                      tip_angle_source="observer", root_filter_hz=6.0),
}
OPTION_SETS: dict[str, VDCOptions] = {
    "default": VDCOptions(),
    "literal": VDCOptions(tip_load_feedforward=False, beam_gravity=False, static_axial_gravity=False),
}


def _get(table: dict, name: object, kind: type, what: str):
    if isinstance(name, kind):
        return name
    try:
        return table[name]  # type: ignore[index]
    except (KeyError, TypeError):
        raise ValueError(f"unknown {what} {name!r}; choose one of {sorted(table)}") from None


def get_gains(name: "str | VDCGains" = "thesis") -> VDCGains:
    """A :class:`VDCGains` by name (``"thesis"``, ``"tuned"``), or pass one through."""
    return _get(GAIN_SETS, name, VDCGains, "gain set")


def get_conditioning(name: "str | SignalConditioning" = "thesis") -> SignalConditioning:
    """A :class:`SignalConditioning` by name (``"thesis"``, ``"regularised"``), or pass one through."""
    return _get(CONDITIONING_SETS, name, SignalConditioning, "conditioning set")


def get_options(name: "str | VDCOptions" = "default") -> VDCOptions:
    """A :class:`VDCOptions` by name (``"default"``, ``"literal"``), or pass one through."""
    return _get(OPTION_SETS, name, VDCOptions, "option set")
