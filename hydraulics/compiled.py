"""One source, two ways to run it: the per-sample functions interpreted, or compiled with numba.

The equations of :mod:`hydraulics.chamber`, :mod:`~hydraulics.valve`,
:mod:`~hydraulics.friction` and :mod:`~hydraulics.actuator` are written
once, as plain functions of floats and float arrays (no Python objects),
and marked with :func:`jitable`.  Python calls them as they are (the
interpreted path, and the only one without numba); :func:`jit` compiles
one of them with ``numba.njit(cache=True)`` after registering every
:func:`jitable` function it calls, directly or indirectly
(``numba.extending.register_jitable``), so the compiled function runs the
very same source.  Its ``.py_func`` is the interpreted function itself.

Contract of a :func:`jitable` function:

* floats, ints, bools, tuples of them and float64 arrays in and out; the
  interpreted path may pass lists or tuples where the compiled one passes
  arrays (indexing reads the same numbers);
* other jitable functions called by their bare module-level name (a
  ``from ... import``), so that :func:`jit` finds them;
* no argument checks that raise (the public Python wrappers check);
* no fast-math: compiled and interpreted results are the same floats, bit
  for bit (the tests compare them over thousands of samples).

numba's on-disk cache (``cache=True``: ``__pycache__`` next to the source, or
``NUMBA_CACHE_DIR``) checks only the source file of the compiled function
itself; :func:`jit` extends the cache's freshness stamp with the contents of
every source file the function compiles in (found by the same walk) and
with the values of the module-level constants they read (numba freezes
them into the machine code, wherever they are defined), so an edit to any
of them recompiles on the next use instead of loading stale machine code.
Nothing is hand-maintained.

Importing this module does not import numba (:func:`jit` does, on first
use); ``NUMBA_DISABLE_JIT=1`` counts as "numba missing" (:func:`available`
is False and every caller runs the interpreted functions).
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import types
from collections.abc import Callable, Iterable

__all__ = ["available", "frozen_constants", "jit", "jitable", "kernel_sources"]

_MARK = "__hydraulics_jitable__"


def jitable(fn: Callable) -> Callable:
    """Mark ``fn`` as a per-sample function that :func:`jit` may compile (returns ``fn`` itself)."""
    setattr(fn, _MARK, True)
    return fn


@functools.cache
def available() -> bool:
    """Whether numba can be imported and is not disabled (``NUMBA_DISABLE_JIT``)."""
    try:
        import numba
    except ImportError:
        return False
    return not numba.config.DISABLE_JIT


def _names(code: types.CodeType) -> Iterable[str]:
    yield from code.co_names
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield from _names(const)


def _reachable(fn: Callable) -> list[Callable]:
    """``fn`` and every :func:`jitable` function it calls by a global name, transitively (in walk order)."""
    seen: dict[int, Callable] = {id(fn): fn}
    todo = [fn]
    while todo:
        f = todo.pop()
        for name in _names(f.__code__):
            g = f.__globals__.get(name)
            if isinstance(g, types.FunctionType) and getattr(g, _MARK, False) and id(g) not in seen:
                seen[id(g)] = g
                todo.append(g)
    return list(seen.values())


def kernel_sources(fn: Callable, extra_sources: Iterable[str] = ()) -> tuple[str, ...]:
    """The source files compiled into :func:`jit` of ``fn`` (sorted).

    Its own, its :func:`jitable` callees' (transitively) and ``extra_sources``.
    """
    files = {inspect.getsourcefile(f) for f in _reachable(fn)} | set(extra_sources)
    return tuple(sorted(files))


_CONSTANT_TYPES = (bool, int, float, complex, str, bytes, tuple, type(None))


def frozen_constants(fn: Callable) -> tuple[str, ...]:
    """``module.function:name=repr(value)`` of every module-level constant ``fn`` and its jitable callees read."""
    out = set()
    for f in _reachable(fn):
        for name in _names(f.__code__):
            if name in f.__globals__ and isinstance(f.__globals__[name], _CONSTANT_TYPES):
                out.add(f"{f.__module__}.{f.__qualname__}:{name}={f.__globals__[name]!r}")
    return tuple(sorted(out))


def _stamp_digest(fn: Callable, extra_sources: Iterable[str]) -> str:
    h = hashlib.sha256()
    for name in kernel_sources(fn, extra_sources):
        with open(name, "rb") as f:
            data = f.read()
        h.update(name.encode() + b"\0" + len(data).to_bytes(8, "little") + data)
    for line in frozen_constants(fn):
        h.update(line.encode() + b"\0")
    return h.hexdigest()


@functools.cache
def _register(fn: Callable) -> None:
    from numba.extending import register_jitable

    register_jitable(fn)


@functools.cache
def jit(fn: Callable, extra_sources: tuple[str, ...] = ()):
    """``numba.njit(cache=True)`` of the :func:`jitable` function ``fn`` (one dispatcher per function).

    Parameters
    ----------
    fn : callable
        A :func:`jitable` function.
    extra_sources : tuple of str
        Further files whose contents the machine code depends on (e.g. the
        module declaring external C functions the kernel calls); their
        contents join the cache stamp.

    Returns
    -------
    numba dispatcher
        Its ``py_func`` is ``fn``.

    Raises
    ------
    ImportError
        Where numba is missing or disabled (see :func:`available`).
    """
    if not available():
        raise ImportError("numba is not installed (or NUMBA_DISABLE_JIT is set)")
    import numba

    for f in _reachable(fn):
        if f is not fn:
            _register(f)
    disp = numba.njit(cache=True)(fn)
    cache_file = getattr(getattr(disp, "_cache", None), "_cache_file", None)
    if cache_file is None or not hasattr(cache_file, "_source_stamp"):
        # This numba keeps its cache stamp elsewhere: compile in every process rather than risk stale code.
        return numba.njit(cache=False)(fn)
    cache_file._source_stamp = (cache_file._source_stamp, _stamp_digest(fn, extra_sources))
    return disp
