"""The fitted link inertial parameters and rotor inertias (written by :mod:`systems.kuka.studies.fit_inertia`).

Do not edit by hand: ``python -m systems.kuka.studies.fit_inertia --write``
rewrites this file from its least-squares fit to OCL's identified model.
"""

from systems.kuka.params import LinkParams

FITTED_LINKS = (
    LinkParams('link1', (0, 0, 0), (0, 0, 1), 70.4823,
               (0.00116599, -0.000103146, 0.634334), (5.54046, 5.54046, 3.47984, 0, 0, 0)),
    LinkParams('link2', (0, 0, 1.02), (-1, 0, 0), 133.995,
               (-0.0326791, -0.0024775, -0.360047), (3.63651, 1.87221, 3.53409, 0, 0, 0)),
    LinkParams('link3', (0, 0, 0.48), (-1, 0, 0), 18.8868,
               (0.100241, -0.000554191, -0.122393), (1.45474, 1.31277, 0.458211, 0, 0, 0)),
    LinkParams('link4', (0, 0, 0.645), (0, 0, 1), 2.74531,
               (0.0996561, 0.0528022, 0.00252129), (0.220708, 0.206436, 0.0379657, 0, 0, 0)),
    LinkParams('link5', (0, 0, 0), (-1, 0, 0), 1.72219,
               (0.0967218, 0.0325489, -0.131303), (0.0376085, 0.0148744, 0.0421583, 0, 0, 0)),
    LinkParams('link6', (0, 0, 0), (0, 0, 1), 1.94168,
               (0.0196682, -0.0196511, -0.0397939), (0.0214911, 0.022352, 0.0356301, 0, 0, 0)),
)
FITTED_ROTOR_INERTIA_KG_M2 = (0.000869047, 0.000774372, 0.0009935, 0.000107384, 0.00013982, 0.000126885)
