"""The VDC algebra that is not boom-specific imports nothing boom-specific.

Frames, filters, trajectories and the estimator building blocks are meant to
be reused by other systems; only ``fem.constants`` (gravity) is allowed from
outside, and the rigid-body parameters only for typing.
Checked on the source (``import vdc.x`` would run ``vdc/__init__``, which
loads the boom controller anyway).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

VDC = Path(__file__).resolve().parents[2] / "vdc"
GENERIC = ("spatial", "planar", "filters", "trajectory", "estimation")
ALLOWED = {"math", "dataclasses", "typing", "numpy", "numpy.typing", "scipy.linalg", "scipy.signal",
           "fem.constants"} | {f"vdc.{m}" for m in GENERIC}


def _runtime_imports(tree: ast.Module) -> set[str]:
    """Modules imported at module level, outside ``if TYPE_CHECKING:``."""
    out: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module != "__future__":
            if node.module == "vdc":
                out.update(f"vdc.{a.name}" for a in node.names)
            else:
                out.add(node.module or "")
    return out


@pytest.mark.parametrize("name", GENERIC)
def test_generic_vdc_modules_do_not_import_the_boom(name):
    tree = ast.parse((VDC / f"{name}.py").read_text(encoding="utf-8"))
    assert _runtime_imports(tree) <= ALLOWED, _runtime_imports(tree) - ALLOWED
