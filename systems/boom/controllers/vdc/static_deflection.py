"""Static tip deflection of the controller's FE boom vs boom angle (the desired sag of thesis Sec. 5.2.4).

:class:`StaticDeflectionTable` tabulates it at construction; one lookup is
:func:`static_lookup`, a plain function over the table's float vector
(:attr:`StaticDeflectionTable.block`; numba-compilable,
:mod:`vdc.jit`), which the flexible link
(:mod:`systems.boom.controllers.vdc.flexible_link`) keeps inside its constants.
Units: rad, m.
"""

from __future__ import annotations

import math

import numpy as np

from systems.boom.params.beam import BoomParams
from systems.boom.params.geometry import ClosedChainGeometry

__all__ = ["TAB_HDR", "StaticDeflectionTable", "static_lookup"]


class StaticDeflectionTable:
    """Static tip deflection/slope under gravity vs boom angle, linear interpolation.

    Built once from ``fem.static_deflection(fem.assemble(fem.BeamFE.from_boom(
    boom, geometry), n_elements), θ)`` on a uniform grid of angles; clamped
    outside the grid.  (The linear FE static solution is exactly proportional
    to cos θ; the table does not rely on that.)

    With ``axial_gravity`` the axial weight ``g sin θ`` (tip load plus beam,
    compressing the lifted span) softens the beam: the table solves
    ``(K_qq − g sin θ K_G) q = F_q − G_q`` with the geometric stiffness
    ``K_G`` of :func:`systems.boom.controllers.vdc.observer.geometric_stiffness` — the same P-δ model
    the tip observer uses.  It adds 2 % (22.68°) to 4 % (50°) to the sag,
    3.7-5.2 mm at the tip.  Without it the desired tip ``y_d(l)`` (this
    table) and the measured tip ``y(l) = Lθ + ŷ_t`` (the observer, with P-δ)
    disagree by those millimetres at rest, and the tip objective of
    eq. 5.23 and its integral (5.25) pull the boom angle off its target by
    ~5.2 mm / 4.5 m ≈ 0.07° (measured on the plant: a final boom-angle error
    of -0.04° to -0.06°, growing with k_fI).

    Parameters
    ----------
    boom, geometry
        The controller's model of the boom (its tip load included).
    theta_min_rad, theta_max_rad : float
        Grid range (rad).
    step_rad : float
        Grid step (rad).
    n_elements : int
        Hermite elements of the FE model.
    axial_gravity : bool
        Include the P-δ softening by the axial weight (see above).
    """

    __slots__ = ("theta0", "step", "inv_step", "n", "block")

    def __init__(
        self,
        boom: BoomParams,
        geometry: ClosedChainGeometry,
        *,
        theta_min_rad: float,
        theta_max_rad: float,
        step_rad: float = math.radians(0.5),
        n_elements: int = 20,
        axial_gravity: bool = False,
    ) -> None:
        import fem  # numpy/scipy only; construction time

        if not theta_max_rad > theta_min_rad or not step_rad > 0.0:
            raise ValueError("need theta_max_rad > theta_min_rad and step_rad > 0")
        model = fem.assemble(fem.BeamFE.from_boom(boom, geometry), n_elements)
        n = int(math.ceil((theta_max_rad - theta_min_rad) / step_rad)) + 1
        thetas = theta_min_rad + step_rad * np.arange(n)
        ys, ps = [], []
        if axial_gravity:
            import scipy.linalg

            from fem.loads import DEFAULT_GRAVITY_M_S2, gravity_load
            from systems.boom.controllers.vdc.observer import geometric_stiffness

            k_g = geometric_stiffness(model)
            g = DEFAULT_GRAVITY_M_S2
        for th in thetas:
            if axial_gravity:
                rhs = -gravity_load(model, float(th), gravity_m_s2=g)[1:]
                q = scipy.linalg.solve(model.k_qq - g * math.sin(float(th)) * k_g, rhs)
                ys.append(float(q[model.tip_deflection_index]))
                ps.append(float(q[model.tip_slope_index]))
                continue
            s = fem.static_deflection(model, float(th))
            ys.append(s.tip_deflection_m)
            ps.append(s.tip_slope_rad)
        self.theta0 = float(theta_min_rad)
        self.step = float(step_rad)
        self.inv_step = 1.0 / self.step
        self.n = n
        y = [float(v) for v in ys]
        phi = [float(v) for v in ps]
        dy = [(y[i + 1] - y[i]) * self.inv_step for i in range(n - 1)] + [0.0]
        dphi = [(phi[i + 1] - phi[i]) * self.inv_step for i in range(n - 1)] + [0.0]
        self._set(y, phi, dy, dphi)

    def _set(self, y, phi, dy, dphi) -> None:
        m = len(y)
        if not (len(phi) == len(dy) == len(dphi) == m) or m < 1 or self.n - 1 > m:
            raise ValueError(f"static table lists of lengths {len(y)}, {len(phi)}, {len(dy)}, {len(dphi)} "
                             f"do not fit n = {self.n}")
        #: The table as :func:`static_lookup` reads it: θ0, step, 1/step, n, m, then y, φ, dy/dθ, dφ/dθ (m each).
        self.block = np.concatenate([[self.theta0, self.step, self.inv_step, float(self.n), float(m)],
                                     y, phi, dy, dphi]).astype(np.float64)

    def _column(k):  # noqa: N805 - property factory
        def get(self):
            m = int(self.block[TAB_M])
            return self.block[TAB_HDR + k * m:TAB_HDR + (k + 1) * m]

        def put(self, values):
            cols = [self._column_values(j) for j in range(4)]
            cols[k] = [float(v) for v in values]
            if len(cols[k]) != len(cols[0 if k else 1]):  # a new length: all four are replaced together
                cols = [c[:len(cols[k])] for c in cols]
            self._set(*cols)

        return property(get, put, doc=("y_t", "φ_t", "dy_t/dθ", "dφ_t/dθ")[k] + " on the grid (a view).")

    def _column_values(self, k: int) -> list[float]:
        m = int(self.block[TAB_M])
        return self.block[TAB_HDR + k * m:TAB_HDR + (k + 1) * m].tolist()

    y = _column(0)
    phi = _column(1)
    dy = _column(2)
    dphi = _column(3)
    del _column

    def lookup(self, theta: float) -> tuple[float, float, float, float]:
        """``(y_t, φ_t, dy_t/dθ, dφ_t/dθ)`` of the static deflection at θ (m, rad, m/rad, -), :func:`static_lookup`."""
        return static_lookup(self.block, 0, theta)


#: Header of a :class:`StaticDeflectionTable` block: θ0, step, 1/step, n (grid points), m (list length).
TAB_THETA0, TAB_STEP, TAB_INV_STEP, TAB_N, TAB_M = range(5)
TAB_HDR = 5


def static_lookup(tab, o, theta):
    """``(y_t, φ_t, dy_t/dθ, dφ_t/dθ)`` at θ of the table block at ``tab[o:]`` (linear, clamped outside)."""
    step = tab[o + TAB_STEP]
    n = int(tab[o + TAB_N])
    m = int(tab[o + TAB_M])
    oy = o + TAB_HDR
    op = oy + m
    ody = op + m
    odp = ody + m
    s = (theta - tab[o + TAB_THETA0]) * tab[o + TAB_INV_STEP]
    if s < 0.0:
        return tab[oy], tab[op], 0.0, 0.0
    if s != s:
        raise ValueError("cannot convert float NaN to integer")
    if s == math.inf:
        raise OverflowError("cannot convert float infinity to integer")
    if s >= n - 1.0:  # int(s) >= n - 1
        return tab[oy + m - 1], tab[op + m - 1], 0.0, 0.0
    i = int(s)
    f = s - i
    dy = tab[ody + i]
    dp = tab[odp + i]
    h = f * step
    return tab[oy + i] + h * dy, tab[op + i] + h * dp, dy, dp
