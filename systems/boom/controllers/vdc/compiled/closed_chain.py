"""Parameter vector of the compiled closed chain (:mod:`systems.boom.controllers.vdc.compiled._closed_chain`).

Pure Python, no numba: :func:`pack_chain` copies every constant of a
:class:`systems.boom.controllers.vdc.kinematics.ClosedChainKinematics` and a
:class:`systems.boom.controllers.vdc.closed_chain.ClosedChainModel` into one float64 vector ``p``;
the kernels read it by the index constants below.  The values are copied
as they are (no arithmetic), so the kernels see exactly the floats the
Python objects use.

The chain has no time state (:class:`ClosedChainModel` holds only Θ_A, K_A
and the kinematics, the kinematics is a frozen dataclass): ``p`` is all the
kernels need.  Θ_A and K_A are frozen at pack time; the parameter adaptation
(which rewrites ``chain.theta_b11`` ...) keeps using the Python path, or
re-packs.

Layout of ``p`` (length :data:`P_LEN` = 65)
-------------------------------------------
=====================  ====  =================================================
name                   idx   value
=====================  ====  =================================================
``P_PHI_Q``            0     ``kin.phi_q`` (Φ_q, rad)
``P_L1``, ``P_L2``     1, 2  ``kin.l1``, ``kin.l2`` (m)
``P_X0``               3     ``kin.x0`` (m)
``P_LSQ``              4     ``kin._lsq`` = L1² + L2²
``P_L1L2``             5     ``kin._l1l2`` = L1 L2
``P_DSQ``              6     ``kin._dsq`` = L1² - L2²
``P_B1_ANGLE``         7     ``kin.b1_angle`` (φ_B1, rad)
``P_B3_ANGLE``         8     ``kin.b3_angle_in_tcc`` (rad)
``P_TCC_B3``           9-12  ``kin.tcc_b3`` (cos, sin, rx, ry)
``P_B11_T1``           13-16 ``kin.b11_t1`` (cos, sin, rx, ry)
``P_B3_UNIT``          17-18 ``kin._b3_unit`` (u0, u1)
``P_THETA_MIN/MAX``    19-20 ``kin.theta_min``, ``kin.theta_max`` (rad)
``P_STROKE``           21    ``kin.stroke`` (m)
``P_G``                22    |g| of :func:`vdc.planar.gravity_in_frame`
``P_SIN_GAMMA_MIN``    23    :data:`systems.boom.controllers.vdc.closed_chain.SIN_GAMMA_MIN`
``P_K_ANY``            24    1.0 if any K_A entry is non-zero (``chain._k_any``)
``P_THETA_B1``         25-30 ``chain.theta_b1`` (Θ_B1, eq. 5.103)
``P_THETA_B11``        31-36 ``chain.theta_b11``
``P_THETA_B21``        37-42 ``chain.theta_b21``
``P_THETA_B22``        43-48 ``chain.theta_b22``
``P_K_B1``             49-51 ``chain.k_b1``
``P_K_B11``            52-54 ``chain.k_b11``
``P_K_B21``            55-57 ``chain.k_b21``
``P_K_B22``            58-60 ``chain.k_b22``
``P_VERSION``          61    layout version (1.0)
(reserved)             62-64 0.0
=====================  ====  =================================================
"""

from __future__ import annotations

import numpy as np

__all__ = ["CHAIN_OUT", "CHAIN_OUT_INDEX", "P_LEN", "pack_chain"]

P_PHI_Q = 0
P_L1 = 1
P_L2 = 2
P_X0 = 3
P_LSQ = 4
P_L1L2 = 5
P_DSQ = 6
P_B1_ANGLE = 7
P_B3_ANGLE = 8
P_TCC_B3 = 9
P_B11_T1 = 13
P_B3_UNIT = 17
P_THETA_MIN = 19
P_THETA_MAX = 20
P_STROKE = 21
P_G = 22
P_SIN_GAMMA_MIN = 23
P_K_ANY = 24
P_THETA_B1 = 25
P_THETA_B11 = 31
P_THETA_B21 = 37
P_THETA_B22 = 43
P_K_B1 = 49
P_K_B11 = 52
P_K_B21 = 55
P_K_B22 = 58
P_VERSION = 61
P_LEN = 65

LAYOUT_VERSION = 1.0

#: What :func:`systems.boom.controllers.vdc.compiled._closed_chain.chain_step` writes to ``out[0:len(CHAIN_OUT)]``,
#: named as in :data:`systems.boom.controllers.vdc.controller.RECORD_KEYS` (``f_tcc_*``/``m_tcc`` are ``^Tcc F_r``;
#: ``f_c_model`` and the ``vpf_*`` are 0.0 without ``compute_vpf``).
CHAIN_OUT: tuple[str, ...] = (
    "f_cr", "alpha1", "alpha2", "eta_x", "eta_y", "eta_z", "f_tcc_x", "f_tcc_y", "m_tcc",
    "f_c_model",
    "vpf_bcc", "vpf_b1", "vpf_b11", "vpf_t1", "vpf_b2", "vpf_b21", "vpf_b22", "vpf_t2", "vpf_tcc",
)  # fmt: skip

#: name -> index in ``out``.
CHAIN_OUT_INDEX: dict[str, int] = {name: i for i, name in enumerate(CHAIN_OUT)}


def pack_chain(kin, chain) -> np.ndarray:
    """Every constant of ``kin`` (ClosedChainKinematics) and ``chain`` (ClosedChainModel) as a float64 vector.

    Parameters
    ----------
    kin : systems.boom.controllers.vdc.kinematics.ClosedChainKinematics
    chain : systems.boom.controllers.vdc.closed_chain.ClosedChainModel
        Normally built on ``kin`` (``chain.kin is kin``); a chain built on
        another kinematics is refused, since the Python path would use
        ``chain.kin`` for the transforms and velocities.

    Returns
    -------
    numpy.ndarray
        Shape ``(P_LEN,)``, layout in the module docstring.
    """
    from systems.boom.controllers.vdc.closed_chain import SIN_GAMMA_MIN
    from vdc.planar import G_MAGNITUDE

    if chain.kin is not kin and chain.kin != kin:
        raise ValueError("chain.kin differs from kin: pack the kinematics the chain uses")
    p = np.zeros(P_LEN, dtype=np.float64)
    p[P_PHI_Q] = kin.phi_q
    p[P_L1] = kin.l1
    p[P_L2] = kin.l2
    p[P_X0] = kin.x0
    p[P_LSQ] = kin._lsq
    p[P_L1L2] = kin._l1l2
    p[P_DSQ] = kin._dsq
    p[P_B1_ANGLE] = kin.b1_angle
    p[P_B3_ANGLE] = kin.b3_angle_in_tcc
    p[P_TCC_B3:P_TCC_B3 + 4] = tuple(kin.tcc_b3)
    p[P_B11_T1:P_B11_T1 + 4] = tuple(kin.b11_t1)
    p[P_B3_UNIT:P_B3_UNIT + 2] = kin._b3_unit
    p[P_THETA_MIN] = kin.theta_min
    p[P_THETA_MAX] = kin.theta_max
    p[P_STROKE] = kin.stroke
    p[P_G] = G_MAGNITUDE
    p[P_SIN_GAMMA_MIN] = SIN_GAMMA_MIN
    p[P_K_ANY] = 1.0 if chain._k_any else 0.0
    for i, th in ((P_THETA_B1, chain.theta_b1), (P_THETA_B11, chain.theta_b11),
                  (P_THETA_B21, chain.theta_b21), (P_THETA_B22, chain.theta_b22)):
        if len(th) != 6:
            raise ValueError(f"Θ_A must have 6 entries, got {th!r}")
        p[i:i + 6] = th
    for i, k in ((P_K_B1, chain.k_b1), (P_K_B11, chain.k_b11), (P_K_B21, chain.k_b21), (P_K_B22, chain.k_b22)):
        if len(k) != 3:
            raise ValueError(f"K_A must have 3 entries, got {k!r}")
        p[i:i + 3] = k
    p[P_VERSION] = LAYOUT_VERSION
    return p
