"""The boom's own CLI commands: ``python -m scenarios boom-modes`` and ``describe``."""

from __future__ import annotations

import argparse

from scenarios.cli import argument_type, positive_float
from systems.boom.options import LENGTH_RANGE_M, TIP_MASS_RANGE_KG
from systems.boom.params.constants import BOOM_MAX_SEGMENTS, BOOM_MIN_SEGMENTS

# the ranges of systems.boom.options, the same as ``run --plant`` (one place)
_length = argument_type(float, lambda v: LENGTH_RANGE_M[0] <= v <= LENGTH_RANGE_M[1],
                        f"must be a length in [{LENGTH_RANGE_M[0]:g}, {LENGTH_RANGE_M[1]:g}] m")
_tip_mass = argument_type(float, lambda v: TIP_MASS_RANGE_KG[0] <= v <= TIP_MASS_RANGE_KG[1],
                          f"must be a mass in [{TIP_MASS_RANGE_KG[0]:g}, {TIP_MASS_RANGE_KG[1]:g}] kg")

_elements = argument_type(int, lambda v: 1 <= v <= 400, "must be in [1, 400]")
_segments = argument_type(int, lambda v: BOOM_MIN_SEGMENTS <= v <= BOOM_MAX_SEGMENTS,
                          f"must be in [{BOOM_MIN_SEGMENTS}, {BOOM_MAX_SEGMENTS}]")


def modes_arguments(p: argparse.ArgumentParser) -> None:
    """``boom-modes``: FEM vs MuJoCo on the textbook clamped-free beam."""
    p.add_argument("--length", type=_length, default=None, help="flexible length (m); default: the boom's span")
    p.add_argument("--tip-mass", type=_tip_mass, default=None, help="point tip mass (kg); default 60")
    p.add_argument("--segments", type=_segments, default=None, help="MuJoCo hinges N")
    p.add_argument("--elements", type=_elements, default=None, help="FE elements")
    p.add_argument("--timestep", type=positive_float, default=None,
                   help="physics step (s); only the integration step changes (model tuned for 0.0005 s)")
    p.add_argument("--retune", action="store_true", help="re-derive the modal armature for --timestep (up to 0.002 s)")
    p.add_argument("--json", action="store_true", help="print JSON")


def modes(args: argparse.Namespace) -> int:
    from systems.boom.studies.modes import command

    return command(args)


def describe_arguments(p: argparse.ArgumentParser) -> None:
    """``describe``: the default model as built."""
    p.add_argument("--json", action="store_true", help="print JSON")


def describe(args: argparse.Namespace) -> int:
    from scenarios.output import dumps_json
    from systems.boom.studies.describe import describe, format_table

    desc = describe()
    print(dumps_json(desc) if args.json else format_table(desc))
    return 0
