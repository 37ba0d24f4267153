"""A graph's whole per-sample pass as one plain function, generated from the graph, compiled by numba on demand.

:class:`vdc.assembly.GraphVDC` runs a VDC sample in Python over dicts and
objects; this module runs the same sequence (steps 1-7 of
:mod:`vdc.assembly`) as one function over float vectors, so that it compiles
(:mod:`vdc.jit`) into one kernel.  A system gives a :class:`KernelWiring`:
its :class:`vdc.graph.Graph` and, per step and per subsystem, a plain
function over ``(P, S, off, W, y, ...)`` (the system's parameter, state, offset,
work and input vectors; what numba compiles).  :func:`kernel_source` writes
the sample from the graph:

1. ``measure(P, S, off, W, y, i_0, …, i_{n−1})`` (the sample's inputs as
   floats) → True where the sample stops for an event handled outside
   (the sample is then finished by the tail, called alone);
2. ``require(P, S, off, W, y) → ctx``: the configuration, the measured and
   required velocities (the system's kinematics), handed to every later step;
3. the environment's forces, ``contact_r(…, ctx)``: one per environment cut,
   in :attr:`vdc.graph.Graph.environment_cuts` order;
4. the **backward pass**, tips to base in the graph's order: for every
   subsystem ``required[name](P, S, off, W, y, ctx, tips) → (F_base, extras)``
   with ``tips`` its tip cuts' forces (:meth:`vdc.graph.Graph.tip_cuts`
   order) — the same recursion as :meth:`vdc.graph.Graph.backward`, its
   loop unrolled;
5. ``actuate(…, ctx, xr) → (u, act)`` at the leaves, with ``xr`` every
   subsystem's extras in the graph's order;
6. ``adapt(…, ctx, xr, act) → aux`` (the parameters as adapted);
7. where ``vpf_on(…, ctx)``: the backward pass again on the actual net
   forces (``contact_a``, ``actual[name](…, ctx, extras_r, tips)``) and
   ``vpf(…, ctx, xr, xa, forces_r, forces_a) → vp`` with the forces at every
   cut in :attr:`vdc.graph.Graph.cuts` order; else ``no_vpf(…, ctx, xr) → vp``
   (the same types);
8. ``record(P, S, off, W, rec, y, ctx, xr, act, aux, vp)``; the sample
   returns ``u``.

The generated source is a module of its own (``<name>_kernel.py`` next to
the wiring's steps, kept in the repository, written by
``python -m vdc.kernel MODULE``; :func:`build` refuses a stale one): it imports the hooks by their module
and name, so the interpreted path calls the very functions the compiled one
is made of, and :mod:`vdc.jit` stamps the kernel's cache with every file of
its call tree.

No MuJoCo import; nothing imports numba until a kernel is compiled.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
import types
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

from vdc.graph import Graph

__all__ = ["KernelWiring", "build", "kernel_functions", "kernel_source"]

_STEPS = ("measure", "require", "contact_r", "contact_a", "actuate", "adapt", "vpf_on", "vpf", "no_vpf", "record")


@dataclass(frozen=True)
class KernelWiring:
    """A system's VDC as a graph and the plain functions of its steps (module docstring).

    Parameters
    ----------
    name : str
        An identifier; the generated module is ``<module of measure>``'s package + ``<name>_kernel``.
    graph : vdc.graph.Graph
    n_inputs : int
        The number of floats ``measure`` takes after ``(P, S, off, W, y)``.
    measure, require, contact_r, contact_a, actuate, adapt, vpf_on, vpf, no_vpf, record : function
        The steps (module docstring), each a module-level plain function.
    required, actual : mapping
        Subsystem name → its backward step on the required and on the actual net forces.
    """

    name: str
    graph: Graph
    n_inputs: int
    measure: types.FunctionType
    require: types.FunctionType
    contact_r: types.FunctionType
    contact_a: types.FunctionType
    actuate: types.FunctionType
    adapt: types.FunctionType
    vpf_on: types.FunctionType
    vpf: types.FunctionType
    no_vpf: types.FunctionType
    record: types.FunctionType
    required: Mapping[str, types.FunctionType] = field(default_factory=dict)
    actual: Mapping[str, types.FunctionType] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.name.isidentifier():
            raise ValueError(f"name must be an identifier, got {self.name!r}")
        if not (isinstance(self.n_inputs, int) and self.n_inputs >= 0):
            raise ValueError(f"n_inputs must be an int >= 0, got {self.n_inputs!r}")
        nodes = set(self.graph.order)
        bad = [n for n in self.graph.order if not n.isidentifier()]
        if bad:
            raise ValueError(f"subsystem names must be identifiers (they name the kernel's variables), got {bad}")
        for label, table in (("required", self.required), ("actual", self.actual)):
            if set(table) != nodes:
                raise ValueError(f"{label} must name every subsystem of the graph {sorted(nodes)}, "
                                 f"got {sorted(table)}")
        for label, fn in self.hooks().items():
            if not isinstance(fn, types.FunctionType):
                raise ValueError(f"hook {label} must be a plain function, got {fn!r}")
            if getattr(sys.modules.get(fn.__module__), fn.__name__, None) is not fn:
                raise ValueError(f"hook {label} ({fn.__qualname__}) must be a module-level function of "
                                 f"{fn.__module__}")

    def hooks(self) -> dict[str, types.FunctionType]:
        """Every hook by its name in the generated source (``h_<step>``, ``h_req_<node>``, ``h_act_<node>``)."""
        out = {f"h_{s}": getattr(self, s) for s in _STEPS}
        for node in self.graph.order:
            out[f"h_req_{node}"] = self.required[node]
            out[f"h_act_{node}"] = self.actual[node]
        return out

    @property
    def module_name(self) -> str:
        """The generated module's dotted name."""
        return self.measure.__module__.rpartition(".")[0] + f".{self.name}_kernel"


def _backward(g: Graph, prefix: str, xprefix: str, hook: str, env: str, pass_r: bool, pad: str) -> list[str]:
    """The unrolled backward pass (:meth:`vdc.graph.Graph.backward`), tips to base; the force at cut k of
    :attr:`vdc.graph.Graph.cuts` is the variable ``<prefix>_<k>`` (cut names need not be identifiers)."""
    index = {c.name: k for k, c in enumerate(g.cuts)}

    def var(cut):
        return f"{prefix}_{index[cut.name]}"

    lines = [f"{pad}{var(c)} = {env}[{k}]  # {c.name}" for k, c in enumerate(g.environment_cuts)]
    for node in reversed(g.order):
        tips = "".join(var(c) + ", " for c in g.tip_cuts(node))
        base = var(g.base_cut(node))
        own = f"x_{node}, " if pass_r else ""
        lines.append(f"{pad}{base}, {xprefix}_{node} = {hook}_{node}(P, S, off, W, y, ctx, {own}({tips}))"
                     f"  # {g.base_cut(node).name}")
    return lines


def kernel_source(w: KernelWiring) -> str:
    """The generated module's text (module docstring): ``graph_tail(P, S, off, W, rec, y) → u`` and
    ``graph_step(P, S, off, W, rec, y, i_0, …) → u`` (NaN where ``measure`` stopped the sample)."""
    g = w.graph
    hooks = w.hooks()
    by_module: dict[str, list[str]] = {}
    for alias, fn in sorted(hooks.items()):
        by_module.setdefault(fn.__module__, []).append(f"{fn.__name__} as {alias}")
    imports = [f"from {mod} import (\n" + "".join(f"    {n},\n" for n in names) + ")"
               for mod, names in sorted(by_module.items())]
    xr = "".join(f"x_{n}, " for n in g.order)
    xa = "".join(f"a_{n}, " for n in g.order)
    fr = "".join(f"f_{k}, " for k in range(len(g.cuts)))
    fa = "".join(f"a_{k}, " for k in range(len(g.cuts)))
    inputs = ", ".join(f"i_{k}" for k in range(w.n_inputs))
    sep = ", " if inputs else ""
    body = [
        f'"""The per-sample pass of the {w.name!r} graph (subsystems {", ".join(g.order)}; cuts '
        f'{", ".join(c.name for c in g.cuts)}).',
        "",
        f"Generated by vdc.kernel.kernel_source from the steps of {w.measure.__module__}: do not edit;",
        "rewrite it with `python -m vdc.kernel <the wiring's module>`.",
        '"""',
        "",
        "import numpy as np",
        "",
        *imports,
        "",
        "__jit_inline_callees__ = True  # vdc.jit: every step is called at one site; inline it",
        "",
        "",
        "def graph_tail(P, S, off, W, rec, y):",
        '    """Steps 2-8 of vdc.kernel: the valve/actuator command u."""',
        "    ctx = h_require(P, S, off, W, y)",
        "    e_r = h_contact_r(P, S, off, W, y, ctx)",
        *_backward(g, "f", "x", "h_req", "e_r", False, "    "),
        f"    xr = ({xr})",
        "    u, act = h_actuate(P, S, off, W, y, ctx, xr)",
        "    aux = h_adapt(P, S, off, W, y, ctx, xr, act)",
        "    if h_vpf_on(P, S, off, W, y, ctx):",
        "        e_a = h_contact_a(P, S, off, W, y, ctx)",
        *_backward(g, "a", "a", "h_act", "e_a", True, "        "),
        f"        vp = h_vpf(P, S, off, W, y, ctx, xr, ({xa}), ({fr}), ({fa}))",
        "    else:",
        "        vp = h_no_vpf(P, S, off, W, y, ctx, xr)",
        "    h_record(P, S, off, W, rec, y, ctx, xr, act, aux, vp)",
        "    return u",
        "",
        "",
        f"def graph_step(P, S, off, W, rec, y{sep}{inputs}):",
        '    """Step 1, then the tail; NaN where the measure step stopped the sample for an outside event."""',
        f"    if h_measure(P, S, off, W, y{sep}{inputs}):",
        "        return np.nan",
        "    return graph_tail(P, S, off, W, rec, y)",
        "",
    ]
    return "\n".join(body)


def build(w: KernelWiring, directory: str | Path | None = None, *, write: bool = False) -> types.ModuleType:
    """The generated module of ``w`` (its ``graph_step``, ``graph_tail``), imported.

    It is ``<name>_kernel.py`` in ``directory`` (default: next to the module of ``w.measure``, the file kept
    in the repository).  Where it is missing or differs from :func:`kernel_source` it is written if
    ``write``, else ValueError names the command that writes it (``python -m vdc.kernel MODULE``); the
    text depends only on the graph and the steps' names, not on their bodies.
    """
    src = kernel_source(w)
    if directory is None:
        path = Path(sys.modules[w.measure.__module__].__file__).with_name(f"{w.name}_kernel.py")
        mod_name = w.module_name
    else:
        path = Path(directory) / f"{w.name}_kernel.py"
        mod_name = f"_vdc_kernel_{w.name}_{hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:12]}"
    if not path.is_file() or path.read_text() != src:
        if not write:
            raise ValueError(f"{path} is missing or stale for the wiring {w.name!r}: write it with "
                             f"`python -m vdc.kernel <the wiring's module>`")
        path.write_text(src)
        sys.modules.pop(mod_name, None)
    mod = sys.modules.get(mod_name)
    if mod is not None and getattr(mod, "__file__", None) == str(path):
        return mod
    spec = importlib.util.spec_from_file_location(mod_name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[mod_name] = mod
    spec.loader.exec_module(mod)
    return mod


def kernel_functions(w: KernelWiring, compiled: bool | str = False):
    """``(graph_step, graph_tail, compiled, reason)`` of ``w``'s kernel (:func:`build`): compiled by
    :func:`vdc.jit.compiled` where ``compiled`` is True (ValueError where numba is missing) or "auto" and
    numba is installed, else the plain functions; ``reason`` says why not compiled (None otherwise)."""
    if compiled not in (True, False, "auto"):
        raise ValueError(f"compiled must be True, False or 'auto', got {compiled!r}")
    from vdc import jit

    mod = build(w)
    if not compiled:
        return mod.graph_step, mod.graph_tail, False, None
    if not jit.available():
        why = jit.unavailable_reason() or "numba is not available"
        if compiled is True:
            raise ValueError(f"compiled=True, but the compiled step cannot run: {why}")
        return mod.graph_step, mod.graph_tail, False, why
    return jit.compiled(mod.graph_step), jit.compiled(mod.graph_tail), True, None


def main(argv: list[str] | None = None) -> int:
    """``python -m vdc.kernel MODULE [NAME]``: (re)write the kernel of the :class:`KernelWiring` ``NAME``
    (default ``WIRING``) of the module ``MODULE`` next to its steps."""
    import argparse

    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("module")
    p.add_argument("name", nargs="?", default="WIRING")
    a = p.parse_args(argv)
    lib = importlib.import_module("vdc.kernel")  # not __main__: the wiring's KernelWiring is that module's
    w = getattr(importlib.import_module(a.module), a.name)
    if not isinstance(w, lib.KernelWiring):
        raise SystemExit(f"{a.module}.{a.name} is not a KernelWiring: {type(w).__name__}")
    print(lib.build(w, write=True).__file__)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
