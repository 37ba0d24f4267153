"""Shared, cached seed-004 designs for the control tests (the designs take ~1 s)."""

from __future__ import annotations

import functools
import warnings

import pytest

from systems.cart_arm.controllers.design import FLDesign, design_fl
from systems.cart_arm.params import CartArmParams


@functools.cache
def _design(articulated: bool) -> FLDesign:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # place_poles' convergence note on the YT iteration
        return design_fl(CartArmParams(articulated=articulated))


@pytest.fixture(scope="session")
def design_one() -> FLDesign:
    return _design(False)


@pytest.fixture(scope="session")
def design_art() -> FLDesign:
    return _design(True)
