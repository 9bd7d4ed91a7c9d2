"""Run files: atomic netCDF4 writing with checksums, and checked reading.

netCDF files are not byte-reproducible for identical data: compare decoded
contents (``xarray.testing``), never file checksums.  Each file therefore
carries a checksum of its decoded contents (a global attribute) and, after
the HDF5 data, one of its own bytes; :func:`open_run` checks both, so a
missing, truncated or corrupt file raises an error naming it instead of
returning changed data.
"""

from __future__ import annotations

import hashlib
import json
import os

import numpy as np
import xarray as xr

from .atomic import TargetError, atomic_path, utf8_problem

CHECKSUM_ATTR = "content_sha256"


class _NamedFileError:
    """An error about one file: its message names the file, and ``filename`` holds it."""

    def __init__(self, message, path, reason=None):
        super().__init__(message)
        self.filename = path
        self.reason = reason or message  # what is wrong, without advice (which depends on who asked)

    def __str__(self):
        return self.args[0]


class CorruptFileError(_NamedFileError, OSError):
    """A run file that cannot be read back as written (the message names it)."""


class MissingFileError(_NamedFileError, FileNotFoundError):
    """A run file that does not exist (the message names it)."""


def _plain(value):
    """An attribute value as plain JSON-able Python (the same before and after a netCDF round trip)."""
    if isinstance(value, (np.ndarray, np.generic, list, tuple)):
        value = np.asarray(value).tolist()
        if isinstance(value, list) and len(value) == 1:
            value = value[0]  # netCDF stores a one-element list as a scalar
    return value


def content_digest(ds):
    """SHA-256 of a Dataset's decoded contents: every variable's name, dims,
    dtype, values and attributes, and the global attributes (except the
    checksum itself).  NaNs are hashed as one canonical NaN."""
    h = hashlib.sha256()

    def feed(*parts):
        for part in parts:
            h.update(part if isinstance(part, bytes) else str(part).encode())
            h.update(b"\0")

    for name in sorted(ds.variables, key=str):
        var = ds.variables[name]
        data = np.asarray(var.values)
        feed("var", name, ",".join(map(str, var.dims)), data.dtype.str, data.shape)
        if data.dtype.kind in "fc":
            nan = np.isnan(data)
            if nan.any():
                data = np.where(nan, np.nan, data)
            feed(np.ascontiguousarray(data).tobytes())
        elif data.dtype.kind in "biumM":
            feed(np.ascontiguousarray(data).tobytes())
        else:
            feed(json.dumps(data.tolist(), default=str))
        feed(json.dumps({str(k): _plain(v) for k, v in var.attrs.items()}, sort_keys=True, default=str))
    attrs = {str(k): _plain(v) for k, v in ds.attrs.items() if k != CHECKSUM_ATTR}
    feed("attrs", json.dumps(attrs, sort_keys=True, default=str))
    return h.hexdigest()


def write_netcdf(ds, path):
    """Write ``ds`` to ``path`` atomically (see :mod:`granular_gas.atomic`).

    A reader, a crashed or killed job, Ctrl-C or SIGTERM never leave a
    half-written file at ``path``.  The file carries a checksum of its decoded
    contents (global attribute ``content_sha256``) and HDF5's fletcher32
    checksum on every array, both checked by :func:`open_run`.
    """
    stored = ds.copy(deep=False)
    stored.attrs = {k: v for k, v in ds.attrs.items() if k != CHECKSUM_ATTR}
    stored.attrs[CHECKSUM_ATTR] = content_digest(stored)
    encoding = {}
    for name, var in stored.variables.items():
        if var.ndim >= 1 and var.dtype.kind in "biuf":
            encoding[name] = {"fletcher32": True}
            if name in stored.data_vars and var.size > 64:
                encoding[name].update(zlib=True, complevel=4)
        if name in var.dims:
            # a coordinate variable has no missing values: CF (2.5.1) forbids its _FillValue, which xarray adds to floats
            encoding.setdefault(name, {})["_FillValue"] = None
    problem = utf8_problem(os.path.abspath(os.fspath(path)))
    if problem:
        raise TargetError(f"cannot write the run file {os.fspath(path)!r}: {problem}")
    with atomic_path(path) as tmp:
        try:
            stored.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
            _append_trailer(tmp)
        except RuntimeError as err:
            raise _write_error(err, tmp, path, stored.nbytes) from err


def _write_error(err, tmp, path, size):
    """An OSError for netCDF's RuntimeError ("NetCDF: HDF error"), which is how
    a full disk (among other write failures) reaches Python."""
    import errno
    import os

    try:
        fs = os.statvfs(os.path.dirname(os.path.abspath(tmp)))
        free = fs.f_bavail * fs.f_frsize
    except OSError:
        free = None
    if free is not None and free < max(size, 1 << 20):  # measured with the partial file still there
        return OSError(errno.ENOSPC, f"{os.strerror(errno.ENOSPC)} ({free} bytes free; netCDF: {err})", os.fspath(path))
    return OSError(errno.EIO, f"netCDF could not write the file ({err})", os.fspath(path))


# A checksum of the file's own bytes, appended after the HDF5 data (HDF5 and
# netCDF readers ignore bytes past the end of the file they describe): the
# file is checked before HDF5 parses it, because some corrupt bytes (a global
# heap of a string attribute, say) make the HDF5 library loop instead of fail.
TRAILER_MAGIC = b"\ngranular-gas sha256 "
TRAILER_SIZE = len(TRAILER_MAGIC) + 64


def _append_trailer(path):
    with open(path, "rb") as fh:
        digest = hashlib.sha256(fh.read()).hexdigest()
    with open(path, "ab") as fh:
        fh.write(TRAILER_MAGIC + digest.encode())


def _check_trailer(path):
    """None if the file's bytes match their trailer, else why not."""
    with open(path, "rb") as fh:
        raw = fh.read()
    if len(raw) < TRAILER_SIZE or raw[-TRAILER_SIZE:-64] != TRAILER_MAGIC:
        return "it has no byte checksum (truncated, or not written by granular-gas)"
    if hashlib.sha256(raw[:-TRAILER_SIZE]).hexdigest().encode() != raw[-64:]:
        return "its bytes do not match the checksum written with them"
    return None


# variables renamed since older files were written (CF compares names
# case-insensitively: "t" and "ln_t" clashed with the temperature's "T", "ln_T")
RENAMED = {"t": "physical_time", "ln_t": "ln_physical_time", "ln_t_seed": "ln_physical_time_seed"}


class RenamedVariablesWarning(UserWarning):
    """A run file written with older variable names, read with the current ones."""


def _current_names(ds, path):
    """``ds`` with the variables of :data:`RENAMED` under their current names, saying so."""
    old = {a: b for a, b in RENAMED.items() if a in ds.variables and b not in ds.variables}
    if not old:
        return ds
    import warnings

    changes = ", ".join(f"{a!r} -> {b!r}" for a, b in old.items())
    warnings.warn(f"run file {path!r} has older variable names, read as {changes} (write it again to store the current names)",
                  RenamedVariablesWarning, stacklevel=3)
    ds = ds.rename(old)
    ds.encoding["renamed_variables"] = old
    return ds


def open_run(path, verify=True):
    """Load a file written by :func:`write_netcdf` fully into memory (and close it).

    The contents are checked against the checksums written with them: a
    missing, truncated or corrupt file raises an error naming it
    (:class:`FileNotFoundError`, :class:`CorruptFileError`) instead of
    returning changed data.  ``verify=False`` skips the content checksum (for
    files written by other programs).  A file written with older variable
    names (``t``, ``ln_t``) is returned with the current ones (``physical_time``,
    ``ln_physical_time``; :data:`RENAMED`), with a :class:`RenamedVariablesWarning`
    that says what changed; ``ds.encoding["renamed_variables"]`` keeps the map.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise MissingFileError(f"run file {path!r} does not exist (deleted? write it again)", path)
    if verify:
        problem = _check_trailer(path)
        if problem:
            raise CorruptFileError(f"run file {path!r} is corrupt or truncated: {problem}; delete it and write it again "
                                   "(or read a file of another program with open_run(path, verify=False))", path, reason=problem)
    try:
        with xr.open_dataset(path, engine="netcdf4") as opened:
            ds = opened.load()
    except Exception as err:  # noqa: BLE001 - any failure to decode is a corrupt file
        raise CorruptFileError(
            f"run file {path!r} is corrupt or truncated, it cannot be read ({type(err).__name__}: {err}); delete it and write it again", path,
            reason=f"it cannot be read as netCDF ({type(err).__name__}: {err})",
        ) from err
    stored = ds.attrs.pop(CHECKSUM_ATTR, None)
    if verify:
        if stored is None:
            raise CorruptFileError(
                f"run file {path!r} has no content checksum (written by another program or an older granular-gas); "
                "write it again, or read it with open_run(path, verify=False)", path,
                reason="it has no content checksum (written by another program or an older granular-gas)",
            )
        if content_digest(ds) != stored:
            raise CorruptFileError(
                f"run file {path!r} is corrupt: its contents do not match the checksum written with them; delete it and write it again", path,
                reason="its contents do not match the checksum written with them",
            )
    ds.encoding[CHECKSUM_ATTR] = stored
    return _current_names(ds, path)
