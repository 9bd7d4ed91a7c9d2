"""Compiler flags for every numba kernel, in one place.

``fastmath`` stays off: the engine relies on IEEE semantics (exact scaling by
powers of two, monotone rounding of ``a - b`` and ``a + b``) to make the
velocity renormalisation bit-transparent and collisions never re-approach.

numba's on-disk cache is on (``GRANULAR_GAS_NUMBA_CACHE=0`` turns it off):
compiling the event loop takes several seconds, loading it a fraction of one.
The cache races when several processes compile at once (numba issues 4807,
10128), so the workflow warms it in a single job before the parallel ones
start (``granular_gas.warm_up``).  numba invalidates a cached kernel only
when the file that defines it changes, but a kernel also freezes the
constants of ``layout.py`` and inlines helpers of other files: the cache is
therefore keyed on all of ``impl/`` (:data:`SOURCES_DIGEST`), so that editing
any kernel source recompiles every kernel.
``NUMBA_DISABLE_JIT=1`` runs everything as plain Python (slow, but readable
tracebacks and coverage).
"""

import hashlib
import os
import pathlib

import numba
from numba.core.caching import FunctionCache

CACHE = os.environ.get("GRANULAR_GAS_NUMBA_CACHE", "1") == "1"

_OPTIONS = dict(nogil=True, fastmath=False, boundscheck=False, error_model="numpy")


def _sources_digest():
    h = hashlib.sha256()
    for path in sorted(pathlib.Path(__file__).parent.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


SOURCES_DIGEST = _sources_digest()


class _SourcesCache(FunctionCache):
    """numba's on-disk cache of a kernel, its entries keyed also on :data:`SOURCES_DIGEST`."""

    def _index_key(self, sig, codegen):
        return (*super()._index_key(sig, codegen), SOURCES_DIGEST)


def jit(func):
    """Compile a kernel with the project's flags.

    ``inline="always"``: numba inlines a kernel (at its IR level) into every
    compiled caller, which for the small hot helpers removes the call and,
    with it, the atomic reference counting of every array argument, which
    otherwise costs more than the helper's own work inside the event loop.
    Called from Python, a kernel is an ordinary compiled function.
    """
    kernel = numba.njit(inline="always", **_OPTIONS)(func)
    if CACHE and not numba.config.DISABLE_JIT:
        kernel._cache = _SourcesCache(kernel.py_func)  # what njit(cache=True) sets up, with the key above
    return kernel


def jit_call(func):
    """Compile a branch of the event loop as a real call (``inline="never"``).

    For branches taken rarely (the tight-pair and wall updates) or about once
    per bucket (flushing the pending entries): kept out of the loop, they
    leave the common path's code and registers alone.  Scalar arguments cost
    no reference counting; an array argument (``_flush``'s) costs it once
    per call, not once per event.
    """
    kernel = numba.njit(inline="never", **_OPTIONS)(func)
    if CACHE and not numba.config.DISABLE_JIT:
        kernel._cache = _SourcesCache(kernel.py_func)
    return kernel
