"""One source for both paths: the controller's per-sample functions, compiled with numba on demand.

Every per-sample equation of the boom VDC is a plain Python function over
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

numba's on-disk cache is keyed by the source of the file that defines a
function, not by the files of the functions it calls (whose code it
contains): the cache index of every compiled function is stamped here with
the hashes of all the source files of its call tree, so an edit to any of
them (a comment included) recompiles the functions that contain it, and
nothing else.  There is no digest to keep by hand.
"""

from __future__ import annotations

import dis
import functools
import hashlib
import inspect
import types
from pathlib import Path

__all__ = ["available", "call_tree", "compiled"]

_COMPILED: dict = {}


@functools.cache
def available() -> bool:
    """Whether numba can be imported."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _callees(fn: types.FunctionType) -> dict[str, types.FunctionType]:
    """The plain functions ``fn`` loads as globals, by name."""
    out = {}
    for ins in dis.get_instructions(fn):
        if ins.opname == "LOAD_GLOBAL":
            value = fn.__globals__.get(ins.argval)
            if isinstance(value, types.FunctionType):
                out[ins.argval] = value
    return out


def call_tree(fn: types.FunctionType) -> tuple[types.FunctionType, ...]:
    """``fn`` and every plain function it calls, directly or not (each once, depth first)."""
    seen: dict[int, types.FunctionType] = {}

    def visit(f):
        if id(f) in seen:
            return
        seen[id(f)] = f
        for g in _callees(f).values():
            visit(g)

    visit(fn)
    return tuple(seen.values())


@functools.cache
def _file_hash(path: str) -> bytes:
    return hashlib.sha256(Path(path).read_bytes()).digest()


def _tree_stamp(fn: types.FunctionType) -> tuple[str, ...]:
    files = sorted({inspect.getfile(f) for f in call_tree(fn)})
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


def compiled(fn: types.FunctionType):
    """``numba.njit(cache=True)`` of ``fn``, calling the compiled copies of its callees (module docstring).

    Raises ImportError where numba is not installed.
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
    disp = numba.njit(cache=True)(clone)
    try:  # the cache is fresh only while every file of the call tree is unchanged
        cache_file = disp._cache._cache_file
        cache_file._source_stamp = (cache_file._source_stamp, _tree_stamp(fn))
    except AttributeError:  # another numba: compile afresh in every process rather than load a stale kernel
        disp._cache = numba.core.caching.NullCache()
    _COMPILED[fn] = disp
    for name, callee in _callees(fn).items():
        glb[name] = compiled(callee)
    return disp
