"""Compiler flags for every numba kernel, in one place.

``fastmath`` stays off: the engine relies on IEEE semantics (exact scaling by
powers of two, monotone rounding of ``a - b`` and ``a + b``) to make the
velocity renormalisation bit-transparent and collisions never re-approach.

numba's on-disk cache is on (``GRANULAR_GAS_NUMBA_CACHE=0`` turns it off):
compiling the event loop takes several seconds, loading it a fraction of one.
The cache races when several processes compile at once (numba issues 4807,
10128), so the workflow warms it in a single job before the parallel ones
start (``granular_gas.warm_up``).
``NUMBA_DISABLE_JIT=1`` runs everything as plain Python (slow, but readable
tracebacks and coverage).
"""

import os

import numba

CACHE = os.environ.get("GRANULAR_GAS_NUMBA_CACHE", "1") == "1"

_OPTIONS = dict(nogil=True, fastmath=False, boundscheck=False, error_model="numpy", cache=CACHE)


def jit(func):
    """Compile a kernel with the project's flags.

    ``inline="always"``: numba inlines a kernel (at its IR level) into every
    compiled caller, which for the small hot helpers removes the call and,
    with it, the atomic reference counting of every array argument, which
    otherwise costs more than the helper's own work inside the event loop.
    Called from Python, a kernel is an ordinary compiled function.
    """
    return numba.njit(inline="always", **_OPTIONS)(func)
