"""The ``eig`` case ``slider-crank-rod``: the mechanism at rest at θ = 0, motor at i_q* = 0.

Two physics steps (5 µs) of the MuJoCo model linearised by finite
differences (:mod:`scenarios.linearize`), not the 50 µs control period: the
chain's highest modes (up to 31.5 kHz) lie above that period's Nyquist
frequency (10 kHz) and would alias into spurious low modes.  The oscillatory
modes are the rod's bending modes in the closed loop (pinned at A on the
crank, at B on the piston) with their damping; the crank's rigid mode is a
zero/real pole, the loop closure's fast real poles follow from its solref.
"""

from __future__ import annotations



def build(closed_loop: bool) -> dict:
    from systems.slider_crank.plant import SliderCrankPlant

    if closed_loop:
        raise ValueError("slider-crank-rod has no closed-loop case: the VSC laws carry an integral and a "
                         "time-varying reference, not a static law at an equilibrium")
    plant = SliderCrankPlant()
    plant.reset(0.0, 0.0)
    plant.start()
    return {"plant": plant, "period_s": 2.0 * plant.model.opt.timestep, "command": (0.0,), "eps": 1e-7}
