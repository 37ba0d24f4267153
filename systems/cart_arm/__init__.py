"""Seed 004: flexible arm(s) on a cart, DC motors, feedback linearization (being built)."""

from __future__ import annotations

from scenarios.signals import Signal, SignalTable
from scenarios.system import System

SYSTEM = System(
    name="cart-arm",
    summary="flexible arm(s) on a cart driven by DC motors (seed 004)",
    signals=SignalTable((Signal("t", "s", "sample time", "time"),)),
    metrics=(),
    scenarios=(),
    controllers=("fl", "pd"),
)
