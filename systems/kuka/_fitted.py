"""The fitted link inertial parameters and rotor inertias (written by :mod:`systems.kuka.studies.fit_inertia`).

Do not edit by hand: ``python -m systems.kuka.studies.fit_inertia --write``
rewrites this file from its least-squares fit to OCL's identified model.
"""

from systems.kuka.params import LinkParams

FITTED_LINKS = (
    LinkParams('link1', (0, 0, 0), (0, 0, 1), 70.5052,
               (-0.00112188, -0.0012594, 0.235858), (2.39462, 2.39462, 2.34798, 0, 0, 0)),
    LinkParams('link2', (0, 0, 1.02), (-1, 0, 0), 127.055,
               (-0.036492, -0.00266272, -0.404872), (6.69183, 0.599107, 7.29074, 0, 0, 0)),
    LinkParams('link3', (0, 0, 0.48), (-1, 0, 0), 22.838,
               (0.0577076, -0.0017178, -0.17283), (0.289815, 0.110503, 0.400119, 0, 0, 0)),
    LinkParams('link4', (0, 0, 0.645), (0, 0, 1), 2,
               (0.000661294, 0.00192561, -0.000549775), (0.0254105, 0.00302257, 0.0282331, 0, 0, 0)),
    LinkParams('link5', (0, 0, 0), (-1, 0, 0), 2.09682,
               (0.00121316, 0.00357529, -0.0135496), (0.0336493, 0.00139251, 0.0348418, 0, 0, 0)),
    LinkParams('link6', (0, 0, 0), (0, 0, 1), 5,
               (-0.00145958, -0.00451085, -0.0326449), (0.0149089, 0.0149735, 0.0296824, 0, 0, 0)),
)
FITTED_ROTOR_INERTIA_KG_M2 = (0.000592416, 2e-05, 0.0009935, 0.000108189, 0.000140202, 0.00012731)
