"""Atomic file writing: an output appears complete or not at all.

Every writer of the package goes through :func:`atomic_path` (or
:func:`write_text`, built on it)::

    with atomic_path("results/run.nc") as tmp:
        ds.to_netcdf(tmp)          # anything that writes a file at a path

The body writes a temporary file next to the target; when it returns, the file
is flushed to disk and renamed over the target (one ``rename``, atomic on a
POSIX file system), and the directory entry is flushed too.  If the body
raises, the temporary file is removed and the old target is left as it was.

Temporary names are ``.{name}.{host}.{pid}.{random}.tmp`` (hidden, next to
the target).  SIGINT, SIGTERM and SIGHUP are deferred while the body runs (in
the main thread), so no signal interrupts a writer half-way, inside a library
lock (raising ``KeyboardInterrupt`` inside xarray's netCDF writer deadlocked):
the handler runs when the writer's current C call returns; it removes the
temporary file, and when the body returns the old target is kept and the
signal re-delivered (``KeyboardInterrupt`` for SIGINT; SIGTERM then ends the
process as it would have).  A second signal during the same write ends the
process at once (the signal's default action, in the kernel).
SIGKILL cannot be caught: it leaves the temporary file, which the next write
of the same target on the same host removes once no writer is at work in that
directory, and which is otherwise harmless (``find DIR -name '.*.tmp' -mmin
+60 -delete``).  Liveness is a lock, not a PID (PIDs are per namespace: two
containers sharing a host name and a volume see different processes): every
writer holds a shared ``flock`` on the target's directory while its temporary
file exists, and the cleanup removes files only while it holds the exclusive
lock, which no live writer in any namespace of this kernel allows.  Where the
file system has no such locks, nothing is removed.

New files get the mode the umask gives (``0o666 & ~umask``, as ``open``
does); a replaced file keeps its mode.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import glob
import os
import secrets
import signal
import socket
import stat
import sys
import threading

__all__ = ["atomic_path", "write_text", "check_target", "clean_stale", "TargetError", "DEFERRED_SIGNALS"]

DEFERRED_SIGNALS = tuple(s for s in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", None)) if s is not None)


class TargetError(OSError):
    """An output path that cannot be written (the message says why)."""


def _host():
    return socket.gethostname().replace(os.sep, "_") or "host"


def temporary_name(target):
    """A fresh temporary name next to ``target`` (an absolute path)."""
    directory, base = os.path.split(target)
    return os.path.join(directory, f".{base}.{_host()}.{os.getpid()}.{secrets.token_hex(4)}.tmp")


def _open_directory(directory):
    return os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))


def _lock(fd, how):
    """``flock(fd, how)``; False if it is held elsewhere or the file system has no locks."""
    try:
        fcntl.flock(fd, how)
    except OSError:
        return False
    return True


def _remove_stale(target):
    """Remove this host's temporary files of ``target``; the caller holds the
    directory's exclusive lock, so none of them has a live writer."""
    directory, base = os.path.split(target)
    prefix = os.path.join(directory, f".{base}.")
    removed = []
    for name in glob.glob(glob.escape(prefix) + "*.tmp"):
        parts = name[len(prefix) : -len(".tmp")].rsplit(".", 2)
        if len(parts) != 3 or parts[0] != _host() or not parts[1].isdigit():
            continue
        with contextlib.suppress(FileNotFoundError):
            os.remove(name)
            removed.append(name)
    return removed


def clean_stale(path):
    """Remove temporary files of ``path`` left by dead writers on this host.

    Returns the removed names.  While any writer holds its lock on the
    directory (see the module docstring), nothing is removed; temporary files
    of other hosts (a shared file system) are always left alone.
    """
    target = os.path.abspath(os.fspath(path))
    try:
        fd = _open_directory(os.path.dirname(target))
    except OSError:
        return []
    try:
        if not _lock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB):
            return []
        return _remove_stale(target)
    finally:
        os.close(fd)


def _check_name_lengths(target, ancestor, what, text):
    """Every name to be created, the temporary one included, within the file system's limit."""
    try:
        limit = os.pathconf(ancestor, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    directory, base = os.path.split(target)
    for component in os.path.relpath(directory, ancestor).split(os.sep):
        if component != os.curdir and len(os.fsencode(component)) > limit:
            raise TargetError(f"{what} {text!r} cannot be created: the folder name {component[:40]!r}... is longer than "
                              f"this file system's {limit} bytes")
    extra = len(os.fsencode(os.path.basename(temporary_name(target)))) - len(os.fsencode(base))
    if len(os.fsencode(base)) + extra > limit:
        raise TargetError(
            f"{what} {text!r}: the file name is too long: {len(os.fsencode(base))} bytes, at most {limit - extra} here "
            f"(this file system allows {limit} bytes per name, and the temporary file written first, "
            f"'.NAME.{_host()}.{os.getpid()}.RANDOM.tmp', adds {extra})"
        )


def utf8_problem(target):
    """Why the C libraries that take names as UTF-8 (netCDF) would write ``target`` elsewhere or fail, or None.

    Python passes names to the file system in the locale's encoding; where
    that is not UTF-8, or the name holds bytes that are not (surrogates),
    the two differ.
    """
    try:
        same = target.encode("utf-8") == os.fsencode(target)
    except UnicodeEncodeError:
        same = False
    if same:
        return None
    return (f"the name is not the same in UTF-8, which the netCDF library takes, and in this locale's encoding "
            f"({sys.getfilesystemencoding()}); use a UTF-8 locale (LC_ALL=C.UTF-8) or an ASCII name")


def check_target(path, what="output", utf8=False):
    """Refuse, before any work, an output path that cannot be written.

    ``path`` must be non-empty, not a directory, and its directory must exist
    (or be creatable: its nearest existing ancestor is a writable directory).
    Writability is probed by creating and removing a file, which is right for
    root, ACLs and read-only mounts alike.  ``utf8``: the path must also be
    the same in UTF-8 (for netCDF, see :func:`utf8_problem`).  Raises :class:`TargetError`.
    Returns the absolute path.
    """
    text = os.fspath(path) if path is not None else ""
    if not str(text).strip():
        raise TargetError(f"{what} must name a file; got {text!r}")
    target = os.path.abspath(text)
    if os.path.isdir(target) or str(text).endswith(os.sep):
        raise TargetError(f"{what} must name a file, not a directory; got {text!r}")
    if os.path.lexists(target) and not os.path.isfile(target):
        raise TargetError(f"{what} must name a regular file; {text!r} exists and is something else")
    ancestor = os.path.dirname(target)
    while not os.path.lexists(ancestor):
        ancestor = os.path.dirname(ancestor)
    if not os.path.isdir(ancestor):
        raise TargetError(f"{what} {text!r} cannot be created: {ancestor!r} is not a directory")
    _check_name_lengths(target, ancestor, what, text)
    if utf8 and utf8_problem(target):
        raise TargetError(f"{what} {text!r} cannot be written: {utf8_problem(target)}")
    probe = os.path.join(ancestor, f".granular-gas-probe.{os.getpid()}.{secrets.token_hex(4)}")
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
    except OSError as err:
        raise TargetError(f"{what} {text!r} cannot be written: cannot create files in {ancestor!r} ({err.strerror})") from None
    os.remove(probe)
    return target


class _Deferred:
    """Record SIGINT/SIGTERM/SIGHUP instead of acting on them (main thread only)."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.received = []
        self.saved = {}

    def _handler(self, signum, frame):
        self.received.append(signum)
        # the write is discarded anyway: remove its file now, and let a second
        # signal act at once, in the kernel, even inside a long C call
        with contextlib.suppress(OSError):
            os.remove(self.tmp)
        for other in self.saved:
            signal.signal(other, signal.SIG_DFL)
        print(
            f"granular-gas: {signal.Signals(signum).name} while writing {os.path.basename(self.tmp)}: the old file "
            "is kept; stopping when the write returns (a second signal stops at once)",
            file=sys.stderr, flush=True,
        )

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for signum in DEFERRED_SIGNALS:
                self.saved[signum] = signal.signal(signum, self._handler)
        return self

    def __exit__(self, *exc):
        for signum, previous in self.saved.items():
            signal.signal(signum, previous)
        return False

    def redeliver(self):
        """Act on the first signal received, as its previous handler would have."""
        if not self.received:
            return
        signum = self.received[0]
        previous = self.saved.get(signum, signal.SIG_DFL)
        if callable(previous):
            previous(signum, None)  # default_int_handler raises KeyboardInterrupt
        elif previous == signal.SIG_DFL:
            if signum == signal.SIGINT:
                raise KeyboardInterrupt
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            raise SystemExit(128 + signum)  # not reached where the signal ends the process


def _fsync(path, directory=False):
    fd = os.open(path, os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if directory else 0))
    try:
        os.fsync(fd)
    except OSError as err:  # some file systems cannot sync a directory
        if err.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path next to ``path``; rename it over ``path`` on success.

    The body must write (create or truncate) the file at the yielded path; it
    exists, empty, when the body starts.  See the module docstring for what
    exceptions and signals do.
    """
    text = os.fspath(path)
    if not str(text).strip():
        raise TargetError(f"output must name a file; got {text!r}")
    target = os.path.abspath(text)
    if os.path.isdir(target):
        raise TargetError(f"output must name a file, not a directory; got {text!r}")
    directory = os.path.dirname(target)
    ancestor = directory
    while not os.path.lexists(ancestor):
        ancestor = os.path.dirname(ancestor)
    _check_name_lengths(target, ancestor, "output", text)
    os.makedirs(directory, exist_ok=True)
    try:
        lock = _open_directory(directory)
    except OSError:  # an unreadable directory: no lock, so no cleanup either
        lock = None
    try:
        if lock is not None:
            if _lock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB):
                _remove_stale(target)
            # held while the temporary file exists: the cleanup of other writers leaves it alone
            _lock(lock, fcntl.LOCK_SH)
        yield from _write(target, directory)
    finally:
        if lock is not None:
            os.close(lock)


def _write(target, directory):
    tmp = temporary_name(target)
    deferred = _Deferred(tmp)
    try:
        with deferred:
            try:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))  # the umask's mode
                with contextlib.suppress(FileNotFoundError):
                    os.chmod(tmp, stat.S_IMODE(os.stat(target).st_mode))  # a replaced file keeps its mode
                yield tmp
                if not deferred.received:
                    _fsync(tmp)
                    os.replace(tmp, target)
                    _fsync(directory, directory=True)
            finally:
                with contextlib.suppress(FileNotFoundError):
                    os.remove(tmp)
    finally:
        deferred.redeliver()  # after the handlers are restored, even if the body failed


def write_text(path, text, encoding="utf-8"):
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding=encoding) as fh:
            fh.write(text)
