"""Chatter thresholds of the KUKA VDC's gains (seed 002 Remark 4.1).

Seed 002: "All the control gains are set approximately to half of their critical
values that start to make the system chatter."  The paper gives the resulting A_f
and C_f (and Λ) but neither the thresholds nor the rest.  This study measures them
on P's plant: for each scanned gain, the gain set ``fig2`` with that gain times a
multiplier k (k = 1, 1.5, 2, 3, 4, 6, 8, 12, 16) runs ``kuka-force-regulation``
from a 4 mm gap (touch-down within 1 s) for 6 s at 20 N, and the run *chatters* when,
over its last 2 s,

* the true normal force (the sum of the balls' ``mj_contactForce``) has a standard
  deviation above 2 N (10 % of F_d; the quiet runs measure 0.7-1.3 N), or
* a ball is off the plate in more than 10 % of the samples, or the run is not finite.

The threshold is the first chattering multiplier (with the last quiet one below it);
Remark 4.1's rule puts the gain at half of it, so a gain is "as the paper" when its
threshold multiplier is about 2.

Run: ``python -m systems.kuka.studies.chatter [--quick] [--json PATH]`` (about 2-3 s of
CPU per run; a scan stops at the first chattering multiplier).

Measured (2026-12-22, seed 0, gain set ``fig2`` with the gains of :mod:`systems.kuka.controllers.vdc.settings`):

====================  ==========================  ===========  ==============  ================
gain                  base value                  quiet up to  chatters from   base / threshold
====================  ==========================  ===========  ==============  ================
A_f (f_z)             0.0005 (paper, Fig. 2)      ×2           ×3              1/3 - 1/2
A_f (m_x, m_y)        0.005 (paper, Figs. 3-6)    ×1.5         ×2              1/2 - 2/3
C_f (f_z)             8 /s (paper)                ×2           ×3              1/3 - 1/2
C_f (m_x, m_y)        10 /s (paper)               ×1.5         ×2              1/2 - 2/3
k_J (all joints)      300, 800, 200, 100, 100, 60  ×2           ×3              1/3 - 1/2
====================  ==========================  ===========  ==============  ================

The table was measured with k_J = 300, 800, 200, 100, 100, 60, before issue 23 lowered
axes 2 and 3 to 200 and 125 (``docs/kuka.md``, "Contact: lifted samples").  Re-measured with
the current gains (``scan((2, 3, 4, 6, 8), ["A_f (f_z)", "k_J (all joints)"])``): A_f (f_z) quiet up
to ×3, chatters from ×4 (1/4 - 1/3: below Remark 4.1's half); k_J quiet up to ×4, chatters from ×6.
The other rows are not re-measured.  ``test_chatter_threshold_of_the_force_gain`` checks the A_f (f_z) row.

So the paper's A_f and C_f of the force direction sit at about half their chatter
thresholds on this plant, as Remark 4.1 says; those of the moment directions at one
half to two thirds (the moment loop chatters as the end-effector rocking between ball
pairs: a ball off in 66 % of the window at ×2 of A_f).  The same multipliers were measured
with ``contact_feedforward`` 0 and 1.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

__all__ = ["GAINS", "MULTIPLIERS", "chatter_metrics", "scan"]

#: The gains scanned: name → (field of VDCSettings, indices scaled).
GAINS = {
    "A_f (f_z)": ("a_f", (0,)),
    "A_f (m_x, m_y)": ("a_f", (1, 2)),
    "C_f (f_z)": ("c_f_per_s", (0,)),
    "C_f (m_x, m_y)": ("c_f_per_s", (1, 2)),
    "k_J (all joints)": ("joint_gain", (0, 1, 2, 3, 4, 5)),
}
MULTIPLIERS = (1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0)
QUICK_MULTIPLIERS = (1.0, 2.0, 4.0, 8.0, 16.0)
#: Chatter criteria (module docstring).
FORCE_STD_LIMIT_N = 2.0
LIFTED_FRACTION_LIMIT = 0.10
DURATION_S = 6.0
WINDOW_S = 2.0


def _scaled(settings, field: str, indices, k: float):
    vals = list(getattr(settings, field))
    for i in indices:
        vals[i] *= k
    return settings.replace(**{field: tuple(vals)})


def chatter_metrics(result) -> dict:
    """``force_std_n``, ``lifted_fraction`` and ``finite`` over the last :data:`WINDOW_S` of a run."""
    log = result.log
    t = log.t
    late = t >= t[-1] - WINDOW_S
    fn = np.column_stack([log.column(f"fn_ball{i}") for i in (1, 2, 3)])
    ftrue = fn.sum(axis=1)
    finite = bool(np.all(np.isfinite(ftrue)))
    return {"force_std_n": float(np.std(ftrue[late])) if finite else math.inf,
            "force_mean_n": float(np.mean(ftrue[late])) if finite else math.nan,
            "lifted_fraction": float(np.mean(np.any(fn[late] <= 0.0, axis=1))),
            "finite": finite}


def _chatters(m: dict) -> bool:
    return (not m["finite"]) or m["force_std_n"] > FORCE_STD_LIMIT_N or m["lifted_fraction"] > LIFTED_FRACTION_LIMIT


def scan(multipliers=MULTIPLIERS, gains=None, *, verbose=True) -> dict:
    """For each gain: the runs' metrics per multiplier and the threshold (first chattering multiplier)."""
    from scenarios.runner import RunConfig, run
    from systems.kuka.controllers.vdc import GAIN_SETS

    base = GAIN_SETS["fig2"]
    out = {}
    for name in (gains or GAINS):
        field, idx = GAINS[name]
        rows, threshold, quiet = [], None, None
        for k in multipliers:
            s = _scaled(base, field, idx, k)
            try:
                r = run(RunConfig("kuka-force-regulation", write=False, record=False, settings=s,
                                  options={"gap_m": 0.004, "step_time_s": 100.0, "ramp_start_s": 100.0,
                                           "ramp_end_s": 100.0, "duration_s": DURATION_S}))
                m = chatter_metrics(r)
            except (FloatingPointError, ValueError, np.linalg.LinAlgError) as exc:  # a diverged run
                m = {"force_std_n": math.inf, "force_mean_n": math.nan, "lifted_fraction": 1.0, "finite": False,
                     "error": str(exc).splitlines()[0]}
            m["multiplier"] = k
            m["value"] = [getattr(s, field)[i] for i in idx]
            m["chatters"] = _chatters(m)
            rows.append(m)
            if verbose:
                print(f"{name:18s} ×{k:<5g} std {m['force_std_n']:8.3f} N  lifted {m['lifted_fraction']:6.3f}"
                      f"  {'CHATTER' if m['chatters'] else 'quiet'}", file=sys.stderr)
            if m["chatters"]:
                threshold = k
                break
            quiet = k
        out[name] = {"field": field, "indices": list(idx), "paper_value": [getattr(base, field)[i] for i in idx],
                     "last_quiet_multiplier": quiet, "threshold_multiplier": threshold, "runs": rows}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="multipliers 1, 2, 4, 8, 16 only")
    ap.add_argument("--json", help="write the result here")
    ap.add_argument("--gain", action="append", choices=list(GAINS), help="scan only these (repeatable)")
    a = ap.parse_args(argv)
    res = scan(QUICK_MULTIPLIERS if a.quick else MULTIPLIERS, a.gain)
    for name, r in res.items():
        thr = r["threshold_multiplier"]
        print(f"{name:18s} base {r['paper_value']}: quiet up to ×{r['last_quiet_multiplier']}, "
              f"chatters from ×{thr if thr is not None else '> ' + str(r['runs'][-1]['multiplier'])}")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(res, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
