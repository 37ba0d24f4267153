"""State-space form of the clamped beam for the observer (thesis Appendix B, eq. 1-6).

The clamped beam in the rotating frame,

    M_qq q̈ + C q̇ + K_qq q = -M_qθ θ̈ + e_N f_tip - r g_n,

is written as ``ẋ = A x + B u`` with ``x = [q, q̇]`` (eq. 4-6 of Appendix B)
and ``u = [θ̈, f_tip, g_n]``:

* ``θ̈`` – base (boom) angular acceleration (rad/s²), the base-excitation
  term ``-M_qθ θ̈``;
* ``f_tip`` – transverse tip force (N), positive along +w;
* ``g_n = g cos θ`` – transverse component of gravity (m/s²); with the
  boom angle known, gravity is an input like the others (drop the column
  and add it as a known constant term if preferred).

The observer itself (Riccati gains, Appendix B eq. 7-11) lives in
:mod:`systems.boom.controllers.vdc.observer` (package); this module only provides plain matrices.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg

from fem.assembly import FEModel
from fem.damping import rayleigh_damping

__all__ = ["INPUT_NAMES", "OUTPUT_KINDS", "output_matrix", "state_space"]

#: Input order of :func:`state_space`'s ``B`` columns.
INPUT_NAMES = ("base_accel_rad_s2", "tip_force_n", "transverse_gravity_m_s2")

#: Output kinds accepted by :func:`output_matrix`.
OUTPUT_KINDS = ("deflection", "slope", "deflection_rate", "slope_rate")


def state_space(
    model: FEModel,
    *,
    rayleigh: tuple[float, float] | None = None,
    gravity_input: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """``A, B`` of Appendix B eq. 5-6 for the clamped beam, ``x = [q, q̇]``.

    Parameters
    ----------
    model : FEModel
        Only ``M_qq``, ``K_qq``, ``M_qθ`` and the unit gravity load are used.
    rayleigh : (float, float), optional
        ``(α, β)`` of eq. 4.35 (1/s, s); default undamped.
    gravity_input : bool, optional
        Include the third input column ``g_n = g cos θ`` (default True).

    Returns
    -------
    A : numpy.ndarray, shape (4N, 4N)
        ``[[0, I], [-M⁻¹K, -M⁻¹C]]``.
    B : numpy.ndarray, shape (4N, 3) or (4N, 2)
        ``[[0], [M⁻¹ [-M_qθ, e_N, -r]]]``, columns in :data:`INPUT_NAMES`
        order (the last one only if ``gravity_input``).
    """
    n = model.n_flexible
    m = np.array(model.m_qq)
    k = np.array(model.k_qq)
    c = np.zeros((n, n)) if rayleigh is None else rayleigh_damping(model, *rayleigh)
    e_tip = np.zeros(n)
    e_tip[model.tip_deflection_index] = 1.0
    columns = [-np.array(model.m_qtheta), e_tip]
    if gravity_input:
        columns.append(-np.array(model.unit_load_kg))
    chol = scipy.linalg.cho_factor(m)
    m_inv_rhs = scipy.linalg.cho_solve(chol, np.column_stack([k, c] + [np.column_stack(columns)]))
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -m_inv_rhs[:, :n]
    a[n:, n:] = -m_inv_rhs[:, n : 2 * n]
    b = np.zeros((2 * n, len(columns)))
    b[n:] = m_inv_rhs[:, 2 * n :]
    return a, b


def output_matrix(model: FEModel, outputs: Sequence[tuple[str, int | str]]) -> np.ndarray:
    """Output matrix ``C`` (Appendix B eq. 2) picking nodal quantities of ``x = [q, q̇]``.

    The feedthrough ``D`` is zero for all these outputs.

    Parameters
    ----------
    model : FEModel
    outputs : sequence of (kind, node)
        ``kind`` in :data:`OUTPUT_KINDS`; ``node`` in ``1..N`` or ``"tip"``
        (node N).  ``("slope_rate", j)`` is what a gyro on node ``j`` measures
        relative to the rotating frame (rad/s; add θ̇ for the absolute
        rate); ``("deflection", "tip")``, ``("slope", "tip")`` give the tip
        deflection (m) and slope (rad).

    Returns
    -------
    numpy.ndarray, shape (len(outputs), 4N)
        One row per output, in order.
    """
    n = model.n_flexible
    rows = np.zeros((len(outputs), 2 * n))
    for i, item in enumerate(outputs):
        try:
            kind, node = item
        except (TypeError, ValueError):
            raise ValueError(f"outputs[{i}] must be a (kind, node) pair, got {item!r}") from None
        if kind not in OUTPUT_KINDS:
            raise ValueError(f"outputs[{i}] kind must be one of {OUTPUT_KINDS}, got {kind!r}")
        if isinstance(node, str):
            if node != "tip":
                raise ValueError(f"outputs[{i}] node must be an integer or 'tip', got {node!r}")
            node = model.n_elements
        rate = kind.endswith("_rate")
        j = model.dof_index(node, kind.removesuffix("_rate"))
        rows[i, j + (n if rate else 0)] = 1.0
    return rows
