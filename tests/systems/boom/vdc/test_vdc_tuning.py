"""The tuned VDC: root-force low-pass, P-δ static table, the ``tuned`` set, systems.boom.studies.tune_vdc logic.

No simulation here (see test_vdc_closed_loop.py for the plant runs).
"""

from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np
import pytest
import scipy.signal

import fem
from systems.boom.params import BoomParams, ClosedChainGeometry
from systems.boom.controllers.vdc import gains as vg
from systems.boom.studies import tune_vdc
from systems.boom.controllers.vdc.flexible_link import FlexibleLinkController, SecondOrderLowPass, StaticDeflectionTable
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions, get_conditioning, get_gains, get_options

BOOM = BoomParams()
GEOM = ClosedChainGeometry()
DT = 0.002


# ---------------------------------------------------------------------------
# SecondOrderLowPass
# ---------------------------------------------------------------------------
def _response(f: SecondOrderLowPass, x: np.ndarray) -> np.ndarray:
    return np.array([f.update(float(v)) for v in x])


def test_low_pass_is_the_prewarped_butterworth():
    """ζ = 1/√2 is scipy's digital Butterworth (bilinear with pre-warping), sample for sample."""
    f = SecondOrderLowPass(6.0, 1.0 / math.sqrt(2.0), DT)
    b, a = scipy.signal.butter(2, 6.0, fs=1.0 / DT)
    assert (f.b0, f.b1, f.b2) == pytest.approx(tuple(b), rel=1e-12)
    assert (1.0, f.a1, f.a2) == pytest.approx(tuple(a), rel=1e-12)
    x = np.random.default_rng(3).standard_normal(400)
    x[0] = 0.0  # scipy starts from rest at 0; so does the primed filter on a first sample of 0
    assert _response(f, x) == pytest.approx(scipy.signal.lfilter(b, a, x), abs=1e-12)


@pytest.mark.parametrize("zeta", [0.5, 1.0 / math.sqrt(2.0), 1.0])
def test_low_pass_gain_and_priming(zeta):
    f = SecondOrderLowPass(6.0, zeta, DT)
    assert f.update(1234.5) == 1234.5  # primed on the first sample: no start-up transient
    assert f.update(1234.5) == pytest.approx(1234.5, rel=1e-14)  # unit DC gain
    w, h = scipy.signal.freqz([f.b0, f.b1, f.b2], [1.0, f.a1, f.a2], worN=[1.1, 6.0, 17.7], fs=1.0 / DT)
    mag = np.abs(h)
    assert mag[1] == pytest.approx(1.0 / (2.0 * zeta), rel=1e-9)  # pre-warped corner
    assert mag[2] < 0.13  # the second bending mode (17.7 Hz) divided by > 7
    if zeta < 0.8:
        assert abs(math.degrees(np.angle(h[0]))) < 16.0  # the first mode (1.1 Hz) keeps its phase
    f.reset()
    assert f.update(-3.0) == -3.0


def test_low_pass_rejects_bad_arguments():
    for args in ((0.0, 0.7, DT), (250.0, 0.7, DT), (6.0, 0.0, DT), (6.0, 0.7, 0.0), (float("nan"), 0.7, DT)):
        with pytest.raises(ValueError):
            SecondOrderLowPass(*args)


def test_root_filter_in_the_flexible_link():
    """Off (Table 2): f_B, m_B are 5.27-5.28 exactly; on: they are that signal low-passed."""
    base = get_conditioning("regularised")
    off = FlexibleLinkController(BOOM, GEOM, VDCGains(), conditioning=dataclasses.replace(base, root_filter_hz=0.0),
                                 theta_range_rad=(0.0, 1.6))
    on = FlexibleLinkController(BOOM, GEOM, VDCGains(), conditioning=base, theta_range_rad=(0.0, 1.6))
    ref = SecondOrderLowPass(base.root_filter_hz, base.root_filter_zeta, DT)
    ref_m = SecondOrderLowPass(base.root_filter_hz, base.root_filter_zeta, DT)
    th = 0.7
    ys, ps = off.table.lookup(th)[:2]
    for link in (off, on):
        link.reset(th, ys, ps)
    rng = np.random.default_rng(5)
    for k in range(200):
        dy = 0.01 * math.sin(2 * math.pi * 1.1 * k * DT) + 1e-4 * rng.standard_normal()
        args = (th, 0.0, th, 0.0, ys + dy, ps + 0.37 * dy, 0.0, 0.0)
        a, b = off.step(*args), on.step(*args)
        assert a.f_b == pytest.approx(a.f_br + VDCGains().k_fb * (a.root_rate_req - a.root_rate), rel=1e-12)
        assert b.f_br == pytest.approx(a.f_br, rel=1e-12)  # the filter sits after 5.27-5.28 only
        assert b.f_b == pytest.approx(ref.update(a.f_b), rel=1e-12, abs=1e-9)
        assert b.m_b == pytest.approx(ref_m.update(a.m_b), rel=1e-12, abs=1e-9)


def test_conditioning_sets():
    assert get_conditioning("thesis").root_filter_hz == 0.0  # Table 2: no such filter
    reg = get_conditioning("regularised")
    assert reg.root_filter_hz == 6.0 and reg.root_filter_zeta == pytest.approx(1.0 / math.sqrt(2.0))
    for bad in (-1.0, 300.0, float("inf"), True):
        with pytest.raises(ValueError):
            SignalConditioning(root_filter_hz=bad)
    with pytest.raises(ValueError):
        SignalConditioning(root_filter_zeta=0.0)


# ---------------------------------------------------------------------------
# P-δ static deflection of the desired tip
# ---------------------------------------------------------------------------
def test_static_table_with_axial_gravity():
    lin = StaticDeflectionTable(BOOM, GEOM, theta_min_rad=0.0, theta_max_rad=1.2)
    pd = StaticDeflectionTable(BOOM, GEOM, theta_min_rad=0.0, theta_max_rad=1.2, axial_gravity=True)
    assert pd.lookup(0.0)[:2] == pytest.approx(lin.lookup(0.0)[:2], rel=1e-9)  # horizontal: no axial load
    for deg, lo, hi in ((22.68, 1.015, 1.03), (50.0, 1.035, 1.05)):
        th = math.radians(deg)
        ratio = pd.lookup(th)[0] / lin.lookup(th)[0]
        assert lo < ratio < hi  # the lifted boom sags 2-4 % more
    # the same model as the observer's: (K - g sin θ K_G) q = F
    from systems.boom.controllers.vdc.observer import geometric_stiffness

    model = fem.assemble(fem.BeamFE.from_boom(BOOM, GEOM), 20)
    th = 0.5  # on the 0.5° grid within rounding: compare to an exact grid angle
    th = pd.theta0 + round((th - pd.theta0) / pd.step) * pd.step
    rhs = -fem.gravity_load(model, th)[1:]
    q = np.linalg.solve(model.k_qq - 9.81 * math.sin(th) * geometric_stiffness(model), rhs)
    assert pd.lookup(th)[0] == pytest.approx(q[model.tip_deflection_index], rel=1e-9)


def test_options_select_the_static_model():
    assert VDCOptions().static_axial_gravity is True
    assert get_options("literal").static_axial_gravity is False
    lit = FlexibleLinkController(BOOM, GEOM, VDCGains(), options=get_options("literal"), theta_range_rad=(0.0, 1.6))
    dflt = FlexibleLinkController(BOOM, GEOM, VDCGains(), theta_range_rad=(0.0, 1.6))
    assert dflt.table.lookup(0.87)[0] < lit.table.lookup(0.87)[0] - 4e-3  # ~5 mm more sag at 50°


# ---------------------------------------------------------------------------
# The tuned set
# ---------------------------------------------------------------------------
def test_tuned_set_differs_from_table_6_4_only_where_documented():
    thesis, tuned = get_gains("thesis"), get_gains("tuned")
    changed = {f.name for f in dataclasses.fields(VDCGains) if getattr(thesis, f.name) != getattr(tuned, f.name)}
    grid = {"k_mb", "lambda_m"}  # systems.boom.studies.tune_vdc
    tracking = {"lambda_x", "k_fp", "k_ix", "tip_reference", "tip_reference_zeta", "path_feedforward"}
    assert changed <= grid | tracking and grid <= changed
    assert set(tune_vdc.TRACKING_FIELDS) == tracking
    assert (tuned.k_mb, tuned.lambda_m) == (3500.0, 20.0)
    assert tuned.tip_reference == "modal" and tuned.path_feedforward
    assert tuned.k_mb * tuned.lambda_f > 4.5e5  # the first-mode damping product (gains.TUNED_GAINS)
    assert tuned.lambda_m > 0.0  # 5.24 keeps λ_m > 0


def test_tuned_set_is_a_grid_point_of_the_tuning_script():
    t = vg.TUNED_GAINS
    assert t.k_mb in tune_vdc.GRID_K_MB and t.lambda_f in tune_vdc.GRID_LAMBDA_F
    assert get_conditioning("regularised").root_filter_hz in tune_vdc.GRID_FILTER_HZ
    assert tune_vdc.GRID_BASE.with_(k_mb=t.k_mb, lambda_f=t.lambda_f) == t
    names = [c.name for c in tune_vdc.grid_candidates()]
    assert len(names) == len(set(names)) == len(tune_vdc.GRID_K_MB) * 3 * 3


def _metrics(**kw):
    m = {"finite": True, "x_min_m": 0.0, "x_max_m": 0.25, "min_p_a_bar": 50.0, "min_p_b_bar": 40.0,
         "peak_p_a_bar": 120.0, "peak_p_b_bar": 110.0, "hf_tail_v": 0.02, "final_boom_angle_error_deg": -0.02,
         "residual_tip_vibration_p2p_mm": 0.3, "tip_rms_error_mm": 2.0, "tail_speed_m_s": 1e-3,
         "valve_saturation_fraction": 0.0}
    m.update(kw)
    return m


def test_tune_checks():
    assert tune_vdc.failed_checks(_metrics(), "m1") == []
    assert tune_vdc.failed_checks({"finite": False}, "m2") == ["finite"]
    assert tune_vdc.failed_checks(_metrics(residual_tip_vibration_p2p_mm=7.0), "m1") == ["vibration"]
    assert tune_vdc.failed_checks(_metrics(residual_tip_vibration_p2p_mm=7.0), "m2") == []  # m1 checks only
    assert tune_vdc.failed_checks(_metrics(hf_tail_v=0.5, min_p_a_bar=-0.9), "m2") == ["pressure", "chatter"]
    assert tune_vdc.failed_checks(_metrics(final_boom_angle_error_deg=0.2, tip_rms_error_mm=6.0),
                                  "m1") == ["final", "tip"]
    # the 72 kg variant's tip error is its unmodelled static sag: not a check
    assert tune_vdc.failed_checks(_metrics(tip_rms_error_mm=30.0), "m1_72kg") == []


def test_tune_selection_needs_passing_neighbours():
    cands = tune_vdc.grid_candidates()
    good, bad = {lab: _metrics() for lab in tune_vdc.SCENARIOS}, {lab: _metrics() for lab in tune_vdc.SCENARIOS}
    bad["m2"] = _metrics(hf_tail_v=1.0)
    k = tune_vdc.GRID_K_MB

    def results(rule):
        out = []
        for c in cands:
            r = {lab: dict(m) for lab, m in (good if rule(c) else bad).items()}
            for lab in tune_vdc.M1_VARIANTS:  # prefer small λ_f and large k_mB, if allowed
                r[lab]["tip_rms_error_mm"] = 2.0 + c.gains.lambda_f / 1e2 - c.gains.k_mb / 1e4
            out.append(r)
        return out

    fcs = tune_vdc.GRID_FILTER_HZ
    # everything passes: the best interior k_mB at the smallest λ_f, an interior corner
    best = tune_vdc.select(cands, results(lambda c: True))
    assert best.gains.k_mb == k[-2] and best.gains.lambda_f == tune_vdc.GRID_LAMBDA_F[0]
    assert best.conditioning.root_filter_hz == fcs[1]
    # the k_mB = 5000 rows fail: 3500 and 7000 lose a neighbour, 2500 is chosen
    best = tune_vdc.select(cands, results(lambda c: c.gains.k_mb != k[3]))
    assert best.gains.k_mb == k[1]
    # one failing corner neighbour is enough to exclude a candidate
    best = tune_vdc.select(cands, results(lambda c: not (c.gains.k_mb == k[3] and c.gains.lambda_f == 120.0
                                                         and c.conditioning.root_filter_hz == fcs[-1])))
    assert (best.gains.k_mb, best.gains.lambda_f) == (k[2], 120.0)
    assert tune_vdc.select(cands, results(lambda c: False)) is None


def test_vdc_never_imports_scenarios_or_systems():
    import vdc

    root = pathlib.Path(vdc.__file__).parent  # the generic package (the boom's VDC imports the boom's params)
    for path in root.rglob("*.py"):
        text = path.read_text()
        for layer in ("scenarios", "systems"):
            assert f"import {layer}" not in text and f"from {layer}" not in text, path
