"""A bounded least-squares solve remembered on disk, so that a run's start-up skips it.

Building a plant tunes its hinges (:func:`mjcf.flexible_link.tune_link_hinges`):
a bounded :func:`scipy.optimize.least_squares` of a few coefficients whose
solve takes milliseconds but whose import takes 0.2-0.3 s, a quarter of a
cached run's start-up.  :func:`least_squares_cached` returns the solution
vector that an earlier process found for the same problem, bit for bit, and
solves (and stores) it otherwise.

"The same problem" is a SHA-256 over everything the solution's bits depend
on: the caller's ``key`` arrays and numbers (the residual's inputs), the
solver's options, the source of the module that defines the residual (its
code), the numpy and scipy versions, and the bits of two probes of the
numeric environment: the residual at the start point and a small SVD (the
eigensolver and the trust-region's linear algebra; another BLAS/LAPACK kernel
gives other bits and so another entry, never a stale one).

Where the entries live: ``$FLEXBOOM_CACHE_DIR/solve_cache`` if set, else
``__pycache__/solve_cache`` beside this module (where numba keeps its cache
of the project's kernels), else ``~/.cache/flexboom/solve_cache``.  An entry
is written whole (a temporary file renamed into place) or not at all; a
directory that cannot be written only costs the solve.  Delete the folder to
clear it.
"""

from __future__ import annotations

import hashlib
import inspect
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

__all__ = ["cache_dir", "least_squares_cached", "project_cache_dir"]

_ENV = "FLEXBOOM_CACHE_DIR"


def project_cache_dir(name: str, beside: str | os.PathLike) -> Path | None:
    """The project's cache folder ``name``: the first that can be written of ``$FLEXBOOM_CACHE_DIR/name``
    (where set), ``__pycache__/name`` in the folder of ``beside`` (a module's file, as numba keeps its
    cache) and ``~/.cache/flexboom/name``; None where none can."""
    candidates = [Path(os.environ[_ENV]) / name] if os.environ.get(_ENV) else []
    candidates += [Path(beside).resolve().parent / "__pycache__" / name, Path.home() / ".cache" / "flexboom" / name]
    for path in candidates:
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(path, os.W_OK):
            return path
    return None


def cache_dir() -> Path | None:
    """Where the solves are kept (:func:`project_cache_dir` ``solve_cache``)."""
    return project_cache_dir("solve_cache", __file__)


def _probe_svd() -> np.ndarray:
    """Singular values and vectors of a fixed 7×5 matrix built without BLAS (the environment's bits)."""
    i = np.arange(35, dtype=np.float64).reshape(7, 5)
    a = np.sin(1.3 * i + 0.7) + 0.1 * np.cos(0.37 * i * i)
    u, s, vt = np.linalg.svd(a, full_matrices=False)
    return np.concatenate([np.abs(u).ravel(), s, np.abs(vt).ravel()])


def _digest(residual: Callable, x0: np.ndarray, key: Sequence, options: dict) -> str:
    import scipy

    h = hashlib.sha256()

    def add(value) -> None:
        if isinstance(value, np.ndarray) or isinstance(value, (list, tuple)) and value and all(
                isinstance(v, (int, float, np.floating)) for v in value):
            arr = np.ascontiguousarray(value, dtype=np.float64)
            h.update(repr(arr.shape).encode())
            h.update(arr.tobytes())
        else:
            h.update(repr(value).encode())
        h.update(b"\0")

    add(np.__version__)
    add(scipy.__version__)
    try:
        add(hashlib.sha256(Path(inspect.getfile(residual)).read_bytes()).hexdigest())
    except (OSError, TypeError):
        add(residual.__code__.co_code.hex())
    add(sorted(options.items()))
    add(x0)
    for value in key:
        add(value)
    add(np.asarray(residual(x0), dtype=np.float64))
    add(_probe_svd())
    return h.hexdigest()


def least_squares_cached(residual: Callable[[np.ndarray], np.ndarray], x0: np.ndarray, *,
                         key: Sequence, **options) -> np.ndarray:
    """``scipy.optimize.least_squares(residual, x0, **options).x``, from the disk cache when an earlier
    process solved the same problem (module docstring).

    Parameters
    ----------
    residual : callable
        ``r(x)``, as for :func:`scipy.optimize.least_squares`; a module-level closure's inputs must be
        in ``key`` (its code is keyed by its module's source).
    x0 : ndarray, shape (n,)
        Start point.
    key : sequence
        Every input of ``residual`` that its code does not fix: arrays, numbers, strings.
    **options
        Keyword options of :func:`scipy.optimize.least_squares` (e.g. ``bounds``, ``xtol``).

    Returns
    -------
    ndarray, shape (n,)
        The solution (a fresh array).
    """
    x0 = np.asarray(x0, dtype=np.float64)
    where = cache_dir()
    path = None
    if where is not None:
        path = where / f"{_digest(residual, x0, key, options)}.npy"
        try:
            x = np.load(path, allow_pickle=False)
            if x.shape == x0.shape and x.dtype == np.float64:
                return x
        except (OSError, ValueError):
            pass
    import scipy.optimize

    x = np.array(scipy.optimize.least_squares(residual, x0, **options).x, dtype=np.float64)
    if path is not None:
        tmp = None
        try:
            fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
            with os.fdopen(fd, "wb") as fh:
                np.save(fh, x, allow_pickle=False)
            os.replace(tmp, path)
        except OSError:
            if tmp is not None:
                Path(tmp).unlink(missing_ok=True)
    return x
