"""One source for both paths: the controller's per-sample functions, compiled with numba on demand.

Every per-sample equation of a VDC (e.g. the boom's) is a plain Python function over
floats, tuples and float64 arrays, in the module where its physics belongs
(:mod:`vdc.filters`, :mod:`vdc.trajectory`, :mod:`~systems.boom.controllers.vdc.kinematics`,
:mod:`~systems.boom.controllers.vdc.flexible_link`, ...).  Called as it is, it
is the interpreted path (what numba calls ``py_func``); :func:`compiled`
returns the same function compiled by ``numba.njit(cache=True)``.  Nothing
imports numba until :func:`compiled` is called.

How a function is compiled: a copy of it is made whose globals name, in
place of every plain function it calls (``LOAD_GLOBAL`` of a
:class:`types.FunctionType`), that function's compiled copy (recursively),
and the copy is handed to numba.  So a kernel calls its callees by their
global name (``from vdc.filters import derivative_update``), never as a
module attribute, and uses only what numba compiles (math, tuples,
namedtuples, numpy arrays; no dicts, no f-strings).

Small helpers and the large subsystem steps are inlined into their callers
(:data:`INLINE_UP_TO`, :data:`INLINE_ABOVE`), and so is every function a
module marked ``__jit_inline_callees__ = True`` calls (the steps of a graph
kernel written by :mod:`vdc.kernel`, each called at one site, whose
namedtuple arguments would otherwise be copied at every call); the floats
do not depend on it.  A function is compiled once, with the choice of its
first caller.

numba's on-disk cache is keyed by the source of the file that defines a
function, not by the files of the functions it calls (whose code it
contains): the cache index of every compiled function is stamped here with
the hashes of all the source files of its call tree (and of this module),
so an edit to any of them (a comment included) recompiles the functions
that contain it, and nothing else.  There is no digest to keep by hand.
"""

from __future__ import annotations

import dis
import functools
import hashlib
import inspect
import os
import types
from pathlib import Path

__all__ = ["available", "call_tree", "compiled", "compiled_sources", "unavailable_reason"]

_COMPILED: dict = {}
#: Functions with at most this much bytecode (helpers called at many sites, cheap to copy) or more than
#: :data:`INLINE_ABOVE` (the subsystem steps, each called at one site) are inlined into their callers by
#: numba (``inline="always"``); those in between stay calls.  Measured on the boom's step (compiled sample
#: without the call from Python, µs; numba's compile CPU time, s): no inlining 1.80 / 30, this rule
#: 1.55 / 35, everything inlined 1.32 / 104.
INLINE_UP_TO = 350
INLINE_ABOVE = 1300


@functools.cache
def available() -> bool:
    """Whether numba can be imported and is not disabled (``NUMBA_DISABLE_JIT``: e.g. the CLI's first run on
    a machine, :mod:`scenarios.warmup`)."""
    return unavailable_reason() is None


#: Set by the CLI's first run on a machine (:mod:`scenarios.warmup`): this library's kernels (the large
#: ones: a VDC's whole sample) run as Python while a background process compiles them.
PYTHON_ENV = "FLEXBOOM_PYTHON_KERNELS"


def unavailable_reason() -> str | None:
    """Why the kernels run as Python (numba missing or disabled, or a first run), or None."""
    if os.environ.get(PYTHON_ENV):
        return "first run on this machine: compiled in the background (scenarios.warmup)"
    try:
        import numba
    except ImportError:
        return "numba is not installed"
    return "NUMBA_DISABLE_JIT is set" if numba.config.DISABLE_JIT else None


def _callees(fn: types.FunctionType) -> dict[str, types.FunctionType]:
    """The plain functions ``fn`` loads as globals, by name."""
    return dict(_callee_items(fn))


# Cached: every compiled function's cache stamp walks its whole call tree, so without it a kernel of
# ~100 functions disassembles each of them once per caller (0.25 s of every run's start on two cores).
@functools.cache
def _callee_items(fn: types.FunctionType) -> tuple[tuple[str, types.FunctionType], ...]:
    out = {}
    for ins in dis.get_instructions(fn):
        if ins.opname == "LOAD_GLOBAL":
            value = fn.__globals__.get(ins.argval)
            if isinstance(value, types.FunctionType):
                out[ins.argval] = value
    return tuple(out.items())


@functools.cache
def call_tree(fn: types.FunctionType) -> tuple[types.FunctionType, ...]:
    """``fn`` and every plain function it calls, directly or not (each once, depth first)."""
    seen: dict[int, types.FunctionType] = {}

    def visit(f):
        if id(f) in seen:
            return
        seen[id(f)] = f
        for _, g in _callee_items(f):
            visit(g)

    visit(fn)
    return tuple(seen.values())


@functools.cache
def _file_hash(path: str) -> bytes:
    return hashlib.sha256(Path(path).read_bytes()).digest()


def _tree_stamp(fn: types.FunctionType) -> tuple[str, ...]:
    """The hashes of the source files of ``fn``'s call tree and of this module (how it compiles them)."""
    files = sorted({inspect.getfile(f) for f in call_tree(fn)} | {__file__})
    return tuple(_file_hash(p).hex() for p in files)


def _positional(fn: types.FunctionType):
    """``(code, defaults)`` of ``fn`` with its keyword-only parameters made positional (numba binds
    keyword-only parameters wrongly); the locals keep their slots, so the bytecode is unchanged."""
    code, defaults = fn.__code__, fn.__defaults__
    n_kw = code.co_kwonlyargcount
    if not n_kw:
        return code, defaults
    names = code.co_varnames[code.co_argcount:code.co_argcount + n_kw]
    kwd = fn.__kwdefaults__ or {}
    if not all(name in kwd for name in names):
        raise TypeError(f"{fn.__qualname__}: keyword-only parameters without defaults cannot be compiled")
    return (code.replace(co_argcount=code.co_argcount + n_kw, co_kwonlyargcount=0),
            (defaults or ()) + tuple(kwd[name] for name in names))


def compiled_sources() -> tuple[str, ...]:
    """The source files of every function compiled by :func:`compiled` in this process, and of this module
    (what their cache stamps cover; sorted)."""
    return tuple(sorted({inspect.getfile(f) for fn in _COMPILED for f in call_tree(fn)} | {__file__}))


def compiled(fn: types.FunctionType, *, inline: bool | None = None):
    """``numba.njit(cache=True)`` of ``fn``, calling the compiled copies of its callees (module docstring).

    ``inline``: True inlines ``fn`` into its callers whatever its size (None: the size rule).  Raises
    ImportError where numba is not installed.
    """
    done = _COMPILED.get(fn)
    if done is not None:
        return done
    import numba

    glb = dict(fn.__globals__)
    code, defaults = _positional(fn)
    clone = types.FunctionType(code, glb, fn.__name__, defaults, fn.__closure__)
    clone.__qualname__ = fn.__qualname__
    clone.__module__ = fn.__module__
    clone.__doc__ = fn.__doc__
    size = len(fn.__code__.co_code)
    if inline is None:
        inline = size <= INLINE_UP_TO or size > INLINE_ABOVE
    disp = numba.njit(cache=True, inline="always" if inline else "never")(clone)
    try:  # the cache is fresh only while every file of the call tree is unchanged
        cache_file = disp._cache._cache_file
        cache_file._source_stamp = (cache_file._source_stamp, _tree_stamp(fn))
    except AttributeError:  # another numba: compile afresh in every process rather than load a stale kernel
        disp._cache = numba.core.caching.NullCache()
    _COMPILED[fn] = disp
    inline_callees = True if fn.__globals__.get("__jit_inline_callees__") is True else None
    for name, callee in _callees(fn).items():
        glb[name] = compiled(callee, inline=inline_callees)
    return disp
