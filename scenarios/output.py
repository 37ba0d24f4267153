"""Writing a run's outputs: ``timeseries.csv``, ``metrics.json``, ``recording.rrd``.

The columns of the CSV come from the system's signal table
(:meth:`scenarios.signals.SignalTable.csv_columns`).

Run directories
---------------
A run directory always holds one whole run.  :class:`RunDirectory` writes a
run into a fresh directory ``.<name>.new-<id>`` beside the target (same
parent, so the same file system) and puts it in place only when every file
is complete and flushed to disk:

* no target yet: ``rename(new, target)``;
* a target: ``renameat2(new, target, RENAME_EXCHANGE)`` swaps the two names
  in one atomic step (Linux >= 3.15 on ext4, xfs, btrfs, tmpfs, ...), then
  the old run, now under the temporary name, is removed.  Where the exchange
  is not available the two-rename dance is used: ``rename(target,
  .<name>.old-<id>)``, ``rename(new, target)``, remove the old one.  Its
  window lies between the two renames: a crash there leaves no ``target``
  but the old run, complete, in ``.<name>.old-<id>`` (and the new one,
  complete, in ``.<name>.new-<id>``); the next run into the same target puts
  the old one back before it starts.

Whatever the moment of a crash, the target is therefore the old complete run
or the new complete run, never a mix; an existing target is only ever
replaced as a whole (a run without a recording leaves no old recording).
SIGINT/SIGTERM, if the handler consults :func:`interrupt_deferred` (the CLI's
does), wait until the swap is over.  Leftover ``.<name>.new-*`` directories
(a run killed with SIGKILL) are removed by the next run into the target, but
only those that are provably a run's: a real directory (not a link) holding
nothing but regular files of a run; anything else is left alone.

An existing target is replaced only if it is a run directory: it may hold
only the files of a run (:data:`RUN_FILES`) and the temporary files of
earlier versions; anything else is refused, so that ``--out ~`` cannot delete
a home directory.  The current directory (or one above it) and mount points
are refused too, and so are ``/``, the home directory and a target that is a
symbolic link (the run does not replace what a link names; the parent's links
are resolved).  The lock file is opened without following a link.

Concurrent runs into one target: the run holds an exclusive
``fcntl.flock`` on ``<target>.lock`` beside the target (the file contains
the holder's pid) from before the simulation until the swap is over, and
removes the file when done; a second run into the same target is refused
with :class:`OutputBusy` before it simulates.  The lock dies with its
process, so a killed run leaves at most a stale, harmless ``.lock`` file.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import json
import math
import os
import shutil
import stat
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np

from scenarios._interrupt import Interrupted, interrupt_deferred  # noqa: F401  (importable from here)
from scenarios._interrupt import uninterrupted as _uninterrupted

try:  # POSIX; elsewhere the lock is an O_EXCL file
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None  # type: ignore[assignment]

#: The files of a run directory (what :class:`RunDirectory` may replace).
RUN_FILES = ("timeseries.csv", "columns.json", "metrics.json", "recording.rrd")


class OutputError(RuntimeError):
    """The output directory cannot be used, or a file of the run cannot be written."""


class OutputBusy(OutputError):
    """Another run holds the output directory's lock."""


# ---- messages --------------------------------------------------------------


def os_error_text(exc: BaseException, path: str | os.PathLike[str] | None = None) -> str:
    """``path: strerror`` of an OSError, in one line (``No space left on device`` etc.)."""
    if isinstance(exc, OSError):
        why = exc.strerror or (os.strerror(exc.errno) if exc.errno else "") or str(exc)
        if path is None and exc.filename is not None:
            path = exc.filename
    else:
        why = str(exc)
    why = " ".join(why.split()) or type(exc).__name__
    return f"{os.fspath(path)}: {why}" if path is not None else why


def low_space_note(path: str | os.PathLike[str]) -> str:
    """``" (disk full: N kB free)"`` when the file system of ``path`` is (almost) full, else ``""``."""
    try:
        free = shutil.disk_usage(path).free
    except OSError:
        return ""
    return f" (disk full: {free // 1024} kB free)" if free < (1 << 20) else ""


# ---- the writer discipline of every command ----------------------------------
#
# Every file a command writes is written beside its target (same directory, a fresh name made with
# O_EXCL) and renamed into place once complete; a target that is a symbolic link or not a regular
# file is refused, never followed or replaced; ``/``, the home directory and (for a directory of
# outputs) a non-empty directory that is not the command's own are refused; every output directory
# is locked (the lock file opened without following a link); a failure leaves nothing behind.

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)


def refuse_special_directory(path: str | os.PathLike[str], shown: str | None = None) -> None:
    """Refuse ``/`` and the home directory (and what a link there names) as an output directory."""
    shown = os.fspath(path) if shown is None else shown
    real = Path(os.path.realpath(path))
    if real == Path(real.anchor or "/"):
        raise OutputError(f"output directory {shown!r} is the file system's root; name a directory of its own")
    home = os.path.expanduser("~")
    if home not in ("~", "", "/") and real == Path(os.path.realpath(home)):
        raise OutputError(f"output directory {shown!r} is the home directory; name a directory of its own")


def check_output_file(path: str | os.PathLike[str], what: str = "output file") -> Path:
    """Refuse an output file that is a link, not a regular file, the root or the home directory, or whose
    directory does not exist; returns ``path`` as a Path.  Nothing is written."""
    path = Path(path)
    text = os.fspath(path)
    if not text.strip():
        raise OutputError(f"the {what} must not be empty")
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"cannot write {what} {os_error_text(exc, text)}") from None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            raise OutputError(f"{what} {text!r} is a symbolic link; it is not followed or replaced: name a "
                              f"regular file")
        if stat.S_ISDIR(st.st_mode):
            raise OutputError(f"{what} {text!r} is a directory; name a file")
        if not stat.S_ISREG(st.st_mode):
            raise OutputError(f"{what} {text!r} exists and is not a regular file (a device, pipe or socket); "
                              f"it is not replaced: name a regular file")
    parent = path.parent
    if not os.path.isdir(parent):
        why = "does not exist" if not os.path.lexists(parent) else "is not a directory"
        raise OutputError(f"cannot write {what} {text!r}: its directory {os.fspath(parent)!r} {why}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write {what} {os_error_text(OSError(errno.EACCES, os.strerror(errno.EACCES)), text)}")
    return path


@contextlib.contextmanager
def file_beside(path: str | os.PathLike[str], what: str = "output file", *, parents: bool = False) -> Iterator[Path]:
    """A fresh temporary path beside ``path`` (same suffix, for writers that read it); renamed onto
    ``path`` when the block ends without an exception, removed otherwise.  :func:`check_output_file`
    first; a target that became a link or a special file meanwhile is refused at the rename.
    ``parents``: missing directories above ``path`` are made (and removed again on a failure).
    Errors are :class:`OutputError` (one line with the path and the system's reason)."""
    made: list[Path] = []
    if parents:
        p = Path(path).parent
        while not os.path.lexists(p) and p != p.parent:
            made.append(p)
            p = p.parent
        try:
            for p in reversed(made):
                os.mkdir(p)
        except OSError as exc:
            _remove_dirs(made)
            raise OutputError(f"cannot create the directory of {what} {os_error_text(exc, path)}") from None
    try:
        with _file_beside(path, what) as tmp:
            yield tmp
    except BaseException:
        _remove_dirs(made)
        raise


def _remove_dirs(made: list[Path]) -> None:
    for p in made:  # innermost first
        try:
            os.rmdir(p)
        except OSError:
            break


@contextlib.contextmanager
def _file_beside(path: str | os.PathLike[str], what: str) -> Iterator[Path]:
    path = check_output_file(path, what)
    try:
        fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    except OSError as exc:
        raise OutputError(f"cannot write {what} {os_error_text(exc, path)}{low_space_note(path.parent)}") from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        if not os.path.lexists(tmp):
            return  # the writer removed it: nothing to put in place
        with _uninterrupted():
            _fsync(tmp)
            check_output_file(path, what)
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"cannot write {what} {os_error_text(exc, path)}{low_space_note(path.parent)}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_file(path: str | os.PathLike[str], data: str | bytes, what: str = "output file") -> None:
    """``data`` into ``path`` by :func:`file_beside` (text as UTF-8)."""
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    with file_beside(path, what) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(raw)


def open_lock_file(path: Path) -> int:
    """The descriptor of lock file ``path``, created if needed; a link or a special file there is refused."""
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | _NOFOLLOW, 0o666)
    except OSError as exc:
        if exc.errno == errno.ELOOP or os.path.islink(path):
            raise OutputError(f"lock {os.fspath(path)!r} is a symbolic link; it is not followed: remove it") from None
        raise
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise OutputError(f"lock {os.fspath(path)!r} is not a regular file; remove it")
    return fd


class OutputLock:
    """An exclusive ``flock`` on ``<dir>.lock`` beside an output directory (a link there is refused);
    :class:`OutputBusy` if another process holds it.  The file is removed when let go."""

    def __init__(self, directory: str | os.PathLike[str], what: str = "command") -> None:
        directory = Path(directory)
        self.path = directory.parent / f"{directory.name}.lock"
        self.shown = os.fspath(directory)
        self.what = what
        self._fd: int | None = None

    def __enter__(self) -> OutputLock:
        fd = open_lock_file(self.path)
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
                os.close(fd)
                raise OutputBusy(f"{self.shown} is in use by another {self.what} (pid {holder}, lock {self.path}): "
                                 f"wait for it to finish or name another output") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd
        return self

    def __exit__(self, *exc_info) -> None:
        fd, self._fd = self._fd, None
        if fd is None:
            return
        try:
            if os.stat(self.path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino:
                os.unlink(self.path)
        except OSError:
            pass
        finally:
            os.close(fd)


def check_output_directory(path: str | os.PathLike[str], marker: str, what: str) -> Path:
    """An output directory that a command fills with files of its own (a sweep): refuses a link, ``/``,
    the home directory, a non-directory and a non-empty directory without the command's ``marker`` file
    (that is not its own output).  Nothing is written."""
    path = Path(path)
    text = os.fspath(path)
    if not text.strip():
        raise OutputError(f"the {what} output directory must not be empty")
    if os.path.islink(path):
        raise OutputError(f"output directory {text!r} is a symbolic link; it is not followed: name the directory")
    refuse_special_directory(path, text)
    cwd = Path(os.path.realpath(os.getcwd()))
    real = Path(os.path.realpath(path))
    if real == cwd or real in cwd.parents:
        raise OutputError(f"output directory {text!r} is {'the current directory' if real == cwd else 'above the current directory'}; "
                          f"name a directory of its own")
    if os.path.lexists(path):
        if not path.is_dir():
            raise OutputError(f"output path {text!r} exists and is not a directory")
        try:
            names = os.listdir(path)
        except OSError as exc:
            raise OutputError(f"cannot read output directory {os_error_text(exc, text)}") from None
        if names and marker not in names:
            shown = ", ".join(sorted(names)[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
            raise OutputError(f"output directory {text!r} is not empty and not a {what}'s output (it holds "
                              f"{shown}); name an empty directory or an earlier {what}'s")
    else:
        ancestor = path.parent
        while not os.path.lexists(ancestor) and ancestor != ancestor.parent:
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise OutputError(f"cannot create output directory {text!r}: {ancestor} is not a directory")
    return path


# ---- run directories --------------------------------------------------------


def _is_leftover(name: str) -> bool:
    """Temporary files of an earlier (per-file atomic) writer."""
    return name.startswith(".") and name.endswith(".tmp")


def _holds_only_a_run(path: Path) -> bool:
    """``path`` is a directory (not a link) holding only regular files of a run (or their temporary files)."""
    try:
        if not stat.S_ISDIR(os.lstat(path).st_mode):
            return False
        with os.scandir(path) as entries:
            return all((e.name in RUN_FILES or _is_leftover(e.name)) and e.is_file(follow_symlinks=False)
                       for e in entries)
    except OSError:
        return False


def _renameat2_exchange():
    try:
        func = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError, TypeError):
        return None
    func.argtypes = (ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint)
    func.restype = ctypes.c_int
    return func


_RENAMEAT2 = _renameat2_exchange() if os.name == "posix" else None
_AT_FDCWD = -100
_RENAME_EXCHANGE = 2


def _exchange(a: Path, b: Path) -> bool:
    """Swap the names ``a`` and ``b`` atomically; False where the system cannot."""
    if _RENAMEAT2 is None:
        return False
    if _RENAMEAT2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), os.fspath(b))


def _fsync(path: Path, *, directory: bool = False) -> None:
    try:
        fd = os.open(path, os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if directory else 0))
    except OSError:
        if directory:
            return
        raise
    try:
        os.fsync(fd)
    except OSError:
        if not directory:  # some file systems cannot sync a directory
            raise
    finally:
        os.close(fd)


class RunDirectory:
    """The output directory of one run, replaced as a whole (see the module docstring).

    Use::

        directory = RunDirectory(target, run_id)
        directory.check()              # before any work: refuses a bad target
        with directory as tmp:         # lock + fresh ``tmp`` beside the target
            ...write files into tmp...
            directory.commit()         # tmp becomes the target
        # leaving the block without commit() removes tmp; the lock is released

    ``keep_partial()`` instead renames ``tmp`` to ``<target>.partial-<id>``.
    Errors are :class:`OutputError` (one line, with the path) or
    :class:`OutputBusy`.
    """

    def __init__(self, target: str | os.PathLike[str], run_id: str) -> None:
        self.target = Path(target)
        self.run_id = run_id
        self.tag = run_id[:12]
        text = os.fspath(target)
        self._empty = not text.strip()
        # The parent's links are resolved; the target itself is never a link (check() refuses one).
        if self._empty:
            self.path = Path()
        elif Path(text).name in ("", ".", ".."):
            self.path = Path(os.path.realpath(text))
        else:
            self.path = Path(os.path.realpath(Path(text).parent)) / Path(text).name
        self.parent, self.name = self.path.parent, self.path.name
        self.lock_path = self.parent / f"{self.name}.lock"
        self.temp = self.parent / f".{self.name}.new-{self.tag}"
        self.partial_path = self.parent / f"{self.name}.partial-{self.tag}"
        # as the user would name it (the target's own spelling, unless a link was followed)
        given = Path(text)
        self.partial_shown = (given.parent / self.partial_path.name
                              if not self._empty and given.name == self.name else self.partial_path)
        self.committed = False
        self.entered = False
        self._lock_fd: int | None = None
        self._made: list[Path] = []
        self._temp_made = False

    # -- checks, no side effects
    def check(self) -> None:
        """Refuse a target that cannot or must not be replaced (raises :class:`OutputError`)."""
        t = str(self.target)
        if self._empty:
            raise OutputError("the output directory must not be empty")
        refuse_special_directory(self.path, t)
        cwd = Path(os.path.realpath(os.getcwd()))
        if self.path == self.parent or self.path == cwd or self.path in cwd.parents:
            raise OutputError(
                f"output directory {t!r} is {'the current directory' if self.path == cwd else 'above the current directory'}"
                f"; a run replaces its directory as a whole: name a directory of its own (e.g. runs/NAME)"
            )
        if os.path.lexists(self.path):
            if os.path.islink(self.path):
                raise OutputError(f"output directory {t!r} is a symbolic link; a run does not replace one: "
                                  f"name the directory itself")
            if not self.path.is_dir():
                raise OutputError(f"output path {t!r} exists and is not a directory")
            if os.path.ismount(self.path):
                raise OutputError(f"output directory {t!r} is a mount point; name a directory inside it")
            try:
                names = sorted(os.listdir(self.path))
            except OSError as exc:
                raise OutputError(f"cannot read output directory {os_error_text(exc, t)}") from None
            foreign = [n for n in names if n not in RUN_FILES and not _is_leftover(n)]
            if foreign:
                shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
                raise OutputError(
                    f"output directory {t!r} holds files that are not a run's ({shown}); a run replaces its "
                    f"directory as a whole: name an empty or a run directory"
                )
            if not os.access(self.path, os.W_OK | os.X_OK):
                raise OutputError(f"cannot replace output directory {os_error_text(OSError(errno.EACCES, os.strerror(errno.EACCES)), t)}")
        ancestor = self.parent
        while not os.path.lexists(ancestor) and ancestor != ancestor.parent:
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise OutputError(f"cannot create output directory {t!r}: {ancestor} is not a directory")
        if not os.access(ancestor, os.W_OK | os.X_OK):
            raise OutputError(
                f"cannot create output directory {t!r}: {os_error_text(OSError(errno.EACCES, os.strerror(errno.EACCES)), ancestor)}"
            )

    # -- lock, temporary directory
    def __enter__(self) -> Path:
        try:
            self._enter()
        except KeyboardInterrupt:  # raised as the section ended: __exit__ will not be called, so undo here
            if self.entered:
                self.entered = False
                self.__exit__(None, None, None)
            raise
        return self.temp

    def _enter(self) -> None:
        with _uninterrupted():  # a signal meanwhile is raised once the lock and tmp are in a known state
            try:
                self._make_parent()
                self._lock()
                try:
                    self.check()  # again, under the lock (an earlier run may have finished meanwhile)
                    self._clean_leftovers()
                    os.mkdir(self.temp)
                    self._temp_made = True
                except BaseException:
                    self._release()
                    raise
            except OSError as exc:
                self._remove_made_parents()
                raise OutputError(f"cannot prepare output directory {os_error_text(exc)}") from None
            except BaseException:
                self._remove_made_parents()
                raise
            self.entered = True

    def __exit__(self, *exc_info) -> None:
        with _uninterrupted():  # the old run (after an exchange) or tmp is removed whole, the lock let go
            try:
                if self._temp_made and os.path.lexists(self.temp):
                    shutil.rmtree(self.temp, ignore_errors=True)
            finally:
                self._release()
                if not self.committed and not os.path.lexists(self.partial_path):
                    self._remove_made_parents()

    def _make_parent(self) -> None:
        missing = []
        p = self.parent
        while not os.path.lexists(p) and p != p.parent:
            missing.append(p)
            p = p.parent
        for p in reversed(missing):
            os.mkdir(p)
            self._made.append(p)

    def _remove_made_parents(self) -> None:
        for p in reversed(self._made):
            try:
                os.rmdir(p)
            except OSError:
                break
        self._made = []

    def _lock(self) -> None:
        path = self.lock_path
        if fcntl is None:  # pragma: no cover - no flock: an exclusive file
            try:
                self._lock_fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL | _NOFOLLOW, 0o666)
            except FileExistsError:
                raise OutputBusy(f"{self.target} is in use by another run (lock {path}; remove it if no run is "
                                 f"active)") from None
            os.write(self._lock_fd, f"{os.getpid()}\n".encode())
            return
        for _ in range(20):
            fd = open_lock_file(path)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                try:
                    holder = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
                finally:
                    os.close(fd)
                raise OutputBusy(
                    f"{self.target} is in use by another run (pid {holder}, lock {path}): wait for it to finish "
                    f"or name another output directory"
                ) from None
            except BaseException:
                os.close(fd)
                raise
            # The holder that just let go may have removed the file we opened.
            try:
                same = os.stat(path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode())
                self._lock_fd = fd
                return
            os.close(fd)
        raise OutputBusy(f"{self.target} is in use by another run (lock {path} keeps changing)")

    def _release(self) -> None:
        fd, self._lock_fd = self._lock_fd, None
        if fd is None:
            return
        try:
            if os.stat(self.lock_path).st_ino == os.fstat(fd).st_ino:
                os.unlink(self.lock_path)  # while still held: see _lock
        except OSError:
            pass
        finally:
            os.close(fd)

    def _clean_leftovers(self) -> None:
        """Remove what killed runs into this target left; put back an old run a crashed swap moved aside."""
        new_prefix, old_prefix = f".{self.name}.new-", f".{self.name}.old-"
        olds = []
        for entry in os.listdir(self.parent):
            p = self.parent / entry
            # only what is provably a run's: a real directory holding nothing but a run's files
            if not (entry.startswith((new_prefix, old_prefix)) and _holds_only_a_run(p)):
                continue
            if entry.startswith(new_prefix):
                shutil.rmtree(p, ignore_errors=True)
            else:
                olds.append(p)
        olds.sort(key=lambda p: p.stat().st_mtime)
        if olds and not os.path.lexists(self.path):
            os.rename(olds.pop(), self.path)
        for p in olds:
            shutil.rmtree(p, ignore_errors=True)

    # -- the swap
    def commit(self) -> None:
        """Put the temporary directory in place of the target (see the module docstring)."""
        where = self.target
        try:
            for entry in os.scandir(self.temp):
                if entry.is_file(follow_symlinks=False):
                    _fsync(Path(entry.path))
            _fsync(self.temp, directory=True)
            with _uninterrupted():
                if not os.path.lexists(self.path):
                    os.rename(self.temp, self.path)
                    self.committed = True
                elif _exchange(self.temp, self.path):
                    self.committed = True  # the old run is now under the temporary name
                else:
                    old = self.parent / f".{self.name}.old-{self.tag}"
                    os.rename(self.path, old)
                    try:
                        os.rename(self.temp, self.path)
                    except BaseException:
                        os.rename(old, self.path)
                        raise
                    self.committed = True
                    shutil.rmtree(old, ignore_errors=True)
                _fsync(self.parent, directory=True)
        except OSError as exc:
            raise OutputError(f"cannot put the run in place at {os_error_text(exc, where)}") from None
        self._made = []

    def keep_partial(self) -> Path:
        """Rename the temporary directory to ``<target>.partial-<id>`` (kept after the run)."""
        try:
            with _uninterrupted():
                os.rename(self.temp, self.partial_path)
        except OSError as exc:
            raise OutputError(f"cannot keep the partial run: {os_error_text(exc, self.partial_path)}") from None
        self._made = []
        return self.partial_shown


def prepare_out_dir(path: Path) -> Path:
    """Create ``path`` if needed and check it is a writable directory.

    For writing files straight into a directory; :func:`scenarios.runner.run`
    uses :class:`RunDirectory` instead.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputError(f"output path {str(path)!r} exists and is not a directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".probe-", delete=True):
            pass
    except OSError as exc:
        raise OutputError(f"cannot write to output directory {str(path)!r}: {exc.strerror or exc}") from None
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _atomic_write(path: Path, write) -> None:
    """``write(fh)`` into a temporary text file beside ``path``, then renamed to ``path``."""
    if os.path.islink(path) or (os.path.lexists(path) and not os.path.isfile(path)):
        raise OutputError(f"{os.fspath(path)!r} is a symbolic link or not a regular file; it is not replaced")
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            write(fh)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file normal permissions
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _atomic_write_text(path: Path, text: str) -> None:
    _atomic_write(path, lambda fh: fh.write(text))


#: Rows formatted at a time by :func:`write_csv` (a chunk of the boom's ~100 columns: ~2.5 MB of text).
CSV_CHUNK_ROWS = 4096
#: At most this many rows at a time through the compiled formatter (its buffer: 25 bytes per value).
FAST_CSV_ROWS = 1024


def write_csv(path: Path, columns: Sequence[str], data: Mapping[str, np.ndarray], *,
              chunk_rows: int = CSV_CHUNK_ROWS) -> None:
    """CSV with a header row; every float with 12 significant digits.

    The file is a deterministic function of the run (same seed, same bytes).
    12 digits resolve far below any sensor or model precision here and
    format twice as fast as the 17 a bit-exact round trip would need.

    Written atomically and streamed: ``chunk_rows`` rows at a time are
    gathered and formatted into the temporary file (row by row, so the
    bytes do not depend on the chunking); the text of the table is never
    in memory.  Where numba is installed a chunk is formatted by
    :func:`scenarios._csvformat.format_rows` (the same bytes as
    ``'%.12g' % x``, about 4× faster; two threads format while this one
    writes); a chunk it leaves to Python (an exact tie, a subnormal) and
    every chunk without numba go through ``np.savetxt``.
    """
    if not (isinstance(chunk_rows, int) and chunk_rows >= 1):
        raise ValueError(f"chunk_rows must be a positive integer, got {chunk_rows!r}")
    arrays = [np.asarray(data[c], dtype=float) for c in columns]
    n = len(arrays[0]) if arrays else 0
    if any(len(a) != n for a in arrays):
        raise ValueError("all CSV columns must have the same length")

    def write(fh) -> None:
        fh.write(",".join(columns) + "\n")
        if not arrays:
            return
        fast = _csv_formatter()
        if fast is not None:
            # The compiled formatter's text buffer holds the longest possible text of its rows
            # (25 bytes per value): pieces of at most FAST_CSV_ROWS rows keep it near 1 MB.
            chunk = min(chunk_rows, FAST_CSV_ROWS)
        else:
            chunk = chunk_rows
        starts = range(0, n, chunk)
        # Fixed buffers, reused chunk after chunk (a fresh buffer per chunk, freed by another thread,
        # can leave glibc's heaps fragmented), three chunks in flight between the two formatting
        # threads and this one.
        depth = 1 if fast is None or len(starts) == 1 else 3
        width = len(arrays)
        rows_of = [np.empty((min(chunk, n), width)) for _ in range(depth)]
        text_of = [None if fast is None else np.empty(len(rows_of[0]) * fast.max_row_bytes(width), dtype=np.uint8)
                   for _ in range(depth)]

        def gather(k, start):
            stop = min(start + chunk, n)
            rows = rows_of[k % depth][: stop - start]
            for j, a in enumerate(arrays):
                rows[:, j] = a[start:stop]
            return rows

        def put(rows, text):
            if text is not None:
                fh.flush()  # the header and earlier chunks first: the bytes go to the binary buffer below
                fh.buffer.write(text)
                return
            # Straight into the file (row by row, through its buffer): formatting a chunk into a
            # StringIO first leaves the C heap fragmented, so that the peak RSS grew by about the
            # whole CSV's size however small the chunks.
            np.savetxt(fh, rows, fmt="%.12g", delimiter=",")

        if fast is None:
            for k, start in enumerate(starts):
                put(gather(k, start), None)
            return

        def format_chunk(k, start):
            rows = gather(k, start)
            return rows, fast.format_rows(rows, text_of[k % depth])

        if depth == 1:
            put(*format_chunk(0, 0))
            return
        # Two threads format the chunks (the kernel runs without the GIL), this one writes them in
        # order; chunk k uses buffer k % 3, free again once chunk k - 3 is written.
        import collections
        import concurrent.futures

        with concurrent.futures.ThreadPoolExecutor(2, thread_name_prefix="csv-format") as pool:
            pending: collections.deque = collections.deque()
            for k, start in enumerate(starts):
                if len(pending) == depth:
                    put(*pending.popleft().result())
                pending.append(pool.submit(format_chunk, k, start))
            while pending:
                put(*pending.popleft().result())

    _atomic_write(path, write)


def _csv_formatter():
    """:mod:`scenarios._csvformat` (imports numba), or None where numba is not installed or disabled
    (``NUMBA_DISABLE_JIT``: its kernel would run element by element in Python)."""
    try:
        from scenarios import _csvformat
    except ImportError:
        return None
    import numba

    return None if numba.config.DISABLE_JIT else _csvformat


def json_safe(value):
    """``value`` with NaN/±inf as ``None`` and numpy scalars as Python ones (valid JSON)."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    return value


_json_safe = json_safe


def dumps_json(payload, *, indent: int | None = 2) -> str:
    """Strict JSON text of ``payload``: NaN/inf become ``null`` (``allow_nan=False`` proves it)."""
    return json.dumps(json_safe(payload), indent=indent, sort_keys=False, allow_nan=False)


def write_json(path: Path, payload: Mapping) -> None:
    """Pretty JSON; NaN/inf become null."""
    _atomic_write_text(path, dumps_json(payload) + "\n")
