"""The fitted link inertial parameters and rotor inertias (written by :mod:`systems.kuka.studies.fit_inertia`).

Do not edit by hand: ``python -m systems.kuka.studies.fit_inertia --write``
rewrites this file from its least-squares fit to OCL's identified model.
"""

from systems.kuka.params import LinkParams

# First guess before the fit (committed so the interface exists); replaced by the fit's output.
FITTED_LINKS = (
    LinkParams("link1", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 80.0, (0.0, 0.0, 0.6), (6.0, 6.0, 4.0, 0.0, 0.0, 0.0)),
    LinkParams("link2", (0.0, 0.0, 1.020), (-1.0, 0.0, 0.0), 120.0, (0.0, 0.0, -0.40), (4.0, 4.0, 2.0, 0.0, 0.0, 0.0)),
    LinkParams("link3", (0.0, 0.0, 0.480), (-1.0, 0.0, 0.0), 25.0, (0.0, 0.0, -0.06), (1.5, 1.5, 0.3, 0.0, 0.0, 0.0)),
    LinkParams("link4", (0.0, 0.0, 0.645), (0.0, 0.0, 1.0), 3.0, (0.0, 0.0, 0.0), (0.01, 0.01, 0.01, 0.0, 0.0, 0.0)),
    LinkParams("link5", (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0), 2.0, (0.0, 0.0, 0.0), (0.005, 0.005, 0.005, 0.0, 0.0, 0.0)),
    LinkParams("link6", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 1.0, (0.0, 0.0, 0.08), (0.002, 0.002, 0.002, 0.0, 0.0, 0.0)),
)
FITTED_ROTOR_INERTIA_KG_M2 = (1.0e-3, 1.0e-3, 0.9935e-3, 1.1e-4, 1.45e-4, 1.29e-4)
