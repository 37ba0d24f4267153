"""Pack a :class:`systems.boom.controllers.vdc.flexible_link.FlexibleLinkController` into float vectors for the numba kernel.

Pure Python (no numba import).  :func:`pack_flex` returns ``(p, s)``:
``p`` every constant of ``FlexibleLinkController.step`` (read at pack
time), ``s`` the controller's *current* state (any state: fresh, after
``reset`` with or without θ, or mid-run).  The kernels of
:mod:`systems.boom.controllers.vdc.compiled._flexible_link` (``flex_step``, ``flex_desired_tip``)
advance ``s`` in place and return the same floats as the Python
``step`` / ``desired_tip``.

Flags are stored as 0.0 / 1.0, integers (N, table sizes, offsets) as exact
floats.

Layout of ``p`` (constants)
---------------------------
``P_DT .. P_G``  (indices 0-17): ΔT, L (boom length), l0, l (flexible
length), EI, ρ, m_tip, I_tip, m_tip0, k_fv, k_fi, k_mv, k_mi, k_fB, k_mB,
λ_f, λ_m, g.  ``m_tip`` / ``I_tip`` may change (adaptation): write
``p[P_M_TIP]``, ``p[P_I_TIP]``.

``P_DERIV_DESIRED, P_DERIV_TIP, P_FF, P_GRAV`` (flags), ``P_ACC_MODE``
(``ACC_ANALYTIC`` = 0, ``ACC_DERIVATIVE`` = 1, ``ACC_BACKWARD`` = 2),
``P_HAS_LP`` (root low-pass on), ``P_HAS_DM`` (``table_dm`` present).

``P_INV``: the 1/(35 h) of the controller's six eq. 6.2 filters;
``P_LPF .. P_LPF+4``: ``b0, b1, b2, a1, a2`` of the f_B low-pass,
``P_LPM .. P_LPM+4``: those of the m_B low-pass (zeros when off).

Recursion: ``P_REC_N`` (N), ``P_REC_DX``, ``P_REC_INV_DT``, ``P_REC_EI``,
``P_REC_RHO``, ``P_REC_DERIV`` (``section_rates == "derivative"``),
``P_REC_INV`` (1/(35 h) of its filters).

Tables: ``P_OFF_TAB`` and ``P_OFF_DM`` hold the offsets of the static table
and of ``table_dm`` (``P_OFF_DM`` = 0 when there is none).  A table block at
offset ``o`` is ``theta0, step, inv_step, n, m`` (``TAB_THETA0`` ..
``TAB_M``: ``n`` the table's ``n`` attribute, ``m`` the length of its
lists, which for ``table_dm`` is the base table's length, see
``enable_load_adaptation``) followed by ``y[m], phi[m], dy[m], dphi[m]``
starting at ``o + TAB_HDR``.  Length of ``p``: ``P_HDR + (5 + 4 m)`` plus
``(5 + 4 m_dm)`` with ``table_dm``.

Layout of ``s`` (state)
-----------------------
``S_INT_V, S_INT_W, S_Y_L, S_DY_L, S_VR_PREV, S_WR_PREV, S_PRIMED`` (0-6);
the six derivative filters ``S_D_PD, S_D_SD, S_D_P, S_D_S, S_D_VR, S_D_WR``
(7 slots each, :mod:`systems.boom.controllers.vdc.compiled._filters`); the two low-passes
``S_LP_F, S_LP_M`` (5 slots each; zeros when off); the recursion's
``S_REC_PRIMED``, ``S_REC_DY0_PREV``; then from ``S_REC`` with
``n1 = N + 1`` (see :func:`rec_offsets`): ``_y_prev[n1]``, ``_v_prev[n1]``,
the filters ``_fy[n1]`` (7 each), ``_fv[n1]`` (7 each), ``_fdy0`` (7), and
the recursion's inspection lists ``y, dy, d2y, d3y, ydot, yddot`` (n1 each,
written by ``solve``; they do not feed back).  Length ``S_REC + 22 n1 + 7``
(200 for N = 5).
"""

from __future__ import annotations

import numpy as np

from fem.constants import GRAVITY_M_S2
from systems.boom.controllers.vdc.compiled._filters import DERIV_SLOTS, LOWPASS_SLOTS, deriv_pack, lowpass_pack

__all__ = ["FLEX_OUT", "pack_flex", "rec_offsets", "flex_state_size"]

#: The 30 fields of :class:`systems.boom.controllers.vdc.flexible_link.FlexibleLinkOutput`, in order (``out[0:30]`` of ``flex_step``).
FLEX_OUT: tuple[str, ...] = (
    "tip_ref", "tip_est", "slope_ref", "slope_est", "tip_rate_ref", "tip_rate_est", "slope_rate_ref",
    "slope_rate_est", "tip_rate_req", "slope_rate_req", "tip_accel_req", "slope_accel_req", "f_tr", "m_tr",
    "f_tff", "m_tff", "f_br", "m_br", "root_rate_req", "root_slope_rate_req", "root_rate", "root_slope_rate",
    "f_b", "m_b", "f_b_est", "m_b_est", "f_t_est", "m_t_est", "p_b", "p_t",
)
N_OUT = 30

# --- p: constants ---------------------------------------------------------
P_DT = 0
P_L = 1
P_L0 = 2
P_LEN = 3
P_EI = 4
P_RHO = 5
P_M_TIP = 6
P_I_TIP = 7
P_M_TIP0 = 8
P_K_FV = 9
P_K_FI = 10
P_K_MV = 11
P_K_MI = 12
P_K_FB = 13
P_K_MB = 14
P_LAMBDA_F = 15
P_LAMBDA_M = 16
P_G = 17
P_DERIV_DESIRED = 18
P_DERIV_TIP = 19
P_FF = 20
P_GRAV = 21
P_ACC_MODE = 22
P_HAS_LP = 23
P_HAS_DM = 24
P_INV = 25
P_LPF = 26  # 5 slots
P_LPM = 31  # 5 slots
P_REC_N = 36
P_REC_DX = 37
P_REC_INV_DT = 38
P_REC_EI = 39
P_REC_RHO = 40
P_REC_DERIV = 41
P_REC_INV = 42
P_OFF_TAB = 43
P_OFF_DM = 44
P_HDR = 45

ACC_ANALYTIC = 0
ACC_DERIVATIVE = 1
ACC_BACKWARD = 2
_ACC = {"analytic": ACC_ANALYTIC, "derivative": ACC_DERIVATIVE, "backward": ACC_BACKWARD}

# table block (relative to its offset)
TAB_THETA0 = 0
TAB_STEP = 1
TAB_INV_STEP = 2
TAB_N = 3
TAB_M = 4
TAB_HDR = 5

# --- s: state -------------------------------------------------------------
S_INT_V = 0
S_INT_W = 1
S_Y_L = 2
S_DY_L = 3
S_VR_PREV = 4
S_WR_PREV = 5
S_PRIMED = 6
S_D_PD = 7
S_D_SD = S_D_PD + DERIV_SLOTS
S_D_P = S_D_SD + DERIV_SLOTS
S_D_S = S_D_P + DERIV_SLOTS
S_D_VR = S_D_S + DERIV_SLOTS
S_D_WR = S_D_VR + DERIV_SLOTS
S_LP_F = S_D_WR + DERIV_SLOTS  # 49
S_LP_M = S_LP_F + LOWPASS_SLOTS
S_REC_PRIMED = S_LP_M + LOWPASS_SLOTS  # 59
S_REC_DY0_PREV = S_REC_PRIMED + 1
S_REC = S_REC_DY0_PREV + 1  # 61


def rec_offsets(n: int) -> tuple[int, int, int, int, int, int, int]:
    """Offsets in ``s`` of ``_y_prev, _v_prev, _fy, _fv, _fdy0`` and of the lists ``y`` (then dy, d2y, d3y,
    ydot, yddot every n1 slots), and the total length, for N = ``n``."""
    n1 = n + 1
    o_yp = S_REC
    o_vp = o_yp + n1
    o_fy = o_vp + n1
    o_fv = o_fy + DERIV_SLOTS * n1
    o_fdy0 = o_fv + DERIV_SLOTS * n1
    o_y = o_fdy0 + DERIV_SLOTS
    return o_yp, o_vp, o_fy, o_fv, o_fdy0, o_y, o_y + 6 * n1


def flex_state_size(n: int) -> int:
    """Length of ``s`` for N = ``n`` sections."""
    return rec_offsets(n)[-1]


def _table_block(t) -> np.ndarray:
    m = len(t.y)
    if not (len(t.phi) == len(t.dy) == len(t.dphi) == m) or m < 1 or t.n < 1 or t.n - 1 > m:
        raise ValueError(f"static table lists of lengths {len(t.y)}, {len(t.phi)}, {len(t.dy)}, {len(t.dphi)} "
                         f"do not fit n = {t.n}")
    blk = np.empty(TAB_HDR + 4 * m)
    blk[:TAB_HDR] = (float(t.theta0), float(t.step), float(t.inv_step), float(t.n), float(m))
    o = TAB_HDR
    for arr in (t.y, t.phi, t.dy, t.dphi):
        blk[o:o + m] = [float(v) for v in arr]
        o += m
    return blk


def pack_flex(flex) -> tuple[np.ndarray, np.ndarray]:
    """``(p, s)`` of a :class:`systems.boom.controllers.vdc.flexible_link.FlexibleLinkController` (layouts: module docstring).

    Raises
    ------
    NotImplementedError
        For k_v > 0 (the Python step itself needs section velocities that the controller never passes).
    """
    rec = flex.recursion
    if rec.k_v > 0.0 or flex.gains.k_v > 0.0:
        raise NotImplementedError(
            f"pack_flex: k_v = {rec.k_v!r} > 0 is not supported by the compiled flexible link "
            "(eq. 5.15's k_v term needs the section velocities ydot_actual, which the controller never passes)"
        )
    g = flex.gains
    mode = flex._acc_mode
    if mode not in _ACC:
        raise ValueError(f"unknown tip_accel mode {mode!r}")
    hdr = np.zeros(P_HDR)
    hdr[P_DT] = flex.dt
    hdr[P_L] = flex.boom_length
    hdr[P_L0] = flex.l0
    hdr[P_LEN] = flex.length
    hdr[P_EI] = flex.ei
    hdr[P_RHO] = flex.rho
    hdr[P_M_TIP] = flex.m_tip
    hdr[P_I_TIP] = flex.i_tip
    hdr[P_M_TIP0] = flex.m_tip0
    hdr[P_K_FV] = g.k_fv
    hdr[P_K_FI] = g.k_fi
    hdr[P_K_MV] = g.k_mv
    hdr[P_K_MI] = g.k_mi
    hdr[P_K_FB] = g.k_fb
    hdr[P_K_MB] = g.k_mb
    hdr[P_LAMBDA_F] = g.lambda_f
    hdr[P_LAMBDA_M] = g.lambda_m
    hdr[P_G] = GRAVITY_M_S2
    hdr[P_DERIV_DESIRED] = 1.0 if flex._deriv_desired else 0.0
    hdr[P_DERIV_TIP] = 1.0 if flex._deriv_tip else 0.0
    hdr[P_FF] = 1.0 if flex._ff else 0.0
    hdr[P_GRAV] = 1.0 if flex._grav else 0.0
    hdr[P_ACC_MODE] = float(_ACC[mode])
    filters = (flex._d_pd, flex._d_sd, flex._d_p, flex._d_s, flex._d_vr, flex._d_wr)
    inv = filters[0]._inv
    if any(f._inv != inv for f in filters):
        raise ValueError("the controller's derivative filters have different sample times")
    hdr[P_INV] = inv
    has_lp = flex._lp_f is not None
    hdr[P_HAS_LP] = 1.0 if has_lp else 0.0
    if has_lp:
        for off, lp in ((P_LPF, flex._lp_f), (P_LPM, flex._lp_m)):
            hdr[off:off + 5] = (lp.b0, lp.b1, lp.b2, lp.a1, lp.a2)
    n = rec.n
    hdr[P_REC_N] = float(n)
    hdr[P_REC_DX] = rec.dx
    hdr[P_REC_INV_DT] = rec.inv_dt
    hdr[P_REC_EI] = rec.ei
    hdr[P_REC_RHO] = rec.rho
    hdr[P_REC_DERIV] = 1.0 if rec._deriv else 0.0
    rinv = rec._fdy0._inv
    if any(f._inv != rinv for f in rec._fy + rec._fv):
        raise ValueError("the recursion's derivative filters have different sample times")
    hdr[P_REC_INV] = rinv
    tab = _table_block(flex.table)
    hdr[P_OFF_TAB] = float(P_HDR)
    blocks = [hdr, tab]
    if flex.table_dm is not None:
        hdr[P_HAS_DM] = 1.0
        hdr[P_OFF_DM] = float(P_HDR + tab.size)
        blocks.append(_table_block(flex.table_dm))
    p = np.concatenate(blocks).astype(np.float64)

    o_yp, o_vp, o_fy, o_fv, o_fdy0, o_y, size = rec_offsets(n)
    n1 = n + 1
    s = np.zeros(size)
    s[S_INT_V] = flex._int_v
    s[S_INT_W] = flex._int_w
    s[S_Y_L] = flex._y_l
    s[S_DY_L] = flex._dy_l
    s[S_VR_PREV] = flex._vr_prev
    s[S_WR_PREV] = flex._wr_prev
    s[S_PRIMED] = 1.0 if flex._primed else 0.0
    for off, f in zip((S_D_PD, S_D_SD, S_D_P, S_D_S, S_D_VR, S_D_WR), filters):
        deriv_pack(f, s, off)
    if has_lp:
        lowpass_pack(flex._lp_f, s, S_LP_F)
        lowpass_pack(flex._lp_m, s, S_LP_M)
    s[S_REC_PRIMED] = 1.0 if rec._primed else 0.0
    s[S_REC_DY0_PREV] = rec._dy0_prev
    s[o_yp:o_yp + n1] = [float(v) for v in rec._y_prev]
    s[o_vp:o_vp + n1] = [float(v) for v in rec._v_prev]
    for j in range(n1):
        deriv_pack(rec._fy[j], s, o_fy + DERIV_SLOTS * j)
        deriv_pack(rec._fv[j], s, o_fv + DERIV_SLOTS * j)
    deriv_pack(rec._fdy0, s, o_fdy0)
    for k, arr in enumerate((rec.y, rec.dy, rec.d2y, rec.d3y, rec.ydot, rec.yddot)):
        s[o_y + k * n1:o_y + (k + 1) * n1] = [float(v) for v in arr]
    return p, s
