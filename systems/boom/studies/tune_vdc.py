"""Reproducible closed-loop tuning of the VDC's ``tuned`` set: ``python -m systems.boom.studies.tune_vdc``.

The one module of :mod:`vdc` that imports :mod:`scenarios` (the MuJoCo plant
and the scenario runner); the controller itself never does.

What it runs
------------
Every candidate (a :class:`systems.boom.controllers.vdc.gains.VDCGains` plus a
:class:`systems.boom.controllers.vdc.gains.SignalConditioning`) is run through
:func:`scenarios.runner.run` on

* ``m1``: measurement 1 (cubic 22.68° → 50° in 3 s, 13 s);
* ``m1_72kg``: the same with a 72 kg plant tip load (+20 %; the controller
  and its observer keep assuming 60 kg);
* ``m1_noise2``: the same with twice the IMU and transducer noise;
* ``m2``: measurement 2 (10 s path, 1 Hz 2° sine from 30 s, 41 s): the sine
  sits next to the 1.1 Hz first bending mode and is the hardest stability
  test of the tip loop (a weakly damped tip loop lets a 17 Hz chatter build
  up while the pressures swing between their limits).

Checks (all must hold for a candidate to *pass*)
------------------------------------------------
On every scenario: finite; piston inside [-1 mm, 300 mm]; chamber pressures
in [0, 230] bar (gauge; 230 bar = relief); no chatter: the RMS of the part
of u above 8 Hz over the last 2 s is below :data:`HF_LIMIT_V` (typical
levels, measured: docs/boom.md (studies/tune_vdc.py, "Chatter levels")).  On
the three measurement-1 variants also: final boom-angle error ≤ 0.1°;
residual tip vibration ≤ :data:`VIBRATION_LIMIT_MM`; tip error on the path
(RMS) ≤ :data:`TIP_RMS_LIMIT_MM` (not on the 72 kg variant, whose unmodelled
static sag the 60 kg model cannot know; the boom *angle* leads its reference
on the path by design, so its error is not a check); piston at rest at the end (RMS of ẋ over the last
2 s < 10 mm/s, as :mod:`systems.boom.studies.tune_p`); no valve saturation.

Selection rule (the ``grid`` rows)
----------------------------------
The grid spans the three quantities that set the tip loop (see
:data:`systems.boom.controllers.vdc.gains.TUNED_GAINS` for the mechanism): the root gain k_mB and the
tip-velocity gain λ_f, whose product sets the first-mode damping, and the
corner of the root-force low-pass (``root_filter_hz``, Butterworth), which
trades first-mode phase against second-mode leakage; λ_m = 20 and λ_x = 9
are held.  Selected: the passing candidate with the smallest worst-case
(over the nominal and noisy measurement-1 variants) tip error on the path among those
whose four grid neighbours pass as well: one k_mB step below and above
(×~1.4, same λ_f and corner: a ±40 % error in the damping gain) and one
corner step below and above (same gains).  Candidates on the edge of the
grid in k_mB or in the corner are therefore never selected.  Where the
passing region ends (measured): docs/boom.md (studies/tune_vdc.py, "Where the passing region ends").

The ``reference`` rows explain the mechanism (they are not candidates):
Table 6.4 as printed, Table 6.4 with the regularised derivatives but no
root-force filter, the λ_f = λ_m = 0 variant, Table 6.4 with the filter,
and the P baseline.

Usage::

    python -m systems.boom.studies.tune_vdc            # reference rows + grid
    python -m systems.boom.studies.tune_vdc --quick    # reference rows + the tuned set only
    python -m systems.boom.studies.tune_vdc --json     # machine-readable

Candidates are handed to the runner as values
(:class:`systems.boom.controllers.VDCSettings`): nothing shared is modified.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import math
import os
import sys
import time
import warnings
from dataclasses import dataclass

import numpy as np

from systems.boom.controllers.vdc import gains as vg
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains

#: Scenarios: label -> (registered scenario, scenario options, plant options).
SCENARIOS: dict[str, tuple[str, dict, dict]] = {
    "m1": ("measurement1", {}, {}),
    "m1_72kg": ("measurement1", {}, {"tip_mass_kg": 72.0}),
    "m1_noise2": ("measurement1", {"sensor_noise_scale": 2.0}, {}),
    "m2": ("measurement2", {}, {}),
}
M1_VARIANTS = ("m1", "m1_72kg", "m1_noise2")

VIBRATION_LIMIT_MM = 3.5  #: a stability bound (the P baseline: 4.6 mm at 200 V/m)
FINAL_LIMIT_DEG = 0.1
HF_LIMIT_V = 0.05
HF_CUTOFF_HZ = 8.0
TAIL_SPEED_LIMIT_M_S = 1e-2
P_MIN_BAR, P_MAX_BAR = 0.0, 230.0

#: Grid of the selection (see the module docstring).
GRID_K_MB = (1750.0, 2500.0, 3500.0, 5000.0, 7000.0)
GRID_LAMBDA_F = (120.0, 180.0, 250.0)
GRID_FILTER_HZ = (5.0, 6.0, 8.0)
#: Held at the values :mod:`systems.boom.studies.tune_tracking` chose (the tracking additions and λ_x).
TRACKING_FIELDS = ("lambda_x", "k_fp", "k_ix", "tip_reference", "tip_reference_zeta", "path_feedforward")
GRID_BASE = vg.THESIS_GAINS.with_(lambda_m=20.0, **{f: getattr(vg.TUNED_GAINS, f) for f in TRACKING_FIELDS})
TIP_RMS_LIMIT_MM = 5.0  #: tip error on the path (tracking issue); the 72 kg variant's static sag is not counted


@dataclass(frozen=True)
class Candidate:
    """One row: a name, a gain set, a conditioning set (or the P baseline)."""

    name: str
    gains: VDCGains | None
    conditioning: SignalConditioning | None
    role: str = "grid"  # "grid" | "reference" | "tuned"
    controller: str = "vdc"


def regularised(root_filter_hz: float) -> SignalConditioning:
    """The ``"regularised"`` conditioning with the given root-force corner (0 = no filter)."""
    return dataclasses.replace(vg.CONDITIONING_SETS["regularised"], root_filter_hz=float(root_filter_hz))


def reference_candidates() -> list[Candidate]:
    """The rows that explain the mechanism, the tuned set and the P baseline."""
    thesis = vg.THESIS_GAINS
    return [
        Candidate("P baseline (systems.boom.controllers.p.PGains)", None, None, "reference", "p"),
        Candidate("Table 6.4, thesis cond.", thesis, vg.CONDITIONING_SETS["thesis"], "reference"),
        Candidate("Table 6.4, regularised, no filter", thesis, regularised(0.0), "reference"),
        Candidate("lf=lm=0, regularised, no filter", thesis.with_(lambda_f=0.0, lambda_m=0.0), regularised(0.0),
                  "reference"),
        Candidate("Table 6.4, regularised (6 Hz)", thesis, regularised(6.0), "reference"),
        Candidate("tuned (gains.TUNED_GAINS)", vg.TUNED_GAINS, vg.CONDITIONING_SETS["regularised"], "tuned"),
    ]


def grid_name(k_mb: float, lambda_f: float, fc: float) -> str:
    return f"kmB={k_mb:g} lf={lambda_f:g} fc={fc:g}"


def grid_candidates() -> list[Candidate]:
    """The selection grid (k_mB × λ_f × root-filter corner)."""
    return [Candidate(grid_name(k, lf, fc), GRID_BASE.with_(k_mb=k, lambda_f=lf), regularised(fc))
            for fc, lf, k in itertools.product(GRID_FILTER_HZ, GRID_LAMBDA_F, GRID_K_MB)]


def _hf_rms(t: np.ndarray, u: np.ndarray, t0: float) -> float:
    """RMS of the part of ``u`` above :data:`HF_CUTOFF_HZ` for ``t >= t0`` (V)."""
    w = t >= t0
    y = u[w] - np.mean(u[w])
    spec = np.fft.rfft(y)
    spec[np.fft.rfftfreq(len(y), t[1] - t[0]) < HF_CUTOFF_HZ] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(spec, len(y)) ** 2)))


def evaluate(candidate: Candidate, label: str, *, seed: int = 0) -> dict:
    """Run one candidate on one scenario; the runner's metrics plus ``hf_tail_v``, ``tail_speed_m_s``."""
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import PSettings, VDCSettings

    scenario, options, plant = SCENARIOS[label]
    if candidate.controller == "vdc":
        settings = VDCSettings(candidate.gains, candidate.conditioning, candidate.name)
    else:
        settings = PSettings()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = run(RunConfig(scenario, controller=candidate.controller, settings=settings, seed=seed,
                                   write=False, record=False, options=dict(options), plant=dict(plant)))
    except FloatingPointError as exc:
        return {"diverged": repr(exc), "finite": False}
    m = dict(result.metrics)
    t, u, xdot = result.series["t"], result.series["u"], result.series["xdot"]
    m["hf_tail_v"] = _hf_rms(t, u, t[-1] - 2.0)
    m["tail_speed_m_s"] = float(np.sqrt(np.mean(xdot[t >= t[-1] - 2.0] ** 2)))
    return m


def failed_checks(m: dict, label: str) -> list[str]:
    """Names of the checks (module docstring) that ``m`` fails on scenario ``label``."""
    if not m.get("finite", False):
        return ["finite"]
    bad = []
    if not (m["x_min_m"] >= -1e-3 and m["x_max_m"] <= 0.3):
        bad.append("stroke")
    if min(m["min_p_a_bar"], m["min_p_b_bar"]) < P_MIN_BAR or max(m["peak_p_a_bar"], m["peak_p_b_bar"]) > P_MAX_BAR:
        bad.append("pressure")
    if not m["hf_tail_v"] <= HF_LIMIT_V:
        bad.append("chatter")
    if label in M1_VARIANTS:
        if not abs(m["final_boom_angle_error_deg"]) <= FINAL_LIMIT_DEG:
            bad.append("final")
        if not m["residual_tip_vibration_p2p_mm"] <= VIBRATION_LIMIT_MM:
            bad.append("vibration")
        if label != "m1_72kg" and not m["tip_rms_error_mm"] <= TIP_RMS_LIMIT_MM:
            bad.append("tip")
        if not m["tail_speed_m_s"] < TAIL_SPEED_LIMIT_M_S:
            bad.append("settling")
        if m["valve_saturation_fraction"] > 0.0:
            bad.append("saturation")
    return bad


def _job(args: tuple[Candidate, str]) -> dict:
    candidate, label = args
    return evaluate(candidate, label)


def run_all(candidates: list[Candidate], labels: tuple[str, ...], jobs: int) -> list[dict[str, dict]]:
    """``[{label: metrics}]`` per candidate (parallel over ``jobs`` processes)."""
    work = [(c, lab) for c in candidates for lab in labels]
    if jobs > 1:
        from multiprocessing import get_context

        with get_context("fork").Pool(jobs) as pool:
            flat = pool.map(_job, work, chunksize=1)
    else:
        flat = [_job(w) for w in work]
    it = iter(flat)
    return [{lab: next(it) for lab in labels} for _ in candidates]


def select(candidates: list[Candidate], results: list[dict[str, dict]]) -> Candidate | None:
    """The grid candidate chosen by the selection rule (module docstring), or None."""
    passed = {c.name: not any(failed_checks(r[lab], lab) for lab in r) for c, r in zip(candidates, results)}
    worst = {c.name: max(r[lab].get("tip_rms_error_mm", math.inf) for lab in ("m1", "m1_noise2"))
             for c, r in zip(candidates, results)}
    best = None
    for c in candidates:
        if c.role != "grid" or not passed[c.name]:
            continue
        i = GRID_K_MB.index(c.gains.k_mb)
        fc, lf = c.conditioning.root_filter_hz, c.gains.lambda_f
        j = GRID_FILTER_HZ.index(fc)
        if i in (0, len(GRID_K_MB) - 1) or j in (0, len(GRID_FILTER_HZ) - 1):
            continue  # a neighbour is off the grid: not known to pass
        neighbours = [grid_name(GRID_K_MB[i + d], lf, fc) for d in (-1, 1)]
        neighbours += [grid_name(c.gains.k_mb, lf, GRID_FILTER_HZ[j + d]) for d in (-1, 1)]
        if not all(passed.get(n, False) for n in neighbours):
            continue
        if best is None or worst[c.name] < worst[best.name]:
            best = c
    return best


def _row(c: Candidate, r: dict[str, dict]) -> str:
    cells = []
    for lab, m in r.items():
        if not m.get("finite", False):
            cells.append(f"{'diverged':>27s}")
            continue
        bad = failed_checks(m, lab)
        cells.append(f"{m['tip_rms_error_mm']:5.2f} {m['final_boom_angle_error_deg']:+6.3f} "
                     f"{m['residual_tip_vibration_p2p_mm']:5.2f} {m['hf_tail_v']:5.3f} "
                     f"{'ok' if not bad else 'x':>2s}")
    return f"{c.name:36s} " + " | ".join(cells)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m systems.boom.studies.tune_vdc", description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="reference rows and the tuned set only")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    labels = tuple(SCENARIOS)
    candidates = reference_candidates() + ([] if args.quick else grid_candidates())
    start = time.perf_counter()
    results = run_all(candidates, labels, args.jobs)
    chosen = None if args.quick else select(candidates, results)
    if args.json:
        out = {
            "candidates": [
                {"name": c.name, "role": c.role, "controller": c.controller,
                 "gains": dataclasses.asdict(c.gains) if c.gains else None,
                 "root_filter_hz": c.conditioning.root_filter_hz if c.conditioning else None,
                 "results": {lab: {**m, "failed": failed_checks(m, lab)} for lab, m in r.items()}}
                for c, r in zip(candidates, results)
            ],
            "selected": chosen.name if chosen else None,
        }
        print(json.dumps(out, indent=1, default=float))
        return 0
    head = " | ".join(f"{lab:^27s}" for lab in labels)
    print(f"{'':36s} {head}")
    print(f"{'candidate':36s} " + " | ".join(f"{'tipmm  fin°    vib   hf   ':27s}" for _ in labels))
    for c, r in zip(candidates, results):
        if c.role != "grid" and candidates.index(c) == 0:
            print("-- reference rows (tipmm: tip error on the path mm, fin: boom-angle error °, vib: residual tip p-p mm,"
                  " hf: u > 8 Hz, V)")
        if c.role == "grid" and (candidates.index(c) == 0 or candidates[candidates.index(c) - 1].role != "grid"):
            print(f"-- grid: {GRID_BASE.__class__.__name__}(Table 6.4, lambda_m=20, tracking fields of TUNED_GAINS) "
                  "with k_mB, lf, root-filter corner fc")
        print(_row(c, r))
    if not args.quick:
        print(f"selected: {chosen.name if chosen else None}")
        t = vg.TUNED_GAINS
        tuned_name = grid_name(t.k_mb, t.lambda_f, vg.CONDITIONING_SETS["regularised"].root_filter_hz)
        same = chosen is not None and chosen.name == tuned_name and dataclasses.replace(
            chosen.gains, k_mb=t.k_mb, lambda_f=t.lambda_f) == t
        print(f"systems.boom.controllers.vdc.gains.TUNED_GAINS + 'regularised' = {tuned_name}: {'matches' if same else 'DIFFERS'}")
    print(f"({len(candidates)} candidates x {len(labels)} scenarios, {time.perf_counter() - start:.0f} s)",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
