"""Element matrices of the rotating Hermite beam element (thesis Sec. 4.3-4.4).

Each element ``i`` spans ``X ∈ [a, a + h]`` with ``a = l0 + x_i`` the radius
of its left node from the rotation axis and ``h`` its length.  The element
DOFs are ordered ``[θ, v1, φ1, v2, φ2]``: the rigid rotation ``θ`` (rad)
shared by all elements, then deflection (m) and slope (rad) of the left and
right nodes, i.e. the thesis' ``q1..q4`` of eq. 4.8.  The transverse
deflection inside the element is ``w(ξ) = Σ Φ_k(ξ) q_k`` with the Hermite
cubics of eq. 4.9-4.12, ``ξ = X - a ∈ [0, h]``.

Kinetic energy.  Eq. 4.6 is printed without the factor 1/2; the element
kinetic energy used here is

    T_e = ½ ∫_a^{a+h} ρ (ẇ + X θ̇)² dX = ½ q̇_eᵀ M_e q̇_e,

which gives the 3 × 3 block structure of eq. 4.17 over ``[θ | v1 φ1 | v2 φ2]``:
M11 (eq. 4.18; the printed version drops the factor ``h`` and a bracket),
M12 and M13 (eq. 4.19-4.21, whose printed brackets are garbled: the exact
integrals are used) and the standard consistent beam mass blocks M22, M23,
M33 (eq. 4.22).  The blocks and their integrals: docs/components.md (fem/elements.py, "The mass
blocks' integrals").

As in the thesis (and in the linear theory it follows) the centrifugal term
``½ ρ θ̇² w²`` of the exact kinetic energy and axial foreshortening are
neglected, so the model has no centrifugal stiffening/softening.

Potential energy.  Eq. 4.7 likewise lacks the ½:
``V_e = ½ ∫ EI (w'')² dX = ½ q_eᵀ K_e q_e`` gives ``K22, K23, K33`` of
eq. 4.23-4.24 (eq. 4.24 is printed as "M12" but is the stiffness coupling
block ``K23``).
"""

from __future__ import annotations

import numpy as np

from fem._validate import check_real

__all__ = [
    "element_gravity_load",
    "element_mass_matrix",
    "element_stiffness_matrix",
    "tip_mass_matrix",
]


def _flexible_consistent_mass(rho: float, h: float) -> np.ndarray:
    """4 × 4 consistent mass over ``[v1, φ1, v2, φ2]``: blocks M22, M23, M33 (eq. 4.22)."""
    return (rho * h / 420.0) * np.array(
        [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ]
    )


def _flexible_hrz_mass(rho: float, h: float) -> np.ndarray:
    """4 × 4 diagonal (HRZ) mass over ``[v1, φ1, v2, φ2]`` (Sec. 4.5).

    Hinton-Rock-Zienkiewicz lumping, the procedure of Sec. 4.5 steps (a)-(c)
    applied per element: the translational diagonal terms of the consistent
    matrix sum to ``S_e = 2·156 ρh/420``; *every* diagonal term (deflection
    and slope) is multiplied by ``m_e / S_e`` with ``m_e = ρh`` the element
    mass, and the off-diagonal terms are dropped.  This conserves the
    element's translational mass exactly and gives the classic
    ``diag(ρh/2, ρh³/78, ρh/2, ρh³/78)``.

    Eq. 4.31-4.32 write the same idea on the assembled ``M_qq`` with the
    ratio printed upside down (``S_diag M_ii / m_e``) and only for the
    deflection entries; taken literally that would not conserve mass, so the
    element-level form of steps (a)-(c) is implemented.
    """
    consistent = _flexible_consistent_mass(rho, h)
    diag = np.diag(consistent).copy()
    translational_sum = diag[0] + diag[2]
    return np.diag(diag * (rho * h / translational_sum))


def element_mass_matrix(
    mass_per_length_kg_m: float,
    element_length_m: float,
    start_radius_m: float,
    *,
    lumped: bool = False,
) -> np.ndarray:
    """Element mass matrix ``M_e`` of eq. 4.17 over ``[θ, v1, φ1, v2, φ2]``.

    Parameters
    ----------
    mass_per_length_kg_m : float
        ``ρ`` (kg/m).
    element_length_m : float
        ``h`` (m).
    start_radius_m : float
        ``a = l0 + x_i``: radius of the element's left node from the rotation
        axis (m).
    lumped : bool, optional
        If False (default) the consistent matrix of eq. 4.18-4.22.  If True
        the HRZ lumped-mass element of Sec. 4.5: the flexible 4 × 4 part is
        ``diag(m, J, m, J)`` with ``m = ρh/2``, ``J = ρh³/78`` (see
        :func:`_flexible_hrz_mass`), and the rigid-rotation row and column
        are those of the *same* lumped kinetic energy
        ``T = ½ Σ_nodes [m (X θ̇ + v̇)² + J (θ̇ + φ̇)²]``:
        ``M11 = m a² + m (a+h)² + 2J``, ``M1· = [m a, J, m (a+h), J]``.

    Returns
    -------
    numpy.ndarray, shape (5, 5)
        Symmetric; units kg, kg m, kg m² according to the DOF pair.

    Notes
    -----
    The thesis diagonalizes only ``M_qq`` and keeps the consistent coupling
    ``M_qθ`` and ``M_θθ``.  That mixture is not a kinetic energy and makes the
    global ``M`` indefinite for the project's boom; deriving the θ row from the
    lumped energy keeps ``M`` positive definite, at an O(h²) relative error in
    ``M_θθ`` (the first mass moment stays exact).  The numbers: docs/components.md (fem/elements.py,
    "Why the lumped θ row comes from the lumped energy").
    """
    rho = check_real("mass_per_length_kg_m", mass_per_length_kg_m, positive=True)
    h = check_real("element_length_m", element_length_m, positive=True)
    a = check_real("start_radius_m", start_radius_m, positive=False)
    m = np.zeros((5, 5))
    if lumped:
        flex = _flexible_hrz_mass(rho, h)
        node_mass, node_inertia = flex[0, 0], flex[1, 1]
        coupling = np.array([node_mass * a, node_inertia, node_mass * (a + h), node_inertia])
        m[0, 0] = node_mass * (a * a + (a + h) ** 2) + 2.0 * node_inertia
    else:
        flex = _flexible_consistent_mass(rho, h)
        # M11, eq. 4.18 (derived from T_e = ½∫ρ(ẇ + Xθ̇)² dX; see module docstring).
        m[0, 0] = rho * h * (a * a + a * (a + h) + (a + h) ** 2) / 3.0
        # M12, M13, eq. 4.19-4.21 (derived, the printed brackets are garbled).
        coupling = rho * h * np.array(
            [
                a / 2.0 + 3.0 * h / 20.0,
                a * h / 12.0 + h * h / 30.0,
                a / 2.0 + 7.0 * h / 20.0,
                -a * h / 12.0 - h * h / 20.0,
            ]
        )
    m[0, 1:] = coupling
    m[1:, 0] = coupling
    m[1:, 1:] = flex
    return m


def element_stiffness_matrix(bending_stiffness_n_m2: float, element_length_m: float) -> np.ndarray:
    """Element stiffness matrix ``K_e`` of eq. 4.17 over ``[θ, v1, φ1, v2, φ2]``.

    Blocks ``K22, K33`` are eq. 4.23 and ``K23`` eq. 4.24 (printed there under
    the wrong label "M12").  The rigid-rotation row and column are zero.

    Parameters
    ----------
    bending_stiffness_n_m2 : float
        ``EI`` (N m²).
    element_length_m : float
        ``h`` (m).

    Returns
    -------
    numpy.ndarray, shape (5, 5)
        Symmetric; units N/m, N, N m according to the DOF pair.
    """
    ei = check_real("bending_stiffness_n_m2", bending_stiffness_n_m2, positive=True)
    h = check_real("element_length_m", element_length_m, positive=True)
    k = np.zeros((5, 5))
    k[1:, 1:] = (ei / h**3) * np.array(
        [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ]
    )
    return k


def tip_mass_matrix(tip_mass_kg: float, tip_inertia_kg_m2: float, tip_radius_m: float) -> np.ndarray:
    """Tip-body mass matrix ``M_t`` of eq. 4.25-4.26 over ``[θ, v_N, φ_N]``.

    From ``T_t = ½ m_tip (R θ̇ + v̇_N)² + ½ I_t (θ̇ + φ̇_N)²`` with
    ``R = l0 + l`` the radius of the free end (the point mass sits on the
    beam axis at the free end, its body rotates with the end slope):
    ``M11^t = I_t + m_tip R²``, ``M12^t = [m_tip R, I_t]``,
    ``M22^t = diag(m_tip, I_t)``.

    Parameters
    ----------
    tip_mass_kg : float
        ``m_tip`` (kg).
    tip_inertia_kg_m2 : float
        ``I_t`` (kg m²), about the tip body's centre.
    tip_radius_m : float
        ``R = l0 + l`` (m).

    Returns
    -------
    numpy.ndarray, shape (3, 3)
    """
    m = check_real("tip_mass_kg", tip_mass_kg, positive=False)
    it = check_real("tip_inertia_kg_m2", tip_inertia_kg_m2, positive=False)
    r = check_real("tip_radius_m", tip_radius_m, positive=False)
    return np.array(
        [
            [it + m * r * r, m * r, it],
            [m * r, m, 0.0],
            [it, 0.0, it],
        ]
    )


def element_gravity_load(mass_per_length_kg_m: float, element_length_m: float) -> np.ndarray:
    """Consistent nodal load of a unit uniform transverse acceleration, ``[v1, φ1, v2, φ2]``.

    A uniform line load ``ρ a_n`` (N/m, ``a_n`` the transverse acceleration,
    e.g. ``g cos θ``) gives the consistent nodal loads
    ``∫ ρ a_n Φ_k dξ = (m_e a_n / 12) [6, h, 6, -h]`` with ``m_e = ρh``.
    Eq. 4.34 prints ``(m_e g / 12) [6h, h, 6h, -h²]``, which carries an extra
    factor ``h`` on every entry (dimensionally wrong); the vector here is the
    correct one.  The returned vector is per unit acceleration (kg, kg m):
    multiply by ``a_n`` (m/s²) to get N, N m.

    Parameters
    ----------
    mass_per_length_kg_m : float
        ``ρ`` (kg/m).
    element_length_m : float
        ``h`` (m).

    Returns
    -------
    numpy.ndarray, shape (4,)
    """
    rho = check_real("mass_per_length_kg_m", mass_per_length_kg_m, positive=True)
    h = check_real("element_length_m", element_length_m, positive=True)
    return (rho * h / 12.0) * np.array([6.0, h, 6.0, -h])
