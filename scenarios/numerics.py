"""The numeric environment: a fingerprint of the floating-point bits the project's results rest on.

``python -m scenarios.numerics`` prints it: ``FINGERPRINT  DESCRIPTION``.

The same code gives other bits with another BLAS/LAPACK kernel (OpenBLAS
picks one per CPU at load time, ``OPENBLAS_CORETYPE`` overrides it), another
blocking (``OPENBLAS_L2_SIZE``) or other numpy/scipy builds: a matrix
product sums in another order, an eigensolver or an optimizer then takes
another path.  The physics is the same to a few ulps or to the conditioning
of the problem, but the exact references (golden CSV bytes, result hashes,
generated tables, a committed MJCF) are those of the environment that made
them.

:func:`fingerprint` is 16 hex digits of the SHA-256 of the bits of a few
fixed computations of the kinds the project relies on: matrix products
(dgemm, dgemv both ways, ddot) through numpy, the symmetric and the
generalized symmetric eigenproblem (numpy's and scipy's LAPACK, as the FE
modal analysis does), a linear solve, a non-symmetric eigenproblem and a
bounded :func:`scipy.optimize.least_squares` run (as the FE-tuned hinges and
the cart-arm fit do).  The inputs are built without BLAS (a fixed seed,
element-wise arithmetic) and are small enough that OpenBLAS runs them on one
thread, so the fingerprint is a function of the kernels alone, stable from
run to run.  Versions are not hashed (:func:`description` names them): an
upgrade that keeps these bits keeps the fingerprint.

An exact reference records the fingerprint it was made in
(:func:`stamp`); a check compares exactly only where the current
fingerprint has a reference, and otherwise says so in one line
(:func:`no_reference`).  See ``docs/numerics.md``.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import platform
import re
import sys
from collections.abc import Iterable

import numpy as np

#: Fixed inputs: size (below OpenBLAS's threading threshold) and seed.
_N = 36
_SEED = 20260517


def _inputs() -> tuple[np.ndarray, ...]:
    """BLAS-free fixed inputs: a dense matrix, a vector, and an FE-like symmetric pencil (K, M)."""
    rng = np.random.default_rng(_SEED)
    a = rng.standard_normal((_N, _N))
    b = rng.standard_normal((_N, 23))
    x = rng.standard_normal(_N)
    # A chain of springs and masses (tridiagonal, definite) with a symmetric perturbation.
    i = np.arange(_N)
    k = np.zeros((_N, _N))
    k[i, i] = 2.0e5 * (1.0 + i / _N)
    k[i[:-1], i[1:]] = k[i[1:], i[:-1]] = -0.9e5
    sym = 0.5 * (a + a.T)
    k = k + 1.0e3 * sym
    m = np.diag(1.0 + 0.5 * np.cos(i)) + 1.0e-2 * sym * np.abs(sym) / 9.0
    return a, b, x, k, m


def _computations() -> list[np.ndarray]:
    import scipy.linalg
    import scipy.optimize

    a, b, x, k, m = _inputs()
    out = [a @ b, a @ x, x @ a, np.asarray(np.dot(x, x)), a @ a.T]
    lam, phi = np.linalg.eigh(k)
    out += [lam, phi]
    lam, phi = scipy.linalg.eigh(k, m)
    out += [lam, phi]
    out.append(np.linalg.solve(k, x))
    out.append(np.sort_complex(np.linalg.eigvals(a)).view(np.float64))
    target = np.sort(lam)[:4]

    def residual(c: np.ndarray) -> np.ndarray:
        s = np.repeat(c, _N // c.size)
        kk = k * np.exp(0.1 * np.tanh(s[:, None] + s[None, :]))
        return np.log(scipy.linalg.eigh(kk, m, eigvals_only=True, subset_by_index=[0, 3]) / (1.05 * target))

    sol = scipy.optimize.least_squares(residual, np.zeros(6), bounds=(-3.0, 3.0), xtol=1e-15,
                                       ftol=1e-15, gtol=1e-15, max_nfev=40)
    out += [sol.x, sol.fun]
    return out


@functools.cache
def fingerprint() -> str:
    """16 hex digits: the numeric environment of this process (computed once)."""
    h = hashlib.sha256()
    for arr in _computations():
        h.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def _openblas_cores() -> dict[str, str]:
    """Loaded OpenBLAS library → its kernel (core) name, e.g. ``Haswell``; empty where not found."""
    try:
        import threadpoolctl

        return {info["filepath"]: f"{info.get('internal_api', '')} {info.get('version', '')} "
                                  f"{info.get('architecture', '')}".strip()
                for info in threadpoolctl.threadpool_info() if info.get("user_api") == "blas"}
    except ImportError:
        pass
    found: dict[str, str] = {}
    try:  # Linux without threadpoolctl: the libraries mapped into this process
        with open("/proc/self/maps", encoding="utf-8", errors="replace") as fh:
            libs = sorted({line.split()[-1] for line in fh if "openblas" in line.lower() and "/" in line})
    except OSError:
        return found
    for path in libs:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for prefix in ("scipy_", ""):
            for suffix in ("64_", ""):
                config = getattr(lib, f"{prefix}openblas_get_config{suffix}", None)
                if config is not None:
                    config.restype = ctypes.c_char_p
                    text = config().decode(errors="replace")
                    m = re.match(r"OpenBLAS (\S+)", text)
                    core = text.split()[-2] if "MAX_THREADS" in text else text.split()[-1]
                    found[path] = f"OpenBLAS {m.group(1) if m else '?'} {core}"
                    break
            if path in found:
                break
    return found


@functools.cache
def description() -> str:
    """One line for people: the versions and the BLAS kernels (not part of the fingerprint)."""
    import scipy
    import scipy.linalg  # noqa: F401  (loads scipy's BLAS)

    cores = _openblas_cores()

    def blas(package: str) -> str:
        names = [v for p, v in cores.items() if f"{package}.libs" in p or f"/{package}/" in p]
        return f" ({', '.join(names)})" if names else ""

    return (f"numpy {np.__version__}{blas('numpy')}, scipy {scipy.__version__}{blas('scipy')}, "
            f"{platform.machine()}, Python {sys.version.split()[0]}")


#: The libraries a run's numbers depend on, as their distributions are named (``pip show NAME``).
LIBRARIES = ("mujoco", "numpy", "scipy", "numba", "rerun-sdk")


@functools.cache
def library_versions() -> dict[str, str]:
    """The installed version of each of :data:`LIBRARIES` (``"missing"`` where not installed).

    Read from the installed distributions' metadata (nothing is imported);
    ``metrics.json`` records them (``versions``) and a replay that differs
    from its run names the ones that changed (:mod:`scenarios.replay`).
    """
    from importlib import metadata

    out = {}
    for name in LIBRARIES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "missing"
    return out


def version_differences(recorded: object) -> list[str]:
    """``"NAME RECORDED here INSTALLED"`` for each library whose recorded version differs from this one's.

    ``recorded``: a run's ``metrics["versions"]`` (a mapping; anything else gives no difference).
    """
    if not isinstance(recorded, dict):
        return []
    now = library_versions()
    return [f"{name} {recorded[name]} (this environment: {now.get(name, 'missing')})"
            for name in recorded if isinstance(recorded[name], str) and recorded[name] != now.get(name, "missing")]


def stamp() -> dict[str, str]:
    """What an exact reference records about the environment it was made in."""
    return {"fingerprint": fingerprint(), "environment": description()}


_MADE_IN = re.compile(r"numerics=(?P<fp>[0-9a-f]{16})")


def made_in(text: str) -> str | None:
    """The fingerprint a stamped text records (its first ``numerics=FINGERPRINT``), or ``None``."""
    m = _MADE_IN.search(text)
    return m.group("fp") if m else None


def stamp_line(what: str) -> str:
    """``numerics=FINGERPRINT (DESCRIPTION): WHAT``, for a comment in a generated file (no ``--`` in it)."""
    return f"numerics={fingerprint()} ({description()}): {what}".replace("--", "- -")


def no_reference(what: str, recorded: Iterable[str], command: str) -> str:
    """One line: there is no ``what`` for this environment, those there are, and how to record one."""
    have = ", ".join(sorted(set(recorded))) or "none"
    return (f"no {what} for numeric environment {fingerprint()} ({description()}); recorded for: {have}; "
            f"record with: {command} (docs/numerics.md)")


def main() -> int:
    print(f"{fingerprint()}  {description()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
