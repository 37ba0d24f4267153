"""MuJoCo's ``mj_step1`` / ``mj_step2`` callable from numba kernels (a plant's compiled sub-steps).

A plant that runs its physics sub-steps inside one numba kernel (e.g.
:meth:`systems.boom.plant.BoomPlant.advance`: hydraulics, then
``mj_step2``, ``mj_step1``, ``n`` times) calls the C functions of the
MuJoCo library the Python bindings loaded, by name: :func:`load` makes the
library's symbols visible to numba's JIT linker and returns the two
functions as numba external functions taking the ``mjModel*`` and
``mjData*`` addresses (``model._address``, ``data._address``) as
integers.  The kernel's machine code refers to the symbols by name, so
numba's on-disk cache (``cache=True``) stays valid across processes.

:func:`load` returns None where the library cannot be found next to the
bindings (the plant then steps from Python).  What the kernel gives up:
MuJoCo's *errors* (``mju_error``, e.g. an exhausted arena; never in a
healthy run) are reported by the bindings as a Python exception only
around a Python call; inside a kernel they would end the process.
Warnings (``data.warning``) are counted as usual.
"""

from __future__ import annotations

import functools
import glob
import os
import sys

__all__ = ["library_path", "load"]


def library_path() -> str | None:
    """The MuJoCo shared library the bindings ship with, or None."""
    import mujoco

    here = os.path.dirname(mujoco.__file__)
    names = {"linux": "libmujoco.so*", "darwin": "libmujoco*.dylib", "win32": "mujoco*.dll"}
    pattern = names.get(sys.platform, "libmujoco.so*")
    found = sorted(glob.glob(os.path.join(here, pattern)))
    return found[0] if found else None


@functools.cache
def load():
    """``(mj_step1, mj_step2)`` as numba external functions ``void(intp, intp)``, or None."""
    path = library_path()
    if path is None:
        return None
    try:
        import llvmlite.binding as llvm
        from numba.core import types
    except ImportError:
        return None
    try:
        llvm.load_library_permanently(path)
    except (OSError, RuntimeError):  # llvmlite reports a failed dlopen as RuntimeError
        return None
    sig = types.void(types.intp, types.intp)
    return types.ExternalFunction("mj_step1", sig), types.ExternalFunction("mj_step2", sig)
