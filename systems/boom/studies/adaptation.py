"""Measure the reference drives of the boom VDC's adaptation (:data:`systems.boom.controllers.vdc.adaptive.S_REF`).

``python -m systems.boom.studies.adaptation`` runs the nominal measurement 1 (seed 0)
with the adaptive VDC's bookkeeping but no adaptation (every estimate stays
nominal) and prints the RMS of every drive ``s_i`` before the rate limit, in
the form of :data:`systems.boom.controllers.vdc.adaptive.S_REF`.  The gain rule of
:func:`systems.boom.controllers.vdc.adaptive.parameter_table` divides each parameter's range by it.
"""

from __future__ import annotations

import warnings

import numpy as np

__all__ = ["measure_reference_drives"]


def measure_reference_drives(*, seed: int = 0) -> dict[str, float]:
    """RMS of every raw drive on the nominal measurement 1, adaptation off (parameter name → RMS)."""
    from scenarios.loop import Simulation
    from scenarios.registry import SCENARIOS
    from scenarios.runner import RunConfig
    from systems.boom.controllers import default_settings

    config = RunConfig("measurement1", controller="vdc", record=False, write=False, seed=seed,
                       settings=default_settings("vdc", adapt=True))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        setup = SCENARIOS["measurement1"].setup(config)
    controller = setup.controller
    adaptation = controller.adaptation
    adaptation.adapter.enabled = False  # the fixed controller with the bookkeeping
    drives = []
    step = controller.step

    def recording_step(t_s, meas):
        out = step(t_s, meas)
        drives.append(adaptation.raw_drives)
        return out

    controller.step = recording_step
    Simulation(setup.plant, setup.sensors, controller).run(setup.duration_s)
    rms = np.sqrt(np.mean(np.square(np.asarray(drives)), axis=0))
    return {name: float(v) for name, v in zip(adaptation.names, rms)}


def main() -> None:
    for name, value in measure_reference_drives().items():
        print(f'    "{name}": {value:.4g},')


if __name__ == "__main__":
    main()
